"""The probes and sections of both FMUs, set from the probes of examples/physical_dam.toml: their
Co-Simulation outputs against the CLI's `probe` of the scenario (its CSVs at the output times,
its located arrivals, the volume passed), FMI 3.0 against FMI 2.0; Model Exchange with CVode
against Co-Simulation (the arrivals its event indicators locate, the volume passed at the end); a
later startTime keeps the arrivals located before it."""

import csv
import json
import subprocess
import tomllib
from collections import defaultdict

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT, on_grid

DAM = ROOT / "examples" / "physical_dam.toml"
SCENARIO = tomllib.loads(DAM.read_text())
PROBES = [(p["x_m"], p["y_m"]) for p in SCENARIO["probe"]]
SECTIONS = [s["x_m"] for s in SCENARIO["section"]]
T_END, DT = SCENARIO["run"]["t_end_s"], SCENARIO["run"]["output_dt_s"]
SLOTS = (4, 2)

# The scenario's pile is the FMU's default one: only the flow and the stations are set.
START = {"flow.density": SCENARIO["flow"]["density_kg_per_m3"], "probe_count": len(PROBES), "section_count": len(SECTIONS)}
for k, (x, y) in enumerate(PROBES):
    START |= {f"probe[{k}].x": x, f"probe[{k}].y": y}
for k, x in enumerate(SECTIONS):
    START[f"section[{k}].x"] = x

# CLI CSV column -> FMU output of a probe / a section.
PROBE_COLUMNS = {"depth_m": "depth", "u_m_per_s": "u", "v_m_per_s": "v", "speed_m_per_s": "speed", "pressure_pa": "pressure"}
SECTION_COLUMNS = {"flux_m3_per_s": "flux", "volume_m3": "volume"}
OUTPUTS = [f"probe[{k}].{q}" for k in range(SLOTS[0]) for q in [*PROBE_COLUMNS.values(), "arrived", "arrival_time"]]
OUTPUTS += [f"section[{k}].{q}" for k in range(SLOTS[1]) for q in SECTION_COLUMNS.values()]


@pytest.fixture(scope="module")
def native(cli, tmp_path_factory):
    """The CLI's `probe` of the scenario: {(time, probe): row}, {(time, section): row}, summary."""
    d = tmp_path_factory.mktemp("probe")
    out, summary = d / "probes.csv", d / "summary.json"
    subprocess.run([cli, "probe", str(DAM), "-o", str(out), "--summary", str(summary), "-q"], check=True)
    def rows(path, key):
        with open(path) as f:
            return {(round(float(r["time_s"]) / DT), int(r[key])): r for r in csv.DictReader(f)}

    return rows(out, "probe"), rows(d / "probes_sections.csv", "section"), json.loads(summary.read_text())


def simulate(path, kind="CoSimulation", **kw):
    return simulate_fmu(
        path, fmi_type=kind, start_values=START, stop_time=T_END, output_interval=DT, output=OUTPUTS, **kw
    )


