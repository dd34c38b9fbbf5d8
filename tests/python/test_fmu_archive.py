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
