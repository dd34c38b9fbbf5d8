"""Exceedance maps from Python: against the located peaks of single runs (sol.probes, the point
histories: an independent path through the core), additive over members, the Dask twin bit for bit,
the files and pictures, and bad input refused before any work."""

import math
from pathlib import Path

import numpy as np
import pytest

import avalanche_simsol as av

ROOT = Path(__file__).resolve().parents[2]
DAM = ROOT / "examples" / "physical_dam.toml"


def members(n, seed=5):
    rng = np.random.default_rng(seed)
    return {"bed_rear_deg": rng.uniform(23.0, 27.0, n), "voellmy_xi_m_per_s2": rng.lognormal(np.log(1000.0), 0.4, n)}


def test_a_map_is_the_members_located_peaks_thresholded_cell_by_cell():
    base = av.Scenario.from_toml(DAM)
    params = members(4)
    thresholds = [1e3, 3e4, 1e5]
    m = av.exceedance_map(base, params, quantity="pressure", thresholds=thresholds, cell=20.0)
    assert m.probability.shape == (3, len(m.y), len(m.x)) and m.members == 4
    xs, ys = np.meshgrid(m.x, m.y)
    expected = np.zeros(m.counts.shape, dtype=np.int64)
    near = np.zeros(m.counts.shape, dtype=bool)
    for i in range(4):
        s = base.replace(bed_rear_deg=params["bed_rear_deg"][i], voellmy_xi_m_per_s2=params["voellmy_xi_m_per_s2"][i])
        peak = np.nan_to_num(av.simulate(s).probes(xs, ys)["peak_pressure"], nan=0.0)
        for j, t in enumerate(thresholds):
            expected[j] += peak > t
            near[j] |= np.abs(peak - t) <= 1e-6 * t
    assert np.array_equal(m.counts[~near], expected[~near])
    assert near.sum() < 5 and (expected > 0).sum() > 500
    # Zones shrink as the threshold grows.
    assert np.all(np.diff(m.counts.astype(np.int64), axis=0) <= 0)


def test_counts_add_over_members_and_the_stderr_is_binomial():
    base = av.Scenario.from_toml(DAM)
    p = members(40)
    ext = (-150.0, 2600.0, -250.0, 250.0)
    kw = dict(quantity="depth", thresholds=[0.5, 3.0], cell=25.0, extent=ext)
    whole = av.exceedance_map(base, p, **kw)
    a = av.exceedance_map(base, {k: v[:13] for k, v in p.items()}, **kw)
    b = av.exceedance_map(base, {k: v[13:] for k, v in p.items()}, **kw)
    assert np.array_equal(whole.counts, a.counts + b.counts)
    pr = whole.probability
    assert np.allclose(whole.stderr, np.sqrt(pr * (1 - pr) / 40), rtol=0, atol=0)
    assert whole.outside == 0 and not whole.failed


def test_the_dask_map_is_the_local_map_bit_for_bit(tmp_path):
    distributed = pytest.importorskip("distributed")
    base = av.Scenario.from_toml(DAM)
    p = members(60, seed=9)
    kw = dict(quantity="pressure", thresholds=[1e3, 3e4], cell=20.0, frame="horizontal", min_depth=0.1)
    local = av.exceedance_map(base, p, **kw)
    import avalanche_simsol.dask as avd

    with distributed.Client(processes=False, n_workers=2, threads_per_worker=1, dashboard_address=None) as client:
        remote = avd.exceedance_map(base, p, client=client, chunk=7, **kw)
    assert local.grid == remote.grid
    assert np.array_equal(local.counts, remote.counts) and local.members == remote.members == 60
    paths = remote.to_asc(tmp_path)
    assert [q.name for q in paths] == ["exceedance_pressure_1000Pa.asc", "exceedance_pressure_30000Pa.asc"]
    head = paths[1].read_text().splitlines()[:5]
    assert head[0].split() == ["ncols", str(len(remote.x))] and head[1].split() == ["nrows", str(len(remote.y))]
    fig = remote.plot(tmp_path / "zones.png")
    assert (tmp_path / "zones.png").read_bytes()[1:4] == b"PNG" and fig is not None


def test_bad_input_is_refused_before_any_work():
    base = av.Scenario.from_toml(DAM)
    p = members(3)
    for kw, error, text in [
        (dict(thresholds=[1e3, float("nan")]), ValueError, "is not a positive pressure"),
        (dict(thresholds=[3e4, 1e3]), ValueError, "are not increasing"),
        (dict(thresholds=[]), ValueError, "0 thresholds given"),
        (dict(thresholds=[1e3], quantity="force"), ValueError, "quantity = 'force'"),
        (dict(thresholds=[1e3], frame="tilted"), ValueError, "frame = 'tilted'"),
        (dict(thresholds=[1e3], min_depth=-1.0), ValueError, "min_depth = -1.0"),
        (dict(thresholds=[1e3], cell=0.01, extent=(0.0, 1e4, -1e3, 1e3)), ValueError, "more than 10000000"),
    ]:
        with pytest.raises(error, match=text):
            av.exceedance_map(base, p, **kw)
    with pytest.raises(ValueError, match="0 members"):
        av.exceedance_map(base, {"bed_rear_deg": np.array([])}, thresholds=[1e3])
    with pytest.raises(TypeError, match="unknown key `friction`"):
        av.exceedance_map(base, {"friction": np.array([1.0])}, thresholds=[1e3])
    with pytest.raises(ValueError, match=r"member 1: .* 2 of 3 members are not valid"):
        av.exceedance_map(base, {"bed_rear_deg": np.array([25.0, 95.0, -3.0])}, thresholds=[1e3])
    assert math.isfinite(av.exceedance_map(base, p, thresholds=[1e3], cell=50.0).probability.max())


def test_the_hazard_example_draws_its_zones(tmp_path):
    import importlib.util

    spec = importlib.util.spec_from_file_location("hazard_zones", ROOT / "examples" / "python" / "hazard_zones.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    out = tmp_path / "zones.png"
    m = example.main(["--members", "200", "--cell", "4", "--out", str(out)])
    assert out.read_bytes()[1:4] == b"PNG" and m.members == 200 and not m.failed
    # The 1 kPa zone holds the 30 kPa zone.
    assert np.all(m.counts[0] >= m.counts[1]) and m.counts[0].max() == 200
