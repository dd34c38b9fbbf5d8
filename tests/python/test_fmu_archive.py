"""What each archive holds besides the model: a library built for glibc 2.17 (it loads on older
Linux distributions than the build machine's), the licence texts, and a documentation page with
the version and every enumeration's values."""

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT

ARCHIVES = [ROOT / "target" / "fmu" / "avalanche_simsol.fmu", ROOT / "target" / "fmu" / "avalanche_simsol_fmi3.fmu"]
OLDEST_GLIBC = (2, 17)


@pytest.fixture(scope="module", params=ARCHIVES, ids=["fmi2", "fmi3"])
def archive(request, fmu_path):
    return zipfile.ZipFile(request.param)


def glibc_versions(library):
    """Each GLIBC_x.y version the library's dynamic symbols need, with those symbols."""
    objdump = shutil.which("objdump")
    assert objdump, "objdump (binutils) is needed"
    out = subprocess.run([objdump, "-T", str(library)], capture_output=True, text=True, check=True).stdout
    needs = {}
    for line in out.splitlines():
        m = re.search(r"\bGLIBC_(\d+)\.(\d+)(?:\.(\d+))?\b.*?(\S+)$", line)
        if m:
            needs.setdefault((int(m[1]), int(m[2])), []).append(m[4])
    return needs


def test_every_linux_library_needs_at_most_glibc_2_17(archive, tmp_path):
    libraries = [n for n in archive.namelist() if n.startswith("binaries/") and n.endswith(".so")]
    assert libraries
    for name in libraries:
        library = Path(archive.extract(name, tmp_path))
        needs = glibc_versions(library)
        assert needs, f"{name}: no versioned glibc symbol found"
        above = {f"GLIBC_{a}.{b}": syms for (a, b), syms in needs.items() if (a, b) > OLDEST_GLIBC}
        assert not above, f"{name} needs a glibc newer than 2.17 (build it with scripts/build-fmu.sh): {above}"


def test_the_licences_and_the_documentation_are_in_each_archive(archive):
    names = archive.namelist()
    for licence in ["LICENSE-MIT", "LICENSE-APACHE"]:
        assert archive.read(f"documentation/licenses/{licence}") == (ROOT / licence).read_bytes()
    page = archive.read("documentation/index.html").decode()
    version = re.search(r'^version = "([^"]+)"', (ROOT / "Cargo.toml").read_text(), re.M)[1]
    assert f"avalanche_simsol FMU {version}." in page
    assert "<!-- generated" not in page
    for value, name in [(1, "rk4"), (5, "auto"), (1, "rest"), (5, "deposited")]:
        assert f"<tr><td>{value}</td><td><code>{name}</code></td>" in page, name
    assert "modelDescription.xml" in names


def test_the_model_icon_is_a_png_where_each_version_looks_for_it(archive):
    name = "model.png" if archive.filename.endswith("simsol.fmu") else "terminalsAndIcons/icon.png"
    png = archive.read(name)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[12:16] == b"IHDR"
    assert int.from_bytes(png[16:20], "big") == int.from_bytes(png[20:24], "big") == 128


def test_the_reference_results_are_what_the_fmu_computes_for_its_default_experiment(archive):
    """extra/org.fmi-standard.fmi-ls-ref/: the layered standard's manifest, and reference.csv
    (from the native simulation) against the FMU's own run of the default experiment."""
    import xml.etree.ElementTree as ET

    import numpy as np
    from fmpy import simulate_fmu

    folder = "extra/org.fmi-standard.fmi-ls-ref"
    manifest = ET.fromstring(archive.read(f"{folder}/fmi-ls-manifest.xml"))
    ls = "{http://fmi-standard.org/fmi-ls-manifest}"
    assert manifest.tag == "fmiLayeredStandardManifest"
    assert manifest.get(f"{ls}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert manifest.get(f"{ls}fmi-ls-version") and manifest.get(f"{ls}fmi-ls-description")
    lines = archive.read(f"{folder}/reference.csv").decode().splitlines()
    header = lines[0].split(",")
    reference = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    assert header[0] == "time" and len(reference) == 121 and reference[-1, 0] == 60.0
    run = simulate_fmu(archive.filename, fmi_type="CoSimulation", output=header[1:])
    assert list(run["time"]) == list(reference[:, 0])
    # The same integrator on the same steps: equal, but for the last row, where the FMU's run stops
    # its steps at the experiment's stop time (within 10 x rtol; measured 1.0e-9 of the scale).
    for k, name in enumerate(header[1:], start=1):
        got, want = np.asarray(run[name], dtype=float), reference[:, k]
        scale = max(1.0, np.abs(want).max())
        assert np.array_equal(got[:-1], want[:-1]), name
        assert abs(got[-1] - want[-1]) <= 1e-7 * scale, name
