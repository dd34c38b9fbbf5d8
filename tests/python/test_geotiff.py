"""`field --format tif` writes GeoTIFFs a GIS reads: read here by tifffile (an independent TIFF and
GeoTIFF reader), each holds the same values as the ESRI ASCII grid of the same run (to the 9
significant digits the grid is written with), row by row from the top, georeferenced by the cell
size and the upper-left corner of the grid's header, in metres, cells as areas."""

import subprocess

import numpy as np
import tifffile

from conftest import ROOT


def read_asc(path):
    lines = path.read_text().splitlines()
    header = {line.split()[0].lower(): float(line.split()[1]) for line in lines[:6]}
    return header, np.array([[float(v) for v in line.split()] for line in lines[6:]])


def test_geotiffs_hold_the_ascii_grids_values_and_georeferencing(cli, tmp_path):
    scenario = ROOT / "examples" / "physical_dam.toml"
    for fmt in ["asc", "tif"]:
        subprocess.run(
            [cli, "field", scenario, "-o", tmp_path / fmt, "--format", fmt, "--cell", "10", "--no-plots", "-q"],
            check=True,
        )
    tifs = sorted(p.name for p in (tmp_path / "tif").iterdir())
    assert tifs == sorted(p.name.replace(".asc", ".tif") for p in (tmp_path / "asc").iterdir())
    assert "peak_pressure.tif" in tifs and len(tifs) == 3 * 5 + 3  # depth, speed, pressure at 5 times; 3 peak maps
    for name in tifs:
        header, grid = read_asc(tmp_path / "asc" / name.replace(".tif", ".asc"))
        with tifffile.TiffFile(tmp_path / "tif" / name) as tif:
            values = tif.pages[0].asarray()
            geo = tif.geotiff_metadata
        assert values.dtype == np.float64 and values.shape == (header["nrows"], header["ncols"])
        np.testing.assert_allclose(values, grid, rtol=5e-9, atol=0)
        assert (values == 0).sum() == (grid == 0).sum()
        top = header["yllcorner"] + header["nrows"] * header["cellsize"]
        assert geo["ModelPixelScale"] == [header["cellsize"], header["cellsize"], 0.0]
        assert geo["ModelTiepoint"] == [0.0, 0.0, 0.0, header["xllcorner"], top, 0.0]
        assert geo["GTModelTypeGeoKey"] == 1 and geo["GTRasterTypeGeoKey"] == 1
        assert geo["ProjLinearUnitsGeoKey"] == 9001 and geo["ProjectedCSTypeGeoKey"] == 32767
        assert geo["GTCitationGeoKey"].startswith("avalanche-simsol raster frame: X down-slope, Y across")
