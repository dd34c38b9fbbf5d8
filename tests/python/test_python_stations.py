"""The whole scenario in Python: a file's probes, sections and grid kept; probes and sections given
to the constructors (positions or the file's tables), in repr, pickling, equality and replace; the
scenario's probes and sections after a run, equal to the CLI's summary of the same file; bad
stations refused before any work with the file reader's messages."""

import json
import math
import pickle
import subprocess
import sys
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
        # One name names one station's outputs (`dam.<quantity>`): twice the same is refused.
        (dict(probes=[{"name": "dam", "x_m": 1.0, "y_m": 0.0}, {"name": "dam", "x_m": 2.0, "y_m": 0.0}]), ValueError, r"probe 1 \(`dam`\): the name `dam` is also probe 0's: give each probe and section its own name"),
        (dict(probes=[(1.0, 0.0)], sections=[{"name": "probe1", "x_m": 5.0}]), ValueError, r"section 0 \(`probe1`\): the name `probe1` is also probe 0's"),
        (dict(probes=[{"name": "a b", "x_m": 1.0, "y_m": 0.0}]), ValueError, r"`name` = \"a b\" cannot name its outputs"),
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


def located_names(s, dimensionless=False):
    """The station outputs of `s` by the rule the issue states: "<station>.<quantity>", the unit
    suffix only for the physical result (written out here, not taken from the package)."""
    probe = ["arrival_time_s", "passage_end_s", "peak_depth_m", "peak_depth_time_s", "peak_speed_m_per_s", "peak_speed_time_s", "peak_pressure_pa", "peak_pressure_time_s"]
    section = ["first_s", "last_s", "volume_passed_m3"]
    strip = lambda q: q.removesuffix("_m_per_s").removesuffix("_s").removesuffix("_m").removesuffix("_pa").removesuffix("_m3") if dimensionless else q
    return [f"{p['name']}.{strip(q)}" for p in s.probes for q in probe] + [f"{c['name']}.{strip(q)}" for c in s.sections for q in section]


# Each located output and the column of sol.probes() / sol.sections() (and key of the CLI's
# summary) it is.
PROBE_OF = {"arrival_time": ("arrival", None), "passage_end": ("passage_end", None), "peak_depth": ("peak_depth", "value"), "peak_depth_time": ("peak_depth_time", "time"), "peak_speed": ("peak_speed", "value"), "peak_speed_time": ("peak_speed_time", "time"), "peak_pressure": ("peak_pressure", "value"), "peak_pressure_time": ("peak_pressure_time", "time")}
SECTION_OF = {"first": "first", "last": "last", "volume_passed": "volume_passed"}


def stem(name):
    q = name.split(".", 1)[1]
    for suffix in ("_m_per_s", "_m3", "_pa", "_s", "_m"):
        if q.endswith(suffix) and q.removesuffix(suffix) in {**PROBE_OF, **SECTION_OF}:
            return q.removesuffix(suffix)
    return q


def test_simulate_many_station_outputs_of_the_base_are_the_runs_and_the_clis_summary(dam_summary):
    s = av.Scenario.from_toml(DAM)
    names = located_names(s)
    assert s.station_outputs() == names and s.station_outputs(dimensionless=True) == located_names(s, True)
    assert av.Scenario.physical(**TRACK).station_outputs() == []
    run_columns = ["x_c_m", "front_m", "u_c_m_per_s", "mode"]
    batch = av.simulate_many(s, {"height_m": [s["height_m"]]}, outputs=[*names, *run_columns])
    assert batch.ok.all() and list(batch.outputs) == [*names, *run_columns]
    sol = av.simulate(s)
    probes, sections = sol.probes(), sol.sections()
    for name in names:
        station, q = name.split(".", 1)[0], stem(name)
        got = batch[name][0]
        if q in PROBE_OF:
            i = probes.names.index(station)
            column, peak_key = PROBE_OF[q]
            want = dam_summary["probes"][i]
            cli = want[column] if peak_key is None else want[column.removesuffix("_time")][peak_key]
            ours = probes[column][i]
        else:
            i = sections.names.index(station)
            cli, ours = dam_summary["sections"][i][SECTION_OF[q]], sections[SECTION_OF[q]][i]
        assert cli is not None and math.isfinite(got), name
        assert got == pytest.approx(ours, rel=1e-12, abs=0) and got == pytest.approx(cli, rel=1e-12, abs=0), name
    # The run's final values are the single run's last row.
    for c in run_columns:
        assert batch[c][0] == sol[c][-1], c
    assert batch["dam.peak_pressure_pa"][0] > 30e3 and batch["dam.arrival_time_s"][0] < batch["dam.passage_end_s"][0]


