"""Fixtures for the FMU tests (test_fmu_*.py): the packaged FMUs, their descriptions and extracted
files, the CLI binary, a small wrapper around fmpy's FMU2Slave that captures the FMU's log
messages, the Fig. 4 start values, and the walk of an instance to a state of its state machine.

The FMU is target/fmu/avalanche_simsol.fmu (scripts/build-fmu.sh writes it; built here when
missing). The CLI is $AVALANCHE_SIMSOL_BIN, by default target/debug/avalanche-simsol (built
here when missing)."""

import os
import subprocess
from ctypes import byref
from pathlib import Path

import pytest
import fmpy
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[2]
FMU_PATH = ROOT / "target" / "fmu" / "avalanche_simsol.fmu"
DEFAULT_CLI = ROOT / "target" / "debug" / "avalanche-simsol"

# The standard's C headers (fmi2Functions.h, fmi3Functions.h, ...) in the copy FMPy ships.
FMI_HEADERS = Path(fmpy.__file__).parent / "c-code"

# The paper's Fig. 4 (eps_x = 0.5, eps_xy = 1, Xi = 10): the FMU's default scenario with a 50 m
# release height and xi = Xi g / eps_x.
FIG4 = {"release_height": 50.0, "voellmy_xi": 10 * 9.81 / 0.5}


@pytest.fixture(scope="session")
def fmu_path():
    if not FMU_PATH.exists():
        subprocess.run([str(ROOT / "scripts" / "build-fmu.sh")], cwd=ROOT, check=True)
    return str(FMU_PATH)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory):
    return extract(fmu_path, unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def cli():
    path = Path(os.environ.get("AVALANCHE_SIMSOL_BIN", DEFAULT_CLI))
    if not path.exists():
        subprocess.run(["cargo", "build", "-p", "avalanche-simsol", "--bin", "avalanche-simsol"], cwd=ROOT, check=True)
    return str(path)


# One logger for every instance: fmpy's native proxy (which formats the variadic message)
# keeps one Python logger, so messages are sorted by instance name here.
_MESSAGES = {}


def _log(env, instance_name, status, category, message):
    _MESSAGES.setdefault(instance_name.decode(), []).append((status, category.decode(), message.decode()))


_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = fmi2CallbackLoggerTYPE(_log)
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(_CALLBACKS))

_COUNTER = [0]


class Fmu:
    """An instance of the FMU through fmpy's low-level API, addressed by variable names."""

    def __init__(self, md, unzipdir, name=None, logging_on=False, guid=None):
        _COUNTER[0] += 1
        self.name = name or f"inst{_COUNTER[0]}"
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(
            guid=guid or md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=self.name,
        )
        _MESSAGES[self.name] = []
        self.slave.instantiate(callbacks=_CALLBACKS, loggingOn=logging_on)
        self.time = 0.0

    @property
    def messages(self):
        return _MESSAGES.get(self.name, [])

    def last_message(self):
        return self.messages[-1][2] if self.messages else ""

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, **values):
        reals = {k: v for k, v in values.items() if self.vars[k].type == "Real"}
        ints = {k: v for k, v in values.items() if self.vars[k].type in ("Integer", "Enumeration")}
        if reals:
            self.slave.setReal([self.vr(k) for k in reals], list(reals.values()))
        if ints:
            self.slave.setInteger([self.vr(k) for k in ints], list(ints.values()))

    def get(self, *names):
        out = []
        for n in names:
            t = self.vars[n].type
            if t == "Real":
                out.append(self.slave.getReal([self.vr(n)])[0])
            elif t == "Boolean":
                out.append(bool(self.slave.getBoolean([self.vr(n)])[0]))
            else:
                out.append(self.slave.getInteger([self.vr(n)])[0])
        return out[0] if len(out) == 1 else out

    def reals(self, names):
        return self.slave.getReal([self.vr(n) for n in names])

    def init(self, start=0.0, stop=None, tolerance=None, **values):
        self.set(**values)
        self.slave.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.time = start
        return self

    def step(self, h):
        self.slave.doStep(self.time, h)
        self.time += h

    def free(self):
        self.slave.freeInstance()


@pytest.fixture
def make_fmu(model_description, unzipdir):
    made = []

    def make(**kw):
        f = Fmu(model_description, unzipdir, **kw)
        made.append(f)
        return f

    yield make
    for f in made:
        try:
            f.free()
        except Exception:
            pass


def on_grid(result, step):
    """The rows of a simulate_fmu result at the output grid k*step, by k (after an event at a grid
    time, the later row)."""
    rows = {}
    for row in result:
        k = round(row["time"] / step)
        if abs(row["time"] - k * step) < 1e-9:
            rows[k] = row
    return rows


def output_names(md, types=("Real",)):
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type in types]


FMU3_PATH = ROOT / "target" / "fmu" / "avalanche_simsol_fmi3.fmu"


@pytest.fixture(scope="session")
def fmu3_path(fmu_path):
    # scripts/build-fmu.sh writes both archives (fmu_path builds them when missing).
    return str(FMU3_PATH)


@pytest.fixture(scope="session")
def md3(fmu3_path):
    return read_model_description(fmu3_path)


@pytest.fixture(scope="session")
def unzipdir3(fmu3_path, tmp_path_factory):
    return extract(fmu3_path, unzipdir=str(tmp_path_factory.mktemp("fmu3")))


def reach_state(state, start, routes):
    """Takes an instance in state `start` to `state`: `routes` maps every other state to the state
    it is entered from and the call that enters it."""
    if state != start:
        before, enter = routes[state]
        reach_state(before, start, routes)
        enter()
