"""The FMI 3.0 archive: FMPy validates it and simulates both interfaces; its results equal the FMI
2.0 FMU's (Co-Simulation bit-identical, the same integrator on the same instance core; Model
Exchange to the CVode tolerance); the description declares what is unsupported; the low-level
API refuses what the FMU does not provide and serializes states as FMI 2.0 does."""

import ctypes
import math
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import FIG4, ROOT, reach_state

REALS = ["x_c", "u_c", "semi_length", "semi_width", "front", "rear", "peak_depth", "g", "g_dot", "f", "f_dot"]


def test_fmpy_validation_finds_no_problem(fmu3_path):
    assert validate_fmu(fmu3_path) == []


def test_archive_holds_the_fmi_3_description_and_the_same_library(fmu3_path, fmu_path):
    with zipfile.ZipFile(fmu3_path) as z3, zipfile.ZipFile(fmu_path) as z2:
        names = set(z3.namelist())
        assert {"modelDescription.xml", "binaries/x86_64-linux/avalanche_simsol.so", "documentation/index.html"} <= names
        assert z3.read("modelDescription.xml") == (ROOT / "fmu" / "modelDescription.fmi3.xml").read_bytes()
        assert z3.read("binaries/x86_64-linux/avalanche_simsol.so") == z2.read("binaries/linux64/avalanche_simsol.so")


def test_description_declares_both_interfaces_units_types_and_what_is_unsupported(md3, model_description):
    assert md3.fmiVersion == "3.0"
    cs, me = md3.coSimulation, md3.modelExchange
    assert cs.modelIdentifier == me.modelIdentifier == "avalanche_simsol"
    assert not cs.hasEventMode and not cs.mightReturnEarlyFromDoStep and not cs.providesIntermediateUpdate
    assert not me.needsCompletedIntegratorStep
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert md3.instantiationToken != model_description.guid
    names = {v.name: v for v in md3.modelVariables}
    assert [v.name for v in md3.modelVariables] == [v.name for v in model_description.modelVariables]
    # Units by declared Float64Types (what FMI 3 importers such as fmi-sim read).
    slope = names["slope.angle"].declaredType
    assert names["slope.angle"].type == "Float64" and slope.unit == "rad" and slope.displayUnit == "deg"
    assert names["der(g)"].declaredType.unit == "1/s"
    assert names["run.max_steps"].type == "Int32" and names["run.method"].type == "Enumeration"
    assert names["mode"].declaredType.name == "Mode"
    # The switches' four indicators, then one per probe slot for its arrival.
    switches = ["indicator_x", "indicator_y", "indicator_motion", "indicator_rear"]
    arrivals = [f"indicator_arrival_{k}" for k in range(4)]
    assert [u.variable.name for u in md3.eventIndicators] == switches + arrivals and len(md3.derivatives) == 6
    assert {u.name for u in md3.unitDefinitions} == {u.name for u in model_description.unitDefinitions}


@pytest.mark.parametrize("start", [{}, FIG4], ids=["default", "fig4"])
def test_co_simulation_is_bit_identical_to_fmi_2(fmu_path, fmu3_path, start):
    a = simulate_fmu(fmu_path, fmi_type="CoSimulation", start_values=start, output=REALS + ["mode", "events"])
    b = simulate_fmu(fmu3_path, fmi_type="CoSimulation", start_values=start, output=REALS + ["mode", "events"])
    assert np.array_equal(a["time"], b["time"])
    for n in REALS + ["mode", "events"]:
        assert np.array_equal(a[n], b[n]), n


@pytest.mark.parametrize("start", [{}, FIG4], ids=["default", "fig4"])
def test_model_exchange_equals_fmi_2_to_the_cvode_tolerance(fmu_path, fmu3_path, start):
    kw = dict(fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, start_values=start, output_interval=0.5)
    a = simulate_fmu(fmu_path, output=REALS + ["mode", "events"], **kw)
    b = simulate_fmu(fmu3_path, output=REALS + ["mode", "events"], **kw)
    grid = lambda r: {round(t / 0.5): row for t, row in zip(r["time"], r) if abs(t - round(t / 0.5) * 0.5) < 1e-9}
    ga, gb = grid(a), grid(b)
    assert sorted(ga) == sorted(gb)
    for n in REALS:
        scale = max(1.0, float(np.max(np.abs(a[n]))))
        worst = max(abs(float(ga[k][n]) - float(gb[k][n])) for k in ga) / scale
        assert worst < 1e-8, f"{n}: {worst:.3e}"
    assert list(a["mode"]) == list(b["mode"]) and a["events"][-1] == b["events"][-1]


