"""The C ABI without Rust or Python in between, against the standard's C headers (the copy FMPy
ships, not the project's transcription): tests/c/smoke.c and tests/c/fmi3_smoke.c load the FMU's
shared library with dlopen, step the Fig. 4 scenario with h = 0.01 s and replay a serialized state
in a second instance; their numbers must be those of the same steps through fmpy, and the same in
both versions. tests/c/reload.c loads, runs and unloads the library 1,000 times: the process must
not grow. Every declaration of the generated headers include/avalanche_fmu.h and
avalanche_fmu3.h (what the Rust exports are) is checked against the standard's header."""

import math
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import FIG4, FMI_HEADERS, ROOT

# The value references a program takes after the library and the token (tests/c/smoke_common.h).
NAMES = ["x_c", "u_c", "semi_length", "mode", "release_semi_length", "release_height", "voellmy_xi"]


def compile_c(tmp_path_factory, program):
    """tests/c/PROGRAM.c, compiled against the standard's headers, -Werror."""
    cc = shutil.which("cc")
    assert cc, "the system C compiler `cc` is needed"
    exe = tmp_path_factory.mktemp(program) / program
    source = ROOT / "tests" / "c" / f"{program}.c"
    subprocess.run(
        [cc, "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-O1", "-I", str(FMI_HEADERS), str(source), "-o", str(exe), "-ldl", "-lm"],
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
    exe = compile_c(tmp_path_factory, "reload")
    library = Path(unzipdir) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    run = subprocess.run([str(exe), str(library), md.guid, "1000"], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    out = dict(line.split(" ", 1) for line in run.stdout.splitlines())
    assert int(out["cycles"]) == 1000
    # Each load used to keep its tables on the heap: 20.8 kB per load, 20 MB over 1,000.
    assert int(out["heap_growth_bytes"]) <= 1 << 20, out
    assert int(out["rss_growth_bytes"]) <= 1 << 20, out


def statements(c):
    """The top-level statements of C declarations `c`, without their `;`, whitespace folded."""
    out, depth, start = [], 0, 0
    for k, ch in enumerate(c):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if ch == ";" and depth == 0:
            out.append(" ".join(c[start:k].split()))
            start = k + 1
    return [s for s in out if s]


def signature_check(ours, official):
    """A C translation unit that includes the standard's header `official` (fmi2Functions.h or
    fmi3Functions.h) and then checks every declaration of the generated header `ours` against it:
    each function prototype redeclared as written (a prototype that differs from the standard's
    function type is a compile error), each scalar and function-pointer typedef compatible with
    the standard's, each enumeration typedef of its size, each struct field at the standard's
    offset with a compatible type, each constant equal to the standard's, and every function of
    the standard declared."""
    text = re.sub(r"/\*.*?\*/|//[^\n]*", "", Path(ours).read_text(), flags=re.S)
    text = re.sub(r"#ifdef __cplusplus.*?#endif[^\n]*", "", text, flags=re.S)
    headers = Path(official).parent
    standard = "".join(p.read_text() for p in headers.glob(Path(official).name.replace("Functions.h", "*.h")))
    enums = set(re.findall(r"typedef\s+enum\s*\{[^}]*\}\s*(\w+)\s*;", standard))
    functions = set(re.findall(r"\w+_Export\s+\w+TYPE\s+(\w+)\s*;", standard)) or set(
        re.findall(r"FMI\d_Export\s+\w+TYPE\s+(\w+)\s*;", standard)
    )
    out = [f'#include <stddef.h>\n#include "{Path(official).name}"']
    assert_ = lambda cond, what: out.append(f'_Static_assert({cond}, "{what}");')
    for name, value in re.findall(r"#define\s+(\w+)\s+(\S+)", text):
        if not name.endswith("_H"):
            assert_(f"{name} == {value}", f"{name} is {value}")
    structs = set()
    declared = set()
    for stmt in statements(re.sub(r"#[^\n]*", "", text)):
        if not stmt:
            continue
        m = re.fullmatch(r"typedef struct (\w+) \{(.*)\} (\w+)", stmt)
        if m:
            tag, body, name = m.groups()
            structs.add(name)
            out.append(f"struct ours_{name} {{{body};}};")
            assert_(f"sizeof(struct ours_{name}) == sizeof({name})", f"{name}: size")
            for field in re.findall(r"(\w+)\s*;", body + ";"):
                assert_(f"offsetof(struct ours_{name}, {field}) == offsetof({name}, {field})", f"{name}.{field}: offset")
                assert_(
                    f"__builtin_types_compatible_p(__typeof__(((struct ours_{name} *)0)->{field}), __typeof__((({name} *)0)->{field}))",
                    f"{name}.{field}: type",
                )
            continue
        if stmt.startswith("typedef "):
            name = re.search(r"\(\*(\w+)\)|(\w+)$", stmt)
            name = name.group(1) or name.group(2)
            out.append(re.sub(rf"\b{name}\b", f"ours_{name}", stmt, count=1) + ";")
            if name in enums:
                assert_(f"sizeof(ours_{name}) == sizeof({name})", f"{name}: an enumeration of its size")
            else:
                assert_(f"__builtin_types_compatible_p(ours_{name}, {name})", f"{name}: the standard's type")
            continue
        m = re.search(r"(\w+)\(", stmt)
        assert m, stmt
        declared.add(m.group(1))
        # A struct parameter by its typedef name: its layout is checked above.
        for name in structs:
            stmt = stmt.replace(f"struct {name}", name)
        out.append(stmt + ";")
    assert functions and functions <= declared, f"not declared in {ours}: {sorted(functions - declared)}"
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("ours, official", [("avalanche_fmu.h", "fmi2Functions.h"), ("avalanche_fmu3.h", "fmi3Functions.h")])
def test_every_export_has_the_standards_signature_in_the_standards_header(tmp_path, ours, official):
    """Against the standard's own header (FMPy's copy), not the project's transcription of it."""
    source = tmp_path / f"check_{Path(ours).stem}.c"
    source.write_text(signature_check(ROOT / "include" / ours, FMI_HEADERS / official))
    run = subprocess.run(
        ["cc", "-std=gnu11", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "-I", str(FMI_HEADERS), str(source)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr + "\n" + source.read_text()
