"""The whole scenario in Python: a file's probes, sections and grid kept; probes and sections given
to the constructors (positions or the file's tables), in repr, pickling, equality and replace; the
scenario's probes and sections after a run, equal to the CLI's summary of the same file; bad
stations refused before any work with the file reader's messages."""

import json
import math
import pickle
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest

import avalanche_simsol as av

pytestmark = pytest.mark.filterwarnings("ignore::avalanche_simsol.ValidityWarning")

ROOT = Path(__file__).resolve().parents[2]
DAM = ROOT / "examples" / "physical_dam.toml"
PILE = dict(semi_length_m=30.0, semi_width_m=20.0, height_m=2.0, internal_deg=33.0, bed_front_deg=24.0, bed_rear_deg=22.0)
TRACK = dict(**PILE, voellmy_xi_m_per_s2=1000.0, angle_deg=18.0, initial_speed_m_per_s=25.0, t_end_s=60.0, output_dt_s=1.0)


def test_from_toml_keeps_the_files_probes_sections_and_grid():
    s = av.Scenario.from_toml(DAM)
    file = tomllib.loads(DAM.read_text())
    assert s.probes == file["probe"] and s.sections == file["section"]
    assert s.grid == {"x0_m": 0.0, "y0_m": 0.0}
    again = s.replace(height_m=8.0)
    assert again.probes == s.probes and again.sections == s.sections and again["height_m"] == 8.0


def test_the_constructors_take_probes_and_sections_as_positions_or_tables():
    s = av.Scenario.physical(**TRACK, probes=[(150.0, 0.0), {"name": "dam", "x_m": 160.0, "y_m": 5.0}], sections=[120.0, {"name": "road", "x_m": 90.0}], grid={"x0_m": 10.0, "y0_m": -2.0})
    assert s.probes == [{"name": "probe1", "x_m": 150.0, "y_m": 0.0}, {"name": "dam", "x_m": 160.0, "y_m": 5.0}]
    assert s.sections == [{"name": "section1", "x_m": 120.0}, {"name": "road", "x_m": 90.0}] and s.grid == {"x0_m": 10.0, "y0_m": -2.0}
    d = av.Scenario.dimensionless(eps_x=0.5, eps_xy=1.0, xi=10.0, zeta_deg=40.0, phi_deg=35.0, delta_front_deg=35.0, delta_rear_deg=25.0, t_end=10.0, output_dt=0.1, probes=[(3.0, 0.5)], sections=[4.0])
    assert d.probes == [{"name": "probe1", "x": 3.0, "y": 0.5}] and d.sections == [{"name": "section1", "x": 4.0}]
    for scenario in (s, d, av.Scenario.from_toml(DAM)):
        again = eval(repr(scenario), {"Scenario": av.Scenario})
        assert (again.probes, again.sections, again.grid) == (scenario.probes, scenario.sections, scenario.grid)
        back = pickle.loads(pickle.dumps(scenario))
        assert back == scenario and hash(back) == hash(scenario) and back.probes == scenario.probes
    assert "probes=[{'name': 'probe1', 'x_m': 150.0, 'y_m': 0.0}" in repr(s) and "grid={'x0_m': 10.0" in repr(s)
    assert s != av.Scenario.physical(**TRACK) and av.Scenario.physical(**TRACK).probes == []


def test_bad_stations_are_refused_before_any_work_with_the_files_messages():
    bad = [
        (dict(probes=[(1.0, 2.0, 3.0)]), TypeError, r"probe 1 = \(1.0, 2.0, 3.0\) is not a probe: give \(x, y\) or \{\"name\""),
        (dict(probes=["dam"]), TypeError, "probe 1 = 'dam' is not a probe"),
        (dict(probes=(5.0, 0.0)), TypeError, "probe 1 = 5.0 is not a probe"),
        (dict(probes={"name": "dam"}), TypeError, "probes must be a list, not dict"),
        (dict(sections=[(1.0, 2.0)]), TypeError, r"section 1 = \(1.0, 2.0\) is not a section: give x or"),
        (dict(probes=[{"name": "dam", "x_m": 1.0, "z_m": 0.0}]), ValueError, r"unknown key `z_m` in \[\[probe\]\] 0"),
        (dict(probes=[{"x_m": 1.0, "y_m": 0.0}]), ValueError, r"\[\[probe\]\] 0: `name` is missing"),
        (dict(probes=[{"name": "dam", "x_m": 1e12, "y_m": 0.0}]), ValueError, r"`x_m` = 1e12 m is out of range"),
        (dict(probes=[{"name": "dam", "x_m": "far", "y_m": 0.0}]), ValueError, r"`x_m` = \"far\" is not a number"),
        (dict(probes=[{"name": "dam", "x_m": [1.0], "y_m": 0.0}]), TypeError, r"\[\[probe\]\] 0: `x_m` = \[1.0\] is not a number or a name"),
        (dict(sections=[{"name": "road", "x_m": float("nan")}]), ValueError, r"`x_m` = nan m is out of range"),
        (dict(grid=[1.0, 2.0]), TypeError, "grid must be a dict"),
    ]
    for kwargs, error, message in bad:
        with pytest.raises(error, match=message):
            av.Scenario.physical(**TRACK, **kwargs)


@pytest.fixture(scope="module")
def dam_summary(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("dam")
    subprocess.run([cli, "probe", str(DAM), "-q", "-o", str(d / "p.csv"), "--summary", str(d / "p.json")], check=True)
    return json.loads((d / "p.json").read_text())


def test_the_scenarios_probes_and_sections_after_a_run_are_the_clis_summary(dam_summary):
    s = av.Scenario.from_toml(DAM)
    sol = av.simulate(s)
    probes, sections = sol.probes(), sol.sections()
    assert probes.names == ["dam", "dam_east_60m"] and sections.names == ["dam_line"]
    for i, want in enumerate(dam_summary["probes"]):
        assert probes["arrival"][i] == want["arrival"] and probes["passage_end"][i] == want["passage_end"]
        assert probes["passages"][i] == want["passages"] and bool(probes["covered_at_end"][i]) == want["covered_at_end"]
        for peak in ("peak_depth", "peak_speed", "peak_pressure"):
            assert probes[peak][i] == want[peak]["value"], peak
        assert probes["peak_depth_time"][i] == want["peak_depth"]["time"]
        assert probes["peak_speed_time"][i] == probes["peak_pressure_time"][i] == want["peak_speed"]["time"]
    for i, want in enumerate(dam_summary["sections"]):
        for ours, theirs in (("first", "first"), ("last", "last"), ("volume_passed", "volume_passed"), ("volume_total", "volume_total")):
            got, expected = sections[ours][i], want[theirs]
            assert (math.isnan(got) and expected is None) or got == expected, ours
    # The probes by name are the points at their positions.
    at = sol.probes([p["x_m"] for p in s.probes], [p["y_m"] for p in s.probes])
    for k in probes:
        assert np.array_equal(probes[k], at[k], equal_nan=True), k
    frame = probes.to_pandas()
    assert list(frame.index) == ["dam", "dam_east_60m"] and frame.index.name == "name" and "peak_pressure_time" in frame.columns
    assert list(sections.to_pandas().columns) == ["first", "last", "covered_at_end", "volume_passed", "volume_total"]
    # The volume that crossed the dam line is at most the pile's: pi/2 H L_x L_y in m^3.
    total = math.pi / 2 * s["height_m"] * s["semi_length_m"] * s["semi_width_m"]
    assert sections["volume_total"][0] == pytest.approx(total, rel=1e-12) and 0 < sections["volume_passed"][0] <= total * (1 + 1e-12)
