"""The hazard example (examples/python/runout_probability.py) runs on a small ensemble, locally and
on a Dask cluster given by its scheduler's address, and both give the same answer and a PNG; its
dam's answers agree with the run-outs (the front on the axis reaches the dam exactly when the
deposit's front lies at or beyond it) and its Monte Carlo band is the Wilson interval."""

import importlib.util
import math
import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from distributed import LocalCluster

import avalanche_simsol as av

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
    return [line for line in out.splitlines() if any(w in line for w in ("passes", "failed", "retreat", "dam"))]


@pytest.fixture(scope="module")
def scheduler():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        yield cluster.scheduler_address


def test_the_example_answers_the_same_locally_and_on_a_dask_cluster(tmp_path, scheduler):
    local = run(tmp_path, "local")
    remote = run(tmp_path, "dask", "--dask", scheduler)
    assert local == remote
    assert "failed or refused: 0" in local[0] and "retreat of the front before deposit in 200 dense runs: 0 m" in local[1]
    assert len([line for line in local if "the front passes" in line]) == 4
    dam = [line for line in local if "dam" in line]
    assert len(dam) == 3 and "the dam at 120 m: reached with probability" in dam[0] and "arrival at the dam" in dam[1]
    for line in (dam[0], dam[2]):
        p, lo, hi = map(float, re.search(r"probability ([0-9.]+) \(95 % band ([0-9.]+)\.\.([0-9.]+)\)", line).groups())
        assert 0 < lo < p < hi < 1, line


def example():
    spec = importlib.util.spec_from_file_location("runout_probability", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_dam_is_reached_exactly_by_the_members_whose_deposit_reaches_it():
    ex = example()
    params = ex.members(2000, 7)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", av.ValidityWarning)
        batch = av.simulate_many(ex.TRACK, params, outputs=ex.OUTPUTS, rtol=ex.RTOL)
    assert batch.ok.all()
    dam = ex.TRACK.probes[0]["x_m"]
    reached = np.isfinite(batch["dam.arrival_time_s"])
    runout = batch["runout_m"]
    # The front never retreats (the example checks it): reaching the dam is the deposit's front
    # lying at or past it; members within rounding of the dam are left out.
    clear = np.abs(runout - dam) > 1e-6 * dam
    assert 0.2 < reached.mean() < 0.95 and np.array_equal(reached[clear], runout[clear] >= dam)
    # A member that reaches the dam has a peak pressure there; the others' is NaN (ok, noted).
    assert np.isfinite(batch["dam.peak_pressure_pa"][reached]).all() and np.isnan(batch["dam.peak_pressure_pa"][~reached]).all()
    assert all("probe `dam` is never reached" in batch.status[i] for i in np.flatnonzero(~reached))


def test_the_examples_band_is_the_wilson_interval():
    ex = example()
    # Wilson's 95 % interval worked by hand: 50 in 100 is 0.4038..0.5962, 0 in 10 is 0..0.2775.
    lo, hi = ex.wilson(50, 100)
    assert math.isclose(lo, 0.4038, abs_tol=1e-4) and math.isclose(hi, 0.5962, abs_tol=1e-4)
    lo, hi = ex.wilson(0, 10)
    assert abs(lo) < 1e-15 and math.isclose(hi, 0.2775, abs_tol=1e-4)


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