def test_station_outputs_of_a_seeded_sweep_are_each_members_single_run_physical_and_dimensionless():
    s = av.Scenario.from_toml(DAM)
    rng = np.random.default_rng(18)
    n = 8
    params = {"voellmy_xi_m_per_s2": rng.uniform(300.0, 3000.0, n), "bed_front_deg": rng.uniform(30.0, 38.0, n), "density_kg_per_m3": rng.uniform(150.0, 450.0, n)}
    # Weight at the edges: the slowest and the fastest member of the ranges.
    params["voellmy_xi_m_per_s2"][:2], params["bed_front_deg"][:2] = [300.0, 3000.0], [38.0, 30.0]
    for dimensionless in (False, True):
        names = located_names(s, dimensionless)
        batch = av.simulate_many(s, params, outputs=names, dimensionless=dimensionless)
        assert batch.ok.all()
        for i in range(n):
            one = av.simulate(s.replace(**{k: v[i] for k, v in params.items()}), dimensionless=dimensionless)
            probes, sections = one.probes(), one.sections()
            for name in names:
                station, q = name.split(".", 1)[0], stem(name)
                want = probes[PROBE_OF[q][0]][probes.names.index(station)] if q in PROBE_OF else sections[SECTION_OF[q]][sections.names.index(station)]
                got = batch[name][i]
                assert (math.isnan(got) and math.isnan(want)) or got == pytest.approx(want, rel=1e-12, abs=0), (i, name)


def test_a_member_the_pile_never_reaches_is_ok_with_nan_and_its_status_says_so():
    s = av.Scenario.from_toml(DAM)
    # On a 32 deg slope the pile moves but its front stays short of the dam by the end time; on
    # 26 deg (below the bed friction) it never moves.
    batch = av.simulate_many(s, {"angle_deg": [40.0, 32.0, 26.0]}, outputs=["dam.arrival_time_s", "dam.peak_pressure_pa", "dam_line.volume_passed_m3", "front_m"])
    assert batch.ok.all() and batch.errors == {}
    assert math.isfinite(batch["dam.arrival_time_s"][0]) and math.isnan(batch["dam.arrival_time_s"][1]) and math.isnan(batch["dam.peak_pressure_pa"][1])
    # Nothing crossed the section: the volume passed is 0, a value that occurs.
    assert batch["dam_line.volume_passed_m3"][1] == 0.0 and 500.0 < batch["front_m"][1] < 800.0
    assert batch.status[0] == "ok" and 0 not in batch.notes
    for i in (1, 2):
        assert batch.status[i] == batch.notes[i] == "ok: probe `dam` is never reached (NaN)"
    assert batch["front_m"][2] == s["semi_length_m"]
    assert "MemberFailure" not in repr(batch) and list(batch.to_pandas()["status"]) == list(batch.status)


