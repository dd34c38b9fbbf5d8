"""The hazard example (examples/python/runout_probability.py) runs on a small ensemble, locally and
on a Dask cluster given by its scheduler's address, and both give the same answer and a PNG."""

import subprocess
import sys
from pathlib import Path

import pytest
from distributed import LocalCluster

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "python" / "runout_probability.py"


def run(tmp_path, name, *flags):
    png = tmp_path / f"{name}.png"
    out = subprocess.run(
        [sys.executable, str(EXAMPLE), "--members", "3000", "--out", str(png), *flags],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return [line for line in out.splitlines() if "passes" in line or "failed" in line or "retreat" in line]


@pytest.fixture(scope="module")
def scheduler():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        yield cluster.scheduler_address


def test_the_example_answers_the_same_locally_and_on_a_dask_cluster(tmp_path, scheduler):
    local = run(tmp_path, "local")
    remote = run(tmp_path, "dask", "--dask", scheduler)
    assert local == remote
    assert "failed or refused: 0" in local[0] and "retreat of the front before deposit in 200 dense runs: 0 m" in local[1]
    assert len([line for line in local if "with probability" in line]) == 4


def test_the_examples_help_is_whole_and_its_picture_goes_to_the_current_directory(tmp_path):
    text = subprocess.run([sys.executable, str(EXAMPLE), "--help"], check=True, capture_output=True, text=True).stdout
    assert "uniform 30..36 deg" in text and "before they stop." in text  # the whole description
    options = text.split("\noptions:\n", 1)[1]
    for flag, words in (("--members N", "members of the ensemble"), ("--seed SEED", "seed"), ("--out PNG", "the picture")):
        assert words in options.split(flag, 1)[1].split("\n  -", 1)[0], flag
    tracked = (ROOT / "python" / "docs" / "runout_probability.png").read_bytes()
    subprocess.run([sys.executable, str(EXAMPLE), "--members", "300"], cwd=tmp_path, check=True, capture_output=True)
    assert (tmp_path / "runout_probability.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (ROOT / "python" / "docs" / "runout_probability.png").read_bytes() == tracked
