"""The flow codes' frame: the CLI's rasters in the horizontal projection and with vertical
thickness against an independent NumPy evaluation of the field (depth (1 - nu^2 - mu^2)/(g f) at
x = X / cos(zeta), from the run's own dimensionless state), the volume identity in the four
frames, and a raster written with AvaFrame's conventions (header by cell centres, horizontal
coordinates, peak pressure in kPa, NAME_ppr) compared with `compare --frame horizontal --peak`."""

import csv
import json
import math
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DAM = ROOT / "examples" / "physical_dam.toml"
# The dam's scales: L_x = L_y = 100 m, H = 10 m, g = 9.81 m/s^2, slope 40 deg.
LX, LY, H, G, ZETA = 100.0, 100.0, 10.0, 9.81, math.radians(40.0)
T = math.sqrt(LX / G)


def run(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, check=True)


def read_asc(path):
    lines = Path(path).read_text().splitlines()
    head = {k.lower(): float(v) for k, v in (lines[i].split() for i in range(6))}
    values = np.loadtxt(lines[6:], ndmin=2)
    return head, values


def state_at(cli, tmp_path, t_s):
    """The run's dimensionless state at t_s (its own CSV): x_c, g, f."""
    out = tmp_path / "run.csv"
    run(cli, "run", DAM, "--dimensionless", "--dt", t_s, "-o", out, "--quiet")
    rows = list(csv.DictReader(out.open()))
    row = min(rows, key=lambda r: abs(float(r["t"]) * T - t_s))
    assert abs(float(row["t"]) * T - t_s) < 1e-9
    return float(row["x_c"]), float(row["g"]), float(row["f"])


def test_horizontal_rasters_with_vertical_thickness_are_section_10_at_x_over_cos_zeta(cli, tmp_path):
    t = 20.0
    xc, g, f = state_at(cli, tmp_path, t)
    volume = math.pi * H * LX * LY / 2
    factors = {("plane", "normal"): 1.0, ("plane", "vertical"): math.cos(ZETA),
               ("horizontal", "normal"): 1 / math.cos(ZETA), ("horizontal", "vertical"): 1.0}
    for (frame, thickness), k in factors.items():
        d = tmp_path / f"{frame}-{thickness}"
        run(cli, "field", DAM, "--times", t, "--cell", 4, "--no-plots", "--frame", frame, "--thickness", thickness,
            "-o", d, "--quiet")
        head, depth = read_asc(d / "depth_t20s.asc")
        ncols, nrows, cell = int(head["ncols"]), int(head["nrows"]), head["cellsize"]
        X = head["xllcorner"] + (np.arange(ncols) + 0.5) * cell
        Y = head["yllcorner"] + (nrows - 1 - np.arange(nrows) + 0.5) * cell
        XX, YY = np.meshgrid(X, Y)
        x = XX / (math.cos(ZETA) if frame == "horizontal" else 1.0)
        nu, mu = (x / LX - xc) / g, YY / LY / f
        h = H * np.maximum(1 - nu**2 - mu**2, 0.0) / (g * f)
        want = h / math.cos(ZETA) if thickness == "vertical" else h
        assert np.max(np.abs(depth - want)) < 1e-7 * H, (frame, thickness)
        # The volume identity: the raster's sum times the frame's factor is the pile's volume.
        v = depth.sum() * cell * cell * k
        assert abs(v - volume) < 2e-3 * volume, (frame, thickness, v, volume)


def test_an_avaframe_convention_peak_raster_compares_to_its_rounding(cli, tmp_path):
    # Our peak pressure in the horizontal frame, written as AvaFrame writes a result: the header
    # by cell centres, NODATA -9999, rows from the north, values in kPa to 4 decimals, NAME_ppr.asc.
    d = tmp_path / "ours"
    run(cli, "field", DAM, "--cell", 5, "--no-plots", "--frame", "horizontal", "--names", "avaframe", "-o", d,
        "--quiet")
    head, ppr = read_asc(d / "physical_dam_ppr.asc")
    assert (d / "physical_dam_pft.asc").exists() and (d / "physical_dam_pfv.asc").exists()
    cell = head["cellsize"]
    path = tmp_path / "relAlr_null_dfa_ppr.asc"
    with open(path, "w") as fh:
        fh.write(f"ncols {int(head['ncols'])}\nnrows {int(head['nrows'])}\n"
                 f"xllcenter {head['xllcorner'] + cell / 2}\nyllcenter {head['yllcorner'] + cell / 2}\n"
                 f"cellsize {cell}\nnodata_value -9999\n")
        np.savetxt(fh, np.round(ppr, 4), fmt="%.4f")
    report = tmp_path / "c.json"
    run(cli, "compare", DAM, "--peak", "--raster", path, "--quantity", "pressure", "--pressure-unit", "kpa",
        "--frame", "horizontal", "--png", tmp_path / "c.png", "--json", report, "--quiet")
    j = json.loads(report.read_text())
    assert j["peak"] and j["unit"] == "kPa" and j["cells"] > 1000
    # Rounded to 5e-5 kPa (and ours written to 9 digits) of peaks near 160 kPa.
    assert j["max_abs_difference"] <= 5e-5 + 1e-8 * 200 and j["l1"] < 1e-6, j
    # The same raster read as if it were on the plane is far off: the frame matters.
    run(cli, "compare", DAM, "--peak", "--raster", path, "--quantity", "pressure", "--pressure-unit", "kpa",
        "--png", tmp_path / "c.png", "--json", report, "--quiet")
    assert json.loads(report.read_text())["l1"] > 0.05
