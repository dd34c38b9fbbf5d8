"""The C ABI without Rust or Python in between: tests/c/smoke.c and tests/c/fmi3_smoke.c, compiled
here with the system C compiler against include/, load the FMU's shared library with dlopen, step
the Fig. 4 scenario with h = 0.01 s and replay a serialized state in a second instance. Their
numbers must be those of the same steps through fmpy, and the same in both versions.
tests/c/reload.c, compiled against the standard's fmi2Functions.h (the copy FMPy ships), loads,
runs and unloads the library 1,000 times: the process must not grow."""

import math
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import FIG4, FMI_HEADERS, ROOT

# The value references a program takes after the library and the token (tests/c/smoke_common.h).
NAMES = ["x_c", "u_c", "semi_length", "mode", "release_semi_length", "release_height", "voellmy_xi"]


def compile_c(tmp_path_factory, program, include=ROOT / "include"):
    """tests/c/PROGRAM.c, compiled with the headers of `include`. -Werror: an export whose
    signature differs from the standard's function type does not compile."""
    cc = shutil.which("cc")
    assert cc, "the system C compiler `cc` is needed"
    exe = tmp_path_factory.mktemp(program) / program
    source = ROOT / "tests" / "c" / f"{program}.c"
    subprocess.run(
        [cc, "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-O1", "-I", str(include), str(source), "-o", str(exe), "-ldl", "-lm"],
        check=True,
    )
    return exe


def run_c(exe, unzipdir, platform, md, token):
    """The program run on the archive's library for `platform`: the finished process and the
    program's "name value" lines, after it passed every check and replayed bit-exactly."""
    library = Path(unzipdir) / "binaries" / platform / f"{md.coSimulation.modelIdentifier}.so"
    vr = {v.name: v.valueReference for v in md.modelVariables}
    run = subprocess.run([str(exe), str(library), token, *[str(vr[n]) for n in NAMES]], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "replay bit-exact" in run.stdout
    out = dict(line.split(" ", 1) for line in run.stdout.splitlines() if " " in line and not line.startswith("replay"))
    return run, out


@pytest.fixture(scope="module")
def fmi2_run(tmp_path_factory, unzipdir, model_description):
    md = model_description
    return run_c(compile_c(tmp_path_factory, "smoke"), unzipdir, "linux64", md, md.guid)


@pytest.fixture(scope="module")
def fmi3_run(tmp_path_factory, unzipdir3, md3):
    return run_c(compile_c(tmp_path_factory, "fmi3_smoke"), unzipdir3, "x86_64-linux", md3, md3.instantiationToken)


def test_c_program_steps_the_shared_library(fmi2_run, make_fmu):
    run, out = fmi2_run
    # The same steps through fmpy (the master's time accumulated the same way).
    f = make_fmu().init(**FIG4)
    t, h, steps = 0.0, 0.01, 0
    t_end = 10.0 * math.sqrt(100.0 / 9.81)
    while t + h <= t_end:
        f.slave.doStep(t, h)
        t += h
        steps += 1
    assert int(out["steps"]) == steps
    assert float(out["t"]) == t
    for n in ["x_c", "u_c", "semi_length"]:
        assert float(out[n]) == f.get(n), n
    assert int(out["mode"]) == f.get("mode") == 4  # Fig. 4 sticks from t = 6.6
    # The refusals were logged with their reasons.
    assert "wrong GUID {not-the-guid}" in run.stderr
    assert "fmuType = 7 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)" in run.stderr
    assert "fmi2DoStep: illegal call in state instantiated" in run.stderr
    assert "fmi2DeSerializeFMUstate" in run.stderr


def test_c_program_steps_the_fmi_3_exports_with_the_standards_function_types(fmi3_run):
    run, out = fmi3_run
    assert int(out["mode"]) == 4  # Fig. 4 sticks from t = 6.6
    assert float(out["handover"]) == pytest.approx(0.5 * math.sqrt(100 / 9.81), rel=0.05)
    assert "wrong instantiationToken {not-the-token}" in run.stderr
    assert "eventModeUsed = fmi3True, but this FMU has no Event Mode" in run.stderr


def test_fmi_3_and_fmi_2_c_programs_step_to_the_same_bits(fmi2_run, fmi3_run):
    pick = lambda out: {k: v for k, v in out.items() if k in ("steps", "t", "x_c", "u_c", "semi_length", "mode")}
    assert pick(fmi2_run[1]) == pick(fmi3_run[1])


def test_a_host_that_reloads_the_library_1000_times_does_not_grow(tmp_path_factory, unzipdir, model_description):
    md = model_description
    exe = compile_c(tmp_path_factory, "reload", include=FMI_HEADERS)
    library = Path(unzipdir) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    run = subprocess.run([str(exe), str(library), md.guid, "1000"], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    out = dict(line.split(" ", 1) for line in run.stdout.splitlines())
    assert int(out["cycles"]) == 1000
    # Each load used to keep its tables on the heap: 20.8 kB per load, 20 MB over 1,000.
    assert int(out["heap_growth_bytes"]) <= 1 << 20, out
    assert int(out["rss_growth_bytes"]) <= 1 << 20, out