def slave(md3, unzipdir3, name):
    s = FMU3Slave(guid=md3.instantiationToken, unzipDirectory=unzipdir3, modelIdentifier=md3.coSimulation.modelIdentifier, instanceName=name)
    return s


def test_event_mode_is_refused_at_instantiation(md3, unzipdir3):
    s = slave(md3, unzipdir3, "evmode")
    with pytest.raises(Exception):
        s.instantiate(eventModeUsed=True)
    s.freeLibrary()


def test_serialized_state_replays_bit_exactly_and_foreign_bytes_are_refused(md3, unzipdir3):
    vr = {v.name: v.valueReference for v in md3.modelVariables}
    s = slave(md3, unzipdir3, "ser")
    s.instantiate()
    s.setFloat64([vr["pile.height"], vr["friction.voellmy_xi"]], [FIG4["pile.height"], FIG4["friction.voellmy_xi"]])
    s.enterInitializationMode()
    s.exitInitializationMode()
    t = 0.0
    for _ in range(50):
        s.doStep(t, 0.1)
        t += 0.1
    state = s.getFMUState()
    t_saved = t
    data = s.serializeFMUState(state)
    s.freeFMUState(state)
    for _ in range(50):
        s.doStep(t, 0.1)
        t += 0.1
    expected = s.getFloat64([vr[n] for n in REALS])
    other = slave(md3, unzipdir3, "ser2")
    other.instantiate()
    restored = other.deserializeFMUState(data)
    other.setFMUState(restored)
    other.freeFMUState(restored)
    t = t_saved
    for _ in range(50):
        other.doStep(t, 0.1)
        t += 0.1
    assert other.getFloat64([vr[n] for n in REALS]) == expected
    bad = bytearray(data)
    bad[12] ^= 0xFF  # another FMU's token
    with pytest.raises(FMICallException):
        other.deserializeFMUState(bytes(bad))
    other.freeInstance()
    s.freeInstance()


def test_refused_calls_say_why_and_types_of_other_widths_have_no_variables(md3, unzipdir3):
    vr = {v.name: v.valueReference for v in md3.modelVariables}
    s = slave(md3, unzipdir3, "refuse")
    s.instantiate()
    c = s.component
    # An Int32 variable is not a Float64 one, and Enumerations are read with fmi3GetInt64.
    with pytest.raises(FMICallException):
        s.getFloat64([vr["run.max_steps"]])
    s.reset()
    assert list(s.getInt64([vr["run.method"]])) == [2]
    with pytest.raises(FMICallException):
        s.getFloat32([vr["x_c"]])
    s.reset()
    with pytest.raises(FMICallException):
        s.fmi3EnterConfigurationMode(c)
    s.reset()
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.fmi3EnterEventMode(c)  # no Event Mode in Co-Simulation
    s.freeInstance()


# --- the FMI 3.0 state machines (the "Allowed Function Calls" of each state, FMI 3.0.2) -----------

ME_STATES = ["Instantiated", "Initialization Mode", "Event Mode", "Continuous-Time Mode", "Terminated"]
CS_STATES = ["Instantiated", "Initialization Mode", "Step Mode", "Terminated"]
EVALUATED = ["Initialization Mode", "Event Mode", "Continuous-Time Mode", "Terminated"]
ME_LEGAL = {
    "enterInitializationMode": ["Instantiated"],
    "exitInitializationMode": ["Initialization Mode"],
    "enterEventMode": ["Continuous-Time Mode"],
    "updateDiscreteStates": ["Event Mode"],
    "enterContinuousTimeMode": ["Event Mode"],
    "completedIntegratorStep": ["Continuous-Time Mode"],
    "setTime": ["Continuous-Time Mode"],
    "setContinuousStates": ["Continuous-Time Mode"],
    "getContinuousStateDerivatives": EVALUATED,
    "getEventIndicators": EVALUATED,
    "getFloat64": ME_STATES,
    "setFloat64": ["Instantiated", "Initialization Mode", "Event Mode", "Continuous-Time Mode"],
    "terminate": ["Event Mode", "Continuous-Time Mode"],
    "reset": ME_STATES,
    "doStep": [],
    "enterStepMode": [],
}
CS_LEGAL = {
    "enterInitializationMode": ["Instantiated"],
    "exitInitializationMode": ["Initialization Mode"],
    "doStep": ["Step Mode"],
    "terminate": ["Step Mode"],
    "getFloat64": CS_STATES,
    "setFloat64": ["Instantiated", "Initialization Mode", "Step Mode"],
    "reset": CS_STATES,
    "getContinuousStateDerivatives": [],
    "updateDiscreteStates": [],
    "enterStepMode": [],
    "setTime": [],
}


