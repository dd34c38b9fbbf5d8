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
