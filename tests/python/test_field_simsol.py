"""The flow field of docs/model.md section 10, implemented here independently in numpy on the states of
the independent SciPy oracle (tests/data/reference), against what the CLI's `probe` and `compare`
give. Nothing here uses the Rust code's field: only docs/model.md's formulas and the oracle's states."""

import csv
import io
import json
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "tests" / "data" / "reference"
SCENARIO = ROOT / "examples" / "fig04_eps_xy_1.toml"  # the oracle's fig4_stick case (eps_x = 0.5)
TIGHT = ["--method", "dop853", "--rtol", "1e-12", "--atol", "1e-14"]


def oracle(name="fig4_stick"):
    with open(REF / f"{name}.csv") as f:
        rows = list(csv.DictReader(f))
    cols = ["x_c", "u_c", "g", "g_dot", "f", "f_dot"]
    return np.array([float(r["t"]) for r in rows]), np.array([[float(r[c]) for c in cols] for r in rows])


def field(state, x, y):
    """docs/model.md section 10: h, u, v at (x, y); zero (no material, no velocity) outside."""
    xc, uc, g, gd, f, fd = state
    nu, mu = (x - xc) / g, y / f
    s = 1.0 - nu**2 - mu**2
    inside = s > 0
    h = np.where(inside, s / (g * f), 0.0)
    u = np.where(inside, uc + gd * nu, 0.0)
    v = np.where(inside, fd * mu, 0.0)
    return h, u, v


def run(cli, *args):
    out = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, check=True)
    return out


POINTS = [(0.0, 0.0), (1.5, 0.3), (3.0, -0.8), (4.5, 0.1), (-0.5, 0.5)]


def test_probe_values_match_section_10_on_the_oracle_states(cli):
    at = [a for p in POINTS for a in ("--at", f"{p[0]},{p[1]}")]
    out = run(cli, "probe", SCENARIO, "--dimensionless", "--quiet", *TIGHT, *at)
    rows = list(csv.DictReader(io.StringIO(out.stdout)))
    assert list(rows[0].keys()) == ["t", "probe", "x", "y", "h", "u", "v"]
    t_ref, states = oracle()
    by_t = {round(t, 9): s for t, s in zip(t_ref, states)}
    worst = 0.0
    for r in rows:
        s = by_t[round(float(r["t"]), 9)]
        k = int(r["probe"])
        h, u, v = field(s, *POINTS[k])
        got = np.array([float(r["h"]), float(r["u"]), float(r["v"])])
        want = np.array([h, u, v])
        if (h > 0) != (got[0] > 0):
            # Only a point within the solvers' difference of the margin may disagree on it.
            xc, _, g, _, f, _ = s
            assert abs(1 - ((POINTS[k][0] - xc) / g) ** 2 - (POINTS[k][1] / f) ** 2) < 1e-9
            continue
        worst = max(worst, float(np.max(np.abs(got - want))))
    assert worst < 1e-9, worst


def test_the_volume_and_the_section_flux_of_section_10_integrate_to_the_pile(cli, tmp_path):
    """The depth integrates to pi/2 on a fine grid, and the flux the CLI reports through a section
    is the numerical integral of h u across it (midpoint sums here)."""
    t_ref, states = oracle()
    for s in states[::10]:
        xc, _, g, _, f, _ = s
        n = 1200
        xs = xc - g + (np.arange(n) + 0.5) * 2 * g / n
        ys = -f + (np.arange(n) + 0.5) * 2 * f / n
        X, Y = np.meshgrid(xs, ys)
        h, _, _ = field(s, X, Y)
        assert abs(h.sum() * (2 * g / n) * (2 * f / n) - np.pi / 2) < 2e-5
    sections = tmp_path / "sections.csv"
    run(cli, "probe", SCENARIO, "--dimensionless", "--quiet", *TIGHT, "--section", "2.0",
        "--sections-out", sections)
    rows = list(csv.DictReader(io.StringIO(sections.read_text())))
    by_t = {round(t, 9): s for t, s in zip(t_ref, states)}
    checked = 0
    for r in rows:
        s = by_t[round(float(r["t"]), 9)]
        f = s[4]
        y = -f + (np.arange(20000) + 0.5) * 2 * f / 20000
        h, u, _ = field(s, 2.0, y)
        q = float(np.sum(h * u) * 2 * f / 20000)
        assert abs(float(r["q"]) - q) < 1e-6, (r, q)
        checked += q > 0
    assert checked > 20


