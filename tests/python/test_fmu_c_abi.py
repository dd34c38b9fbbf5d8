"""The C ABI without Rust or Python in between: tests/c/smoke.c, compiled here with the system C
compiler against include/avalanche_fmu.h, loads the FMU's shared library with dlopen, steps the
Fig. 4 scenario with h = 0.01 s and replays a serialized state in a second instance. Its numbers
must be those of the same steps through fmpy."""

import math
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT

FIG4 = {"release_semi_length": 100.0, "release_height": 50.0, "voellmy_xi": 10 * 9.81 / 0.5}


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    cc = shutil.which("cc")
    assert cc, "the system C compiler `cc` is needed"
    exe = tmp_path_factory.mktemp("c") / "smoke"
    subprocess.run(
        [cc, "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-O1", "-I", str(ROOT / "include"), str(ROOT / "tests" / "c" / "smoke.c"), "-o", str(exe), "-ldl", "-lm"],
        check=True,
    )
    return exe


def test_c_program_steps_the_shared_library(smoke, unzipdir, model_description, make_fmu):
    md = model_description
    vr = {v.name: v.valueReference for v in md.modelVariables}
    so = Path(unzipdir) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    names = ["x_c", "u_c", "semi_length", "mode", "release_semi_length", "release_height", "voellmy_xi"]
    run = subprocess.run([str(smoke), str(so), md.guid, *[str(vr[n]) for n in names]], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "replay bit-exact" in run.stdout
    out = dict(line.split(" ", 1) for line in run.stdout.splitlines() if " " in line and not line.startswith("replay"))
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


@pytest.fixture(scope="module")
def fmi3_smoke(tmp_path_factory):
    cc = shutil.which("cc")
    assert cc, "the system C compiler `cc` is needed"
    exe = tmp_path_factory.mktemp("c3") / "fmi3_smoke"
    # -Werror: an export whose signature differs from the standard's function type does not compile.
    subprocess.run(
        [cc, "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-O1", "-I", str(ROOT / "include"), str(ROOT / "tests" / "c" / "fmi3_smoke.c"), "-o", str(exe), "-ldl", "-lm"],
        check=True,
    )
    return exe


def test_c_program_steps_the_fmi_3_exports_with_the_standards_function_types(fmi3_smoke, fmu3_path, tmp_path):
    from fmpy import extract, read_model_description

    md = read_model_description(fmu3_path)
    unzipdir = extract(fmu3_path, unzipdir=str(tmp_path / "fmu3"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    so = Path(unzipdir) / "binaries" / "x86_64-linux" / f"{md.coSimulation.modelIdentifier}.so"
    names = ["x_c", "u_c", "semi_length", "mode", "release_semi_length", "release_height", "voellmy_xi"]
    run = subprocess.run([str(fmi3_smoke), str(so), md.instantiationToken, *[str(vr[n]) for n in names]], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "replay bit-exact" in run.stdout
    out = dict(line.split(" ", 1) for line in run.stdout.splitlines() if " " in line and not line.startswith("replay"))
    assert int(out["mode"]) == 4  # Fig. 4 sticks from t = 6.6
    assert float(out["handover"]) == pytest.approx(0.5 * math.sqrt(100 / 9.81), rel=0.05)
    assert "wrong instantiationToken {not-the-token}" in run.stderr
    assert "eventModeUsed = fmi3True, but this FMU has no Event Mode" in run.stderr


def test_fmi_3_and_fmi_2_c_programs_step_to_the_same_bits(smoke, fmi3_smoke, unzipdir, model_description, fmu3_path, tmp_path):
    from fmpy import extract, read_model_description

    names = ["x_c", "u_c", "semi_length", "mode", "release_semi_length", "release_height", "voellmy_xi"]
    md2, md3 = model_description, read_model_description(fmu3_path)
    so2 = Path(unzipdir) / "binaries" / "linux64" / "avalanche_simsol.so"
    so3 = Path(extract(fmu3_path, unzipdir=str(tmp_path / "f3"))) / "binaries" / "x86_64-linux" / "avalanche_simsol.so"
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    vr3 = {v.name: v.valueReference for v in md3.modelVariables}
    r2 = subprocess.run([str(smoke), str(so2), md2.guid, *[str(vr2[n]) for n in names]], capture_output=True, text=True)
    r3 = subprocess.run([str(fmi3_smoke), str(so3), md3.instantiationToken, *[str(vr3[n]) for n in names]], capture_output=True, text=True)
    pick = lambda r: {k: v for k, v in (l.split(" ", 1) for l in r.stdout.splitlines() if " " in l) if k in ("steps", "t", "x_c", "u_c", "semi_length", "mode")}
    assert pick(r2) == pick(r3)