class Inst3:
    """An FMI 3.0 instance through fmpy's low-level classes, with its log messages."""

    count = 0

    def __init__(self, md3, unzipdir3, me):
        from fmpy.fmi3 import FMU3Model, fmi3LogMessageCallback

        Inst3.count += 1
        self.messages = []
        cls = FMU3Model if me else FMU3Slave
        self.f = cls(guid=md3.instantiationToken, unzipDirectory=unzipdir3, modelIdentifier="avalanche_simsol", instanceName=f"i3_{Inst3.count}")
        self.f.instantiate(logMessage=lambda env, status, cat, msg: self.messages.append(msg.decode()))
        self.me = me
        self.vr = {v.name: v.valueReference for v in md3.modelVariables}
        self.n_indicators = len(md3.eventIndicators)

    def reach(self, state):
        f = self.f
        initialized = "Event Mode" if self.me else "Step Mode"
        routes = {
            "Initialization Mode": ("Instantiated", f.enterInitializationMode),
            initialized: ("Initialization Mode", f.exitInitializationMode),
            "Terminated": (initialized, f.terminate),
        }
        if self.me:
            routes["Continuous-Time Mode"] = ("Event Mode", lambda: (f.updateDiscreteStates(), f.enterContinuousTimeMode()))
        reach_state(state, "Instantiated", routes)

    def attempt(self, call):
        f, c = self.f, self.f.component
        x6 = (ctypes.c_double * 6)()
        b = lambda: ctypes.byref(ctypes.c_bool())
        if call in ("enterInitializationMode", "exitInitializationMode", "terminate", "reset", "enterEventMode", "enterContinuousTimeMode"):
            return getattr(f, call)()
        if call == "updateDiscreteStates":
            return f.fmi3UpdateDiscreteStates(c, b(), b(), b(), b(), b(), ctypes.byref(ctypes.c_double()))
        if call == "completedIntegratorStep":
            return f.fmi3CompletedIntegratorStep(c, True, b(), b())
        if call == "setTime":
            return f.fmi3SetTime(c, 0.1)
        if call == "setContinuousStates":
            # A state of the model (both semi-axes positive): a legal call succeeds.
            return f.fmi3SetContinuousStates(c, (ctypes.c_double * 6)(*[1.0] * 6), 6)
        if call == "getContinuousStateDerivatives":
            return f.fmi3GetContinuousStateDerivatives(c, x6, 6)
        if call == "getEventIndicators":
            return f.fmi3GetEventIndicators(c, (ctypes.c_double * self.n_indicators)(), self.n_indicators)
        if call == "getFloat64":
            return f.getFloat64([self.vr["x_c"]])
        if call == "setFloat64":
            return f.setFloat64([self.vr["slope.angle"]], [math.radians(39)])
        if call == "enterStepMode":
            return f.fmi3EnterStepMode(c)
        if call == "doStep":
            return f.fmi3DoStep(c, 0.0, 0.1, False, b(), b(), b(), ctypes.byref(ctypes.c_double()))
        raise AssertionError(call)


def check_state_machine(md3, unzipdir3, me, state, call, legal):
    inst = Inst3(md3, unzipdir3, me)
    try:
        inst.reach(state)
        if state in legal[call]:
            n = len(inst.messages)
            inst.attempt(call)
            assert not any("illegal call" in m for m in inst.messages[n:]), inst.messages
        else:
            with pytest.raises(FMICallException) as e:
                inst.attempt(call)
            assert e.value.status == 3
            name = f"fmi3{call[0].upper()}{call[1:]}"
            assert any(f"{name}: illegal call in state {state}" in m for m in inst.messages), inst.messages
            # FMI 3.0 has no error state: after the error the instance is Terminated, where
            # values can be read and the instance reset.
            inst.f.getFloat64([inst.vr["x_c"]])
            inst.f.reset()
    finally:
        inst.f.freeInstance()


@pytest.mark.parametrize("state", ME_STATES)
@pytest.mark.parametrize("call", list(ME_LEGAL))
def test_fmi_3_model_exchange_state_machine(md3, unzipdir3, state, call):
    check_state_machine(md3, unzipdir3, True, state, call, ME_LEGAL)


@pytest.mark.parametrize("state", CS_STATES)
@pytest.mark.parametrize("call", list(CS_LEGAL))
def test_fmi_3_co_simulation_state_machine(md3, unzipdir3, state, call):
    check_state_machine(md3, unzipdir3, False, state, call, CS_LEGAL)