@pytest.fixture(scope="module")
def cs2(fmu_path):
    return simulate(fmu_path, relative_tolerance=1e-8)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_co_simulation_probes_and_sections_are_the_clis(fmu_path, fmu3_path, native, cs2, version):
    probes, sections, summary = native
    res = cs2 if version == "2.0" else simulate(fmu3_path, relative_tolerance=1e-8)
    if version == "3.0":
        for n in OUTPUTS:
            assert np.array_equal(res[n], cs2[n]), f"FMI 3.0 {n} differs from FMI 2.0"
    grid = on_grid(res, DT)
    assert sorted(grid) == sorted({k for k, _ in probes}) == list(range(round(T_END / DT) + 1))
    worst = defaultdict(float)
    for (k, p), row in probes.items():
        for col, q in PROBE_COLUMNS.items():
            scale = max(1.0, max(abs(float(r[col])) for (_, pp), r in probes.items() if pp == p))
            d = abs(grid[k][f"probe[{p}].{q}"] - float(row[col])) / scale
            worst[f"probe[{p}].{q}"] = max(worst[f"probe[{p}].{q}"], d)
    for (k, s), row in sections.items():
        for col, q in SECTION_COLUMNS.items():
            scale = max(1.0, max(abs(float(r[col])) for (_, ss), r in sections.items() if ss == s))
            d = abs(grid[k][f"section[{s}].{q}"] - float(row[col])) / scale
            worst[f"section[{s}].{q}"] = max(worst[f"section[{s}].{q}"], d)
    assert len(worst) == len(PROBES) * len(PROBE_COLUMNS) + len(SECTIONS) * len(SECTION_COLUMNS)
    assert max(worst.values()) <= 1e-9, dict(worst)
    print(f"FMI {version} CS against the CLI, largest scaled difference: {max(worst.values()):.3e}")
    for p, located in enumerate(summary["probes"]):
        arrival = located["arrival"]
        assert arrival is not None
        got = res[f"probe[{p}].arrival_time"].astype(float)
        assert abs(got[-1] - arrival) <= 1e-6, f"probe {p}: FMU {got[-1]} s, CLI {arrival} s"
        print(f"probe {p}: arrival FMU {float(got[-1])!r} s, CLI {arrival!r} s, difference {got[-1] - arrival:.3e} s")
        # Arrived from the first output time at or after the arrival; -1 before.
        after = res["time"] >= arrival
        assert np.array_equal(res[f"probe[{p}].arrived"].astype(bool), after)
        assert np.all(got[~after] == -1.0) and np.all(got[after] == got[-1])
    for s, crossed in enumerate(summary["sections"]):
        assert res[f"section[{s}].volume"][-1] == pytest.approx(crossed["volume_passed"], rel=1e-12)
    # The slots not in use hold zeros and an arrival time of -1.
    for p in range(len(PROBES), SLOTS[0]):
        for q in PROBE_COLUMNS.values():
            assert np.all(res[f"probe[{p}].{q}"] == 0.0), f"probe[{p}].{q}"
        assert not np.any(res[f"probe[{p}].arrived"]) and np.all(res[f"probe[{p}].arrival_time"] == -1.0)
    for s in range(len(SECTIONS), SLOTS[1]):
        assert np.all(res[f"section[{s}].flux"] == 0.0) and np.all(res[f"section[{s}].volume"] == 0.0)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_model_exchange_locates_the_arrivals_of_co_simulation(fmu_path, fmu3_path, native, cs2, version):
    _, _, summary = native
    me = simulate(fmu_path if version == "2.0" else fmu3_path, "ModelExchange", solver="CVode", relative_tolerance=1e-10)
    for p in range(len(PROBES)):
        a, b = float(cs2[f"probe[{p}].arrival_time"][-1]), float(me[f"probe[{p}].arrival_time"][-1])
        assert b > 0 and abs(a - b) <= 1e-6, f"probe {p}: Co-Simulation {a} s, Model Exchange {b} s"
        print(f"FMI {version} probe {p}: arrival ME {b!r} s, CS {a!r} s, difference {b - a:.3e} s")
    for s, crossed in enumerate(summary["sections"]):
        total = crossed["volume_passed"]
        assert crossed["volume_total"] == pytest.approx(total, rel=1e-12), "the whole pile passes"
        assert me[f"section[{s}].volume"][-1] == pytest.approx(total, rel=1e-9)
    # Away from the margin's passage the values follow Co-Simulation to the CVode tolerance.
    a, b = on_grid(cs2, DT), on_grid(me, DT)
    assert sorted(a) == sorted(b)
    worst = 0.0
    for n in OUTPUTS:
        if n.endswith(("arrived", "arrival_time")):
            continue
        scale = max(1.0, float(np.max(np.abs(cs2[n]))))
        worst = max(worst, max(abs(float(a[k][n]) - float(b[k][n])) for k in a) / scale)
    assert worst < 1e-6, f"{worst:.3e}"
    print(f"FMI {version} ME against CS, largest scaled difference: {worst:.3e}")


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_a_later_start_time_keeps_the_arrivals_located_before_it(fmu_path, fmu3_path, cs2, version, kind):
    # The run starts at the release whatever startTime says: at 36 s probe 0 (35.72 s) has arrived
    # and probe 1 (36.31 s) has not; both arrivals are those of the run started at 0.
    start = 36.0
    arrivals = [float(cs2[f"probe[{p}].arrival_time"][-1]) for p in range(len(PROBES))]
    assert arrivals[0] < start < arrivals[1]
    path = fmu_path if version == "2.0" else fmu3_path
    extra = {"solver": "CVode", "relative_tolerance": 1e-10} if kind == "ModelExchange" else {"relative_tolerance": 1e-8}
    res = simulate(path, kind, start_time=start, **extra)
    assert res["time"][0] == start
    assert bool(res["probe[0].arrived"][0]) and res["probe[0].arrival_time"][0] == pytest.approx(arrivals[0], abs=1e-9)
    assert not res["probe[1].arrived"][0] and res["probe[1].arrival_time"][0] == -1.0
    for p, a in enumerate(arrivals):
        got = float(res[f"probe[{p}].arrival_time"][-1])
        assert abs(got - a) <= (1e-9 if kind == "CoSimulation" else 1e-6), f"probe {p}: {got} s against {a} s"
    total = float(cs2["section[0].volume"][-1])
    assert float(res["section[0].volume"][-1]) == pytest.approx(total, rel=1e-9)
