"""The FMI 2.0 archive: fmpy's validation, its files, the shipped modelDescription.xml, the
capabilities of both interfaces, the model structure, the exported symbols of the shared library."""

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
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus fmi2EnterEventMode
fmi2NewDiscreteStates fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep fmi2SetTime
fmi2SetContinuousStates fmi2GetDerivatives fmi2GetEventIndicators fmi2GetContinuousStates
fmi2GetNominalsOfContinuousStates""".split()

STATES = ["x_c_dimless", "u_c_dimless", "g", "g_dot", "f", "f_dot"]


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
    me = md.modelExchange
    assert me.modelIdentifier == cs.modelIdentifier and not me.needsCompletedIntegratorStep
    assert me.canGetAndSetFMUstate and me.canSerializeFMUstate
    # The switches' four event indicators and one per probe slot for its arrival.
    assert md.numberOfContinuousStates == 6 and md.numberOfEventIndicators == 8
    names = {v.name: v for v in md.modelVariables}
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    derivatives = [names[f"der({s})"] for s in STATES]
    assert [u.variable for u in md.outputs] == outputs
    assert [u.variable for u in md.derivatives] == derivatives
    assert [d.derivative for d in derivatives] == [names[s] for s in STATES]
    assert [u.variable for u in md.initialUnknowns] == outputs + derivatives
    deps = {u.variable.name: [d.name for d in u.dependencies] for u in md.outputs}
    # Outputs depend on the states they are computed from (no input acts at the same instant);
    # a state output is its state.
    assert deps["front"] == ["x_c_dimless", "g"] and deps["mode"] == [] and deps["g"] == ["g"]
    # A probe's depth on the footprint's position and semi-axes, its speed on every state; the
    # volume passed through a section on the down-slope position and semi-axis; arrivals are
    # discrete (located at events).
    assert deps["probe_0_depth"] == ["x_c_dimless", "g", "f"] and deps["probe_3_v"] == ["f", "f_dot"]
    assert deps["probe_2_speed"] == [s for s in STATES] and deps["probe_1_arrival_time"] == []
    assert deps["section_0_volume"] == ["x_c_dimless", "g"] and deps["section_1_flux"] == STATES[:4]
    ders = {u.variable.name: [d.name for d in u.dependencies] for u in md.derivatives}
    assert ders["der(x_c_dimless)"] == ["u_c_dimless"]
    assert ders["der(f_dot)"] == ["slope", "bed_friction_front", "bed_friction_rear", "voellmy_xi", "u_c_dimless", "g", "f", "f_dot"]
    assert {c.name for c in md.logCategories} == {"logStatusError", "logStatusWarning", "logEvents", "logValidity"}
    units = {u.name for u in md.unitDefinitions}
    assert units == {"m", "s", "m/s", "m/s2", "m2", "rad", "1/s", "kg/m3", "Pa", "m3/s", "m3"}
    pa = next(u for u in md.unitDefinitions if u.name == "Pa").baseUnit
    assert (pa.kg, pa.m, pa.s) == (1, -1, -2)
    assert [d.name for u in md.unitDefinitions for d in u.displayUnits] == ["deg"]
    assert names["time"].causality == "independent"
    assert names["mode"].declaredType.name == "Mode" and names["method"].declaredType.name == "Method"
    for p in ["release_semi_length", "release_semi_width", "release_height", "gravity", "internal_friction", "initial_speed", "method", "rtol", "atol", "max_steps"]:
        assert names[p].causality == "parameter" and names[p].variability == "fixed"
    for i in ["slope", "bed_friction_front", "bed_friction_rear", "voellmy_xi"]:
        assert names[i].causality == "input"
    for o in ["x_c", "u_c", "front", "rear", "front_speed", "rear_speed", "peak_depth", "footprint_area", "g", "f_dot"]:
        assert o in output_names(md)
    assert names["moving"].type == "Boolean" and names["valid"].type == "Boolean" and names["events"].type == "Integer"
    # Declared ranges are the parameter table's: slope in [0, 89] degrees, in radians.
    assert float(names["slope"].max) == 89 * (3.141592653589793 / 180) and float(names["slope"].min) == 0.0
    assert names["slope"].unit == "rad" and names["slope"].displayUnit == "deg"
    assert float(names["gravity"].min) == 1e-3 and float(names["max_steps"].max) == 1e9
    exp = md.defaultExperiment
    assert (float(exp.startTime), float(exp.stopTime), float(exp.stepSize), float(exp.tolerance)) == (0.0, 60.0, 0.5, 1e-8)


def test_shared_library_exports_every_function(unzipdir):
    lib = ctypes.CDLL(str(Path(unzipdir) / "binaries" / "linux64" / "avalanche_simsol.so"))
    assert len(FUNCTIONS) == 44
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
