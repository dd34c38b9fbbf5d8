"""The archive: fmpy's validation, its files, the shipped modelDescription.xml, the exported
symbols of the shared library."""

import ctypes
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT, output_names

FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus""".split()


def test_fmpy_validation_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_archive_holds_description_binary_and_documentation(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", "binaries/linux64/avalanche_simsol.so", "documentation/index.html"} <= names
        assert z.read("modelDescription.xml") == (ROOT / "modelDescription.xml").read_bytes()


def test_capabilities_and_structure(model_description):
    md = model_description
    cs = md.coSimulation
    assert cs.modelIdentifier == "avalanche_simsol"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.canInterpolateInputs and cs.maxOutputDerivativeOrder == 0
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [u.variable for u in md.outputs] == outputs
    assert [u.variable for u in md.initialUnknowns] == outputs
    assert all(u.dependencies == [] for u in md.outputs)
    assert {c.name for c in md.logCategories} == {"logStatusError", "logStatusWarning", "logEvents", "logValidity"}
    units = {u.name for u in md.unitDefinitions}
    assert units == {"m", "s", "m/s", "m/s2", "m2", "rad"}
    assert [d.name for u in md.unitDefinitions for d in u.displayUnits] == ["deg"]
    names = {v.name: v for v in md.modelVariables}
    assert names["time"].causality == "independent"
    assert names["mode"].declaredType.name == "Mode" and names["method"].declaredType.name == "Method"
    for p in ["release_semi_length", "release_semi_width", "release_height", "gravity", "internal_friction", "initial_speed", "method", "rtol"]:
        assert names[p].causality == "parameter" and names[p].variability == "fixed"
    for i in ["slope", "bed_friction_front", "bed_friction_rear", "voellmy_xi"]:
        assert names[i].causality == "input"
    for o in ["x_c", "u_c", "front", "rear", "front_speed", "rear_speed", "peak_depth", "footprint_area", "g", "f_dot"]:
        assert o in output_names(md)
    assert names["moving"].type == "Boolean" and names["valid"].type == "Boolean" and names["events"].type == "Integer"
    exp = md.defaultExperiment
    assert (float(exp.startTime), float(exp.stopTime), float(exp.stepSize), float(exp.tolerance)) == (0.0, 60.0, 0.5, 1e-8)


def test_shared_library_exports_every_function(unzipdir):
    lib = ctypes.CDLL(str(Path(unzipdir) / "binaries" / "linux64" / "avalanche_simsol.so"))
    assert len(FUNCTIONS) == 34
    for f in FUNCTIONS:
        assert hasattr(lib, f), f
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    lib.fmi2GetTypesPlatform.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"
    assert lib.fmi2GetTypesPlatform() == b"default"


@pytest.mark.skipif(shutil.which("nm") is None, reason="nm (binutils) not installed")
def test_shared_library_has_no_zenoh_or_async_runtime_symbols(unzipdir):
    so = Path(unzipdir) / "binaries" / "linux64" / "avalanche_simsol.so"
    syms = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in syms.splitlines() if line.strip()}
    assert set(FUNCTIONS) <= exported
    full = subprocess.run(["nm", "-C", str(so)], capture_output=True, text=True).stdout.lower()
    for bad in ["zenoh", "tokio"]:
        assert bad not in full and bad not in syms.lower()