def hermite_front(t_ref, states, x):
    """The time the front x_c + g passes x, by cubic Hermite interpolation with its rate."""
    p, m = states[:, 0] + states[:, 2], states[:, 1] + states[:, 3]
    k = int(np.argmax(p >= x)) - 1
    h = t_ref[k + 1] - t_ref[k]
    lo, hi = 0.0, 1.0
    for _ in range(60):
        c = 0.5 * (lo + hi)
        v = ((2 * c**3 - 3 * c**2 + 1) * p[k] + (c**3 - 2 * c**2 + c) * h * m[k]
             + (-2 * c**3 + 3 * c**2) * p[k + 1] + (c**3 - c**2) * h * m[k + 1])
        lo, hi = (c, hi) if v < x else (lo, c)
    return t_ref[k] + h * lo


def test_located_arrival_and_peak_depth_agree_with_the_oracle(cli, tmp_path):
    summary = tmp_path / "s.json"
    at = [a for x in (2.0, 3.5) for a in ("--at", f"{x},0")]
    run(cli, "probe", SCENARIO, "--dimensionless", "--quiet", *TIGHT, *at, "--summary", summary,
        "-o", tmp_path / "p.csv")
    doc = json.loads(summary.read_text())
    t_ref, states = oracle()
    for p in doc["probes"]:
        x = p["x"]
        assert abs(p["arrival"] - hermite_front(t_ref, states, x)) < 1e-5, p
        # The peak depth on the centre line: the largest h over the oracle's rows cannot exceed
        # the located peak, and comes within the variation over one output interval.
        hs = np.array([field(s, x, 0.0)[0] for s in states])
        assert hs.max() <= p["peak_depth"]["value"] * (1 + 1e-9)
        assert hs.max() >= p["peak_depth"]["value"] * (1 - 1e-3)


def test_compare_finds_no_difference_on_a_raster_written_here_from_the_oracle(cli, tmp_path):
    t_ref, states = oracle()
    k = int(np.argmin(np.abs(t_ref - 5.0)))
    s = states[k]
    # The example's scales: L_x = L_y = 1 m (length_scale_m default), H = eps_x L_x = 0.5 m.
    cell, ncols, nrows, xll, yll = 0.02, 400, 180, -1.0, -1.8
    xs = xll + (np.arange(ncols) + 0.5) * cell
    ys = yll + (nrows - 1 - np.arange(nrows) + 0.5) * cell
    X, Y = np.meshgrid(xs, ys)
    depth = 0.5 * field(s, X, Y)[0]
    path = tmp_path / "python.asc"
    with open(path, "w") as f:
        f.write(f"ncols {ncols}\nnrows {nrows}\nxllcorner {xll}\nyllcorner {yll}\ncellsize {cell}\n"
                "NODATA_value -9999\n")
        np.savetxt(f, depth, fmt="%.17g")
    report = tmp_path / "c.json"
    run(cli, "compare", SCENARIO, *TIGHT, "--raster", path, "--time", t_ref[k], "--quantity", "depth",
        "--png", tmp_path / "d.png", "--json", report)
    j = json.loads(report.read_text())
    assert j["cells"] > 1000
    assert j["l1"] < 1e-9 and j["l2"] < 1e-9 and j["max"] < 1e-8, j
    # Shifted by one cell down-slope, the errors are what numpy says they are.
    shifted = np.roll(depth, 1, axis=1)
    with open(path, "w") as f:
        f.write(f"ncols {ncols}\nnrows {nrows}\nxllcorner {xll}\nyllcorner {yll}\ncellsize {cell}\n")
        np.savetxt(f, shifted, fmt="%.17g")
    run(cli, "compare", SCENARIO, *TIGHT, "--raster", path, "--time", t_ref[k], "--quantity", "depth",
        "--png", tmp_path / "d.png", "--json", report)
    j = json.loads(report.read_text())
    d = shifted - depth
    assert abs(j["l1"] - np.abs(d).sum() / np.abs(depth).sum()) < 1e-7
    assert abs(j["l2"] - np.sqrt((d**2).sum() / (depth**2).sum())) < 1e-7
