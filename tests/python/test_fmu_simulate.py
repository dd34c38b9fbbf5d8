"""fmpy.simulate_fmu against the native run of the same scenario (the CLI's CSV), for several
scenarios and communication step sizes; and communication-step independence (h = 0.001 s
against h = 5 s)."""

import csv
import math
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import output_names

MODES = ["rest", "extend", "contract", "stick", "deposited"]

# name: (FMU start values, t_end [s], output_dt [s], CLI run options)
SCENARIOS = {
    "default": ({}, 60.0, 0.5, {}),
    "fig4": ({"pile.height": 50.0, "friction.voellmy_xi": 10 * 9.81 / 0.5}, 31.9, 0.25, {}),
    "narrow": ({"pile.semi_width": 50.0, "slope.angle": math.radians(35.0)}, 40.0, 0.5, {}),
    "no_drag_dop853": ({"friction.voellmy_xi": math.inf, "run.method": 3, "run.rtol": 1e-10}, 20.0, 0.5, {"method": "dop853", "rtol": 1e-10}),
    "rodas4": ({"run.method": 4}, 30.0, 1.0, {"method": "rodas4"}),
    "gentle_rest": ({"slope.angle": math.radians(28.0)}, 10.0, 1.0, {}),
    "run_out_deposit": ({"slope.angle": math.radians(25.0), "pile.initial_speed": 15.0, "friction.voellmy_xi": 500.0}, 30.0, 0.5, {}),
}


def scenario_toml(values, t_end, dt, run):
    v = {
        "pile.semi_length": 100.0,
        "pile.semi_width": 100.0,
        "pile.height": 10.0,
        "pile.gravity": 9.81,
        "friction.internal": math.radians(35),
        "pile.initial_speed": 0.0,
        "slope.angle": math.radians(40),
        "friction.bed_front": math.radians(35),
        "friction.bed_rear": math.radians(25),
        "friction.voellmy_xi": 1000.0,
    }
    v.update({k: x for k, x in values.items() if k in v})
    xi = '"inf"' if math.isinf(v["friction.voellmy_xi"]) else repr(v["friction.voellmy_xi"])
    lines = [
        "[pile]",
        f"semi_length_m = {v['pile.semi_length']!r}",
        f"semi_width_m = {v['pile.semi_width']!r}",
        f"height_m = {v['pile.height']!r}",
        f"initial_speed_m_per_s = {v['pile.initial_speed']!r}",
        f"gravity_m_per_s2 = {v['pile.gravity']!r}",
        "[friction]",
        f"internal_deg = {math.degrees(v['friction.internal'])!r}",
        f"bed_front_deg = {math.degrees(v['friction.bed_front'])!r}",
        f"bed_rear_deg = {math.degrees(v['friction.bed_rear'])!r}",
        f"voellmy_xi_m_per_s2 = {xi}",
        "[slope]",
        f"angle_deg = {math.degrees(v['slope.angle'])!r}",
        "[run]",
        f"t_end_s = {t_end!r}",
        f"output_dt_s = {dt!r}",
    ]
    for k, x in run.items():
        lines.append(f"{k} = {x!r}" if not isinstance(x, str) else f'{k} = "{x}"')
    return "\n".join(lines) + "\n"


def run_cli(cli, tmp_path, name):
    values, t_end, dt, run = SCENARIOS[name]
    path = tmp_path / f"{name}.toml"
    path.write_text(scenario_toml(values, t_end, dt, run))
    out = tmp_path / f"{name}.csv"
    subprocess.run([cli, "run", str(path), "-o", str(out), "-q"], check=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return rows


def csv_column(name, unit):
    if unit in (None, "", "1"):
        return name
    return f"{name}_{unit.replace('/', '_per_')}"


@pytest.mark.parametrize("name", list(SCENARIOS))
@pytest.mark.parametrize("factor", [1.0, 0.2, 2.0])
def test_simulate_fmu_matches_the_native_run(fmu_path, model_description, cli, tmp_path, name, factor):
    values, t_end, dt, _ = SCENARIOS[name]
    rows = run_cli(cli, tmp_path, name)
    h = dt * factor
    # The tolerance given to fmi2SetupExperiment replaces the rtol parameter: give the same one.
    rtol = values.get("run.rtol", 1e-8)
    res = simulate_fmu(fmu_path, start_values=dict(values), stop_time=t_end, output_interval=h, relative_tolerance=rtol)
    assert abs(res["time"][-1] - t_end) < 1e-9
    vars_ = {v.name: v for v in model_description.modelVariables}
    reals = output_names(model_description)
    # The run's CSV has no probes or sections (test_fmu_stations.py compares them with `probe`).
    physical = [n for n in reals if vars_[n].unit is not None and not n.startswith(("probe[", "section["))]
    compared = 0
    for row in rows:
        t = float(row["time_s"])
        k = np.nonzero(np.isclose(res["time"], t, rtol=0, atol=1e-9))[0]
        if len(k) == 0:
            continue
        r = res[k[0]]
        compared += 1
        for n in physical:
            native = float(row[csv_column(n, vars_[n].unit)])
            scale = max(1.0, max(abs(float(x[csv_column(n, vars_[n].unit)])) for x in rows))
            # Same grid: the same arithmetic; other grids: within the integration tolerance.
            tol = 1e-12 if factor == 1.0 else 1e-6
            assert abs(r[n] - native) <= tol * scale, f"{name}, h = {h}: {n} at t = {t}: FMU {r[n]} vs native {native}"
        assert MODES[r["mode"] - 1] == row["mode"], f"mode at t = {t}"
        assert MODES[r["mode_y"] - 1] == row["mode_y"], f"mode_y at t = {t}"
        assert int(r["moving"]) == int(row["moving"]) and int(r["valid"]) == int(row["valid"])
        assert int(r["events"]) == int(row["events"]), f"events at t = {t}"
    assert compared >= len(rows) // 2 - 1 and compared >= 5


def test_scenarios_cover_the_modes(cli, tmp_path):
    seen = set()
    for name in SCENARIOS:
        seen |= {r["mode"] for r in run_cli(cli, tmp_path, name)}
    assert {"rest", "extend", "stick", "deposited"} <= seen


def run_lowlevel(make_fmu, h, t_end, every):
    """Steps the default scenario by h, sampling the outputs at multiples of `every` seconds."""
    f = make_fmu().init(stop=t_end)
    names = output_names(f.md)
    samples = {0: f.reals(names)}
    n = round(t_end / h)
    per = round(every / h)
    for k in range(1, n + 1):
        f.slave.doStep((k - 1) * h, h)
        if k % per == 0:
            samples[k // per] = f.reals(names)
    return names, samples


def test_results_do_not_depend_on_the_communication_step(make_fmu):
    t_end, big, small = 60.0, 5.0, 0.001
    names, fine = run_lowlevel(make_fmu, small, t_end, big)
    _, coarse = run_lowlevel(make_fmu, big, t_end, big)
    assert sorted(fine) == sorted(coarse) == list(range(13))
    worst = 0.0
    for i, n in enumerate(names):
        scale = max(1.0, max(abs(s[i]) for s in fine.values()))
        for k in fine:
            worst = max(worst, abs(fine[k][i] - coarse[k][i]) / scale)
    # rtol = 1e-8: the step sequences differ, the solutions agree well within 1e-6.
    assert worst < 1e-6, f"largest scaled difference {worst:.3e}"