def test_a_value_absent_from_a_run_whose_station_is_reached_is_named_in_the_status():
    d = av.Scenario.dimensionless(eps_x=0.5, eps_xy=1.0, xi=10.0, zeta_deg=40.0, phi_deg=35.0, delta_front_deg=35.0, delta_rear_deg=25.0, t_end=10.0, output_dt=0.1, probes=[(3.0, 0.5)], sections=[4.0])
    sol = av.simulate(d, dimensionless=True)
    # Still covered at the end: the probe has no passage end, the section no last crossing.
    assert sol.probes()["covered_at_end"][0] and sol.sections()["covered_at_end"][0]
    b = av.simulate_many(d, {"xi": [10.0]}, outputs=["probe1.arrival_time", "probe1.passage_end", "section1.last"], dimensionless=True)
    assert b.ok.all() and b["probe1.arrival_time"][0] == sol.probes()["arrival"][0]
    assert math.isnan(b["probe1.passage_end"][0]) and math.isnan(b["section1.last"][0])
    assert b.status[0] == (
        "ok: no `probe1.passage_end` in the run, the time the last material leaves the probe (none while still covered at the end); "
        "no `section1.last` in the run, the time the last material has crossed the section (none while material is on it at the end) (NaN)"
    )


def test_the_runout_is_the_deposits_front_and_nan_while_the_pile_moves():
    s = av.Scenario.physical(**TRACK)
    batch = av.simulate_many(s, {"angle_deg": [18.0, 60.0]}, outputs=["runout_m", "front_m", "mode", "x_c_m", "semi_length_m"], time_limit=None)
    assert batch.ok.all()
    # The 18 deg track stops the pile: the run-out is x_c + g L_x of the deposit, the front.
    assert batch["mode"][0] == "deposited" and batch["runout_m"][0] == batch["front_m"][0]
    assert batch["runout_m"][0] == pytest.approx(batch["x_c_m"][0] + batch["semi_length_m"][0], rel=1e-14)
    assert batch["mode"][1] != "deposited" and math.isnan(batch["runout_m"][1])
    assert "no `runout_m`: the pile still moves at the end time" in batch.status[1] and batch.status[0] == "ok"
    d = av.simulate_many(s, {"angle_deg": [18.0]}, outputs=["runout", "x_c", "g"], dimensionless=True)
    assert d["runout"][0] == d["x_c"][0] + d["g"][0] and d["runout"][0] == pytest.approx(batch["runout_m"][0] / s["semi_length_m"], rel=1e-12)


def test_an_unknown_output_lists_the_valid_ones_with_the_scenarios_stations():
    s = av.Scenario.from_toml(DAM)
    with pytest.raises(ValueError, match=r"`dam.arival_time_s` is not an output: the outputs are time_s, .*dam\.arrival_time_s, .*dam_east_60m\.peak_pressure_pa, .*dam_line\.volume_passed_m3, runout_m$"):
        av.simulate_many(s, {"height_m": [10.0]}, outputs=["dam.arival_time_s"])
    with pytest.raises(ValueError, match=r"`dam.arrival_time` is an output of the dimensionless results: pass dimensionless=True"):
        av.simulate_many(s, {"height_m": [10.0]}, outputs=["dam.arrival_time"])
    with pytest.raises(ValueError, match=r"`runout_m` is an output of the physical results: pass dimensionless=False"):
        av.simulate_many(s, {"height_m": [10.0]}, outputs=["runout_m"], dimensionless=True)
    # Without stations, no station outputs (the scenario's own list).
    with pytest.raises(ValueError, match=r"`dam.arrival_time_s` is not an output: the outputs are time_s, .*events, runout_m$"):
        av.simulate_many(av.Scenario.physical(**TRACK), {"height_m": [2.0]}, outputs=["dam.arrival_time_s"])


def test_the_readmes_hazard_question_runs_and_prints_what_the_readme_says():
    text = (ROOT / "python" / "README.md").read_text()
    part = text.split("## The hazard question", 1)[1]
    code = part.split("```python\n", 1)[1].split("```", 1)[0]
    printed = " ".join(part.split("```", 2)[2].split("`", 2)[1].split())
    out = subprocess.run([sys.executable, "-W", "ignore", "-c", code], cwd=ROOT, check=True, capture_output=True, text=True).stdout
    assert " ".join(out.split()) == printed
    # The root README asks the same question with the same call.
    root = (ROOT / "README.md").read_text()
    assert code.split("b = ", 1)[1].split(")\n", 1)[0] in root
