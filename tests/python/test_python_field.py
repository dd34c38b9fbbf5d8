"""The field of docs/model.md section 10 through the package is the core's: the CLI's probe CSV (depth
and velocity at points over time) to the rounding of the time's round trip through seconds, and
its located summary (arrival, passage end, peaks) exactly; it agrees with the run's own columns at
the centre and the front; the pressure is rho |u|^2 with the scenario's density; it broadcasts;
times outside the run and positions that are not finite are refused."""

import csv
import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import avalanche_simsol as av

# Most runs here leave the model's validity conditions: test_python_api.py tests the warnings.
pytestmark = pytest.mark.filterwarnings("ignore::avalanche_simsol.ValidityWarning")

ROOT = Path(__file__).resolve().parents[2]
PHYSICAL = ROOT / "examples" / "physical_100m.toml"
FIG4 = ROOT / "examples" / "fig04_eps_xy_1.toml"
POINTS = [(500.0, 0.0), (300.0, 40.0), (-20.0, 10.0)]


@pytest.fixture(scope="module")
def cli_probe(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("probe")
    at = [a for x, y in POINTS for a in ("--at", f"{x},{y}")]
    subprocess.run([cli, "probe", str(PHYSICAL), *at, "-q", "-o", str(d / "p.csv"), "--summary", str(d / "p.json")], check=True)
    with open(d / "p.csv") as f:
        rows = list(csv.DictReader(f))
    return rows, json.loads((d / "p.json").read_text())


def test_the_field_at_points_over_time_is_the_clis_probe_csv(cli_probe):
    rows, _ = cli_probe
    sol = av.simulate(av.Scenario.from_toml(PHYSICAL))
    t = np.array([float(r["time_s"]) for r in rows])
    x = np.array([float(r["x_m"]) for r in rows])
    y = np.array([float(r["y_m"]) for r in rows])
    h, u, v = sol.field(x, y, t)
    # The CLI evaluates at k*dt, this at (k*dt*T)/T: the same time to an ulp or two.
    for name, got in (("depth_m", h), ("u_m_per_s", u), ("v_m_per_s", v)):
        assert np.allclose([float(r[name]) for r in rows], got, rtol=1e-13, atol=1e-13), name
    assert (h > 0).any()


def test_the_located_probes_are_the_clis_summary(cli_probe):
    _, summary = cli_probe
    sol = av.simulate(av.Scenario.from_toml(PHYSICAL))
    p = sol.probes([x for x, _ in POINTS], [y for _, y in POINTS])
    for i, want in enumerate(summary["probes"]):
        assert p["arrival"][i] == want["arrival"] and p["passage_end"][i] == want["passage_end"]
        assert p["passages"][i] == want["passages"] and bool(p["covered_at_end"][i]) == want["covered_at_end"]
        for peak in ("peak_depth", "peak_speed", "peak_pressure"):
            assert p[peak][i] == want[peak]["value"], peak
        assert p["peak_depth_time"][i] == want["peak_depth"]["time"] and p["peak_speed_time"][i] == want["peak_speed"]["time"]
    never = sol.probes(5000.0, 0.0)
    assert math.isnan(never["arrival"]) and never["passages"] == 0 and math.isnan(never["peak_depth"])


def test_the_field_at_the_centre_and_the_front_is_the_runs_own_columns():
    sol = av.simulate(av.Scenario.from_toml(FIG4), dimensionless=True)
    t, xc, g = sol["t"], sol["x_c"], sol["g"]
    h, u, v = sol.field(xc, 0.0, t)
    assert np.allclose(h, 1.0 / (sol["g"] * sol["f"]), rtol=1e-14, atol=0) and np.allclose(u, sol["u_c"], rtol=1e-14, atol=1e-15)
    assert np.all(v == 0.0)
    inside = xc + g * (1 - 1e-9)
    _, u_front, _ = sol.field(inside, 0.0, t)
    assert np.allclose(u_front, sol["u_c"] + sol["g_dot"] * (1 - 1e-9), rtol=1e-13, atol=1e-14)
    h_out, u_out, v_out = sol.field(xc + g * 1.001, 0.0, t)
    assert not h_out.any() and not u_out.any() and not v_out.any()


def test_the_volume_of_the_field_is_the_piles_at_every_time():
    sol = av.simulate(av.Scenario.from_toml(FIG4), dimensionless=True)
    for k in (0, 40, 100):
        xc, g, f, t = sol["x_c"][k], sol["g"][k], sol["f"][k], sol["t"][k]
        n = 801
        x = np.linspace(xc - g, xc + g, n)
        y = np.linspace(-f, f, n)
        h, _, _ = sol.field(x[:, None], y[None, :], t)
        assert h.shape == (n, n)
        volume = np.trapezoid(np.trapezoid(h, y, axis=1), x)
        assert volume == pytest.approx(math.pi / 2, rel=1e-4)


def test_times_outside_the_run_and_positions_that_are_not_finite_are_refused():
    sol = av.simulate(av.Scenario.from_toml(FIG4), dimensionless=True)
    with pytest.raises(ValueError, match=r"t = 11 is not a time of this run: it covers \[0, 10\]"):
        sol.field(0.0, 0.0, 11.0)
    with pytest.raises(ValueError, match="is not a time of this run"):
        sol.field(0.0, 0.0, -1.0)
    with pytest.raises(ValueError, match="must be finite positions, not NaN"):
        sol.field(float("nan"), 0.0, 1.0)
    with pytest.raises(ValueError, match="must be finite positions, not inf"):
        sol.probes(0.0, float("inf"))
    with pytest.raises(TypeError, match="x must be numbers"):
        sol.field("here", 0.0, 1.0)
    with pytest.raises(ValueError, match="shape mismatch"):
        sol.field([1.0, 2.0], [1.0, 2.0, 3.0], 1.0)
    h, _, _ = sol.field(0.0, 0.0, sol["t"][-1])
    assert h.shape == ()


def test_the_peak_pressure_is_rho_times_the_squared_peak_speed_with_the_scenarios_density():
    base = av.Scenario.from_toml(PHYSICAL)
    x, y = [p[0] for p in POINTS], [p[1] for p in POINTS]
    light = av.simulate(base).probes(x, y)
    heavy = av.simulate(base.replace(density_kg_per_m3=450.0)).probes(x, y)
    assert base["density_kg_per_m3"] == 200.0
    reached = ~np.isnan(light["peak_speed"])
    assert reached.sum() >= 2
    assert np.array_equal(light["peak_speed"], heavy["peak_speed"], equal_nan=True)
    assert np.allclose(light["peak_pressure"][reached], 200.0 * light["peak_speed"][reached] ** 2, rtol=1e-12)
    assert np.allclose(heavy["peak_pressure"][reached], 450.0 * heavy["peak_speed"][reached] ** 2, rtol=1e-12)
    with pytest.raises(ValueError, match="density_kg_per_m3"):
        base.replace(density_kg_per_m3=0.5)
