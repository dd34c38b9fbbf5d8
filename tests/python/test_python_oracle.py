"""The Python package against the project's oracle data (tests/data/reference) and the CLI: the
same core with the same settings, so a single run and a batch give the CLI's CSV exactly (its
reals are written in the shortest form that reads back as the same number), and every reference scenario within the tolerance the Rust suite allows."""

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
REFERENCE = ROOT / "tests" / "data" / "reference"
SCENARIOS = json.loads((REFERENCE / "scenarios.json").read_text())
DIMENSIONLESS = ["t", "x_c", "u_c", "g", "g_dot", "f", "f_dot"]
KEYS = ["eps_x", "eps_xy", "xi", "zeta_deg", "phi_deg", "delta_front_deg", "delta_rear_deg", "u0", "t_end", "output_dt"]


def values(ref):
    v = {k: (math.inf if ref[k] == "inf" else ref[k]) for k in KEYS}
    return {**v, "model": ref["model"]}


def toml(v):
    run = {"t_end", "output_dt", "model"}
    show = lambda x: '"inf"' if x == math.inf else (f'"{x}"' if isinstance(x, str) else repr(x))
    body = "\n".join(f"{k} = {show(x)}" for k, x in v.items() if k not in run)
    tail = "\n".join(f"{k} = {show(x)}" for k, x in v.items() if k in run)
    return f"[dimensionless]\n{body}\n[run]\n{tail}\n"


def cli_csv(cli, path, *flags):
    out = subprocess.run([cli, "run", str(path), "--quiet", *flags], check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(out.splitlines()))


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("scenarios")
    paths = {}
    for ref in SCENARIOS:
        paths[ref["name"]] = d / f"{ref['name']}.toml"
        paths[ref["name"]].write_text(toml(values(ref)))
    return paths


@pytest.mark.parametrize("ref", SCENARIOS, ids=[r["name"] for r in SCENARIOS])
def test_a_single_run_is_the_clis_csv_exactly_and_meets_the_oracle(ref, cli, written):
    scenario = av.Scenario.from_toml(written[ref["name"]])
    assert scenario.values == av.Scenario.dimensionless(**values(ref)).values
    sol = av.simulate(scenario, dimensionless=True)
    rows = cli_csv(cli, written[ref["name"]], "--dimensionless")
    assert len(rows) == len(sol["t"])
    for c in DIMENSIONLESS:
        assert [float(r[c]) for r in rows] == list(sol[c]), c
    assert [r["mode"] for r in rows] == list(sol["mode"])
    with open(REFERENCE / f"{ref['name']}.csv") as f:
        oracle = list(csv.DictReader(f))
    assert [r["mode"] for r in oracle] == list(sol["mode"])
    for c in DIMENSIONLESS[1:]:
        want = np.array([float(r[c]) for r in oracle])
        assert np.max(np.abs(sol[c] - want) / np.maximum(1.0, np.abs(want))) <= 1e-7, c


def test_the_physical_columns_are_the_clis_csv_exactly(cli):
    path = ROOT / "examples" / "physical_100m.toml"
    sol = av.simulate(av.Scenario.from_toml(path))
    rows = cli_csv(cli, path)
    assert list(rows[0]) == sol.columns
    for c in sol.columns:
        kind = av.columns()[c]["kind"]
        got = [str(v) for v in sol[c]]
        if kind == "real":
            assert [float(r[c]) for r in rows] == list(sol[c]), c
        elif kind == "boolean":
            assert [r[c] for r in rows] == [str(int(v)) for v in sol[c]], c
        else:
            assert [r[c] for r in rows] == got, c


def test_a_batch_of_the_reference_scenarios_ends_where_the_cli_and_single_runs_end(cli, written):
    spreading = [r for r in SCENARIOS if r["model"] == "spreading"]
    base = av.Scenario.from_toml(written[spreading[0]["name"]])
    params = {k: np.array([values(r)[k] for r in spreading], dtype=float) for k in KEYS}
    batch = av.simulate_many(base, params, outputs=DIMENSIONLESS + ["mode"], dimensionless=True)
    assert list(batch["status"]) == ["ok"] * len(spreading)
    for i, ref in enumerate(spreading):
        last = cli_csv(cli, written[ref["name"]], "--dimensionless")[-1]
        single = av.simulate(av.Scenario.from_toml(written[ref["name"]]), dimensionless=True)
        for c in DIMENSIONLESS:
            assert batch[c][i] == float(last[c]), (ref["name"], c)
            assert batch[c][i] == single[c][-1], (ref["name"], c)
        assert batch["mode"][i] == last["mode"] == single["mode"][-1]
