"""The Python API as a user meets it: columns, units and events from the core's tables; output
times of one's choice; scenarios that print as the call that makes them, pickle and hash; pandas;
the batch's progress bar; signatures, docstrings and type stubs that say the same as the table."""

import ast
import importlib.metadata
import inspect
import io
import math
import pickle
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import tqdm
import xarray as xr

import avalanche_simsol as av
import avalanche_simsol.dask as avd

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "avalanche_simsol"
FIG4 = ROOT / "examples" / "fig04_eps_xy_1.toml"
PHYSICAL = ROOT / "examples" / "physical_100m.toml"
# Fig. 4 breaks condition (5.2): its runs warn (test_validity_problems_are_also_validity_warnings).
pytestmark = pytest.mark.filterwarnings("ignore::avalanche_simsol.ValidityWarning")


def test_the_columns_and_units_are_the_clis_csv_headers():
    sol = av.simulate(av.Scenario.from_toml(PHYSICAL))
    assert sol.columns[:3] == ["time_s", "x_c_m", "u_c_m_per_s"] and sol.columns[-5:] == ["mode", "mode_y", "moving", "valid", "events"]
    assert sol.units["u_c_m_per_s"] == "m/s" and sol.units["footprint_area_m2"] == "m2" and sol.units["mode"] == ""
    dim = av.simulate(av.Scenario.from_toml(FIG4), dimensionless=True)
    assert dim.columns == ["t", "x_c", "u_c", "g", "g_dot", "f", "f_dot", "mode"] and set(dim.units.values()) == {"1", ""}
    assert sol["mode"].dtype.kind == "U" and sol["valid"].dtype == bool and sol["events"].dtype == np.int64
    assert list(sol) == sol.columns and len(sol) == len(sol.columns)


def test_a_solution_is_read_only_and_names_its_columns_when_asked_for_another():
    sol = av.simulate(av.Scenario.from_toml(FIG4), dimensionless=True)
    with pytest.raises(ValueError):
        sol["x_c"][0] = 1.0
    with pytest.raises(KeyError, match="'x_c_m' is not a column: the columns are t, x_c"):
        sol["x_c_m"]


def test_events_come_with_their_times_in_the_unit_of_the_time_column():
    s = av.Scenario.from_toml(FIG4)
    dim = av.simulate(s, dimensionless=True)
    stick = [e for e in dim.events if e.kind == "x_switch"]
    assert len(stick) == 1 and stick[0].detail == "extend->stick" and abs(stick[0].time - 6.61998574) < 1e-8
    phys = av.simulate(s)
    assert [e.kind for e in phys.events] == [e.kind for e in dim.events]
    assert [e.time for e in phys.events] == [e.time * s.time_scale for e in dim.events]
    assert dim.events[0] == av.Event(0.0, "start", "")


def test_output_times_of_ones_choice_are_the_grid_runs_values_at_those_times():
    s = av.Scenario.from_toml(FIG4)
    grid = av.simulate(s, dimensionless=True)
    chosen = av.simulate(s, dimensionless=True, t=grid["t"])
    for c in grid.columns:
        assert np.array_equal(grid[c], chosen[c]), c
    some = av.simulate(s, dimensionless=True, t=[0.0, 2.5, 6.62, 7.0])
    assert list(some["t"]) == [0.0, 2.5, 6.62, 7.0] and list(some["mode"]) == ["extend", "extend", "stick", "stick"]
    p = av.Scenario.from_toml(PHYSICAL)
    assert av.simulate(p, t=[0.0, 10.0])["time_s"][1] == pytest.approx(10.0, rel=1e-15)
    assert len(av.simulate(s, t=[])["time_s"]) == 0


def test_the_run_options_override_the_scenarios_and_default_to_the_tables():
    s = av.Scenario.from_toml(FIG4)
    table = {p["key"]: p["default"] for p in av.parameters("dimensionless")}
    assert (s["method"], s["rtol"], s["atol"]) == (table["method"], table["rtol"], table["atol"]) == ("dopri5", 1e-8, 1e-10)
    assert av.simulate(s, method="rodas4", rtol=1e-6).scenario.values["method"] == "rodas4"
    a, b = av.simulate(s, method="dop853", rtol=1e-11), av.simulate(s.replace(method="dop853", rtol=1e-11))
    assert np.array_equal(a["x_c_m"], b["x_c_m"])


def test_a_scenario_prints_as_the_call_that_makes_it_and_pickles_and_hashes_as_itself():
    s = av.Scenario.from_toml(FIG4).replace(xi=math.inf, method="rodas4", max_steps=5000)
    text = repr(s)
    assert text.startswith("Scenario.dimensionless(eps_x=0.5, eps_xy=1.0, xi=float('inf'),") and "method='rodas4'" in text
    again = eval(text, {"Scenario": av.Scenario})
    assert again.values == s.values and again["max_steps"] == 5000
    back = pickle.loads(pickle.dumps(s))
    assert back == s and hash(back) == hash(s) and back.name == "fig04_eps_xy_1"
    assert s != s.replace(eps_x=0.25) and len({s, back}) == 1
    assert s.keys() == [p["key"] for p in av.parameters("dimensionless")]


def test_to_pandas_gives_the_columns_and_the_batch_with_its_status():
    s = av.Scenario.from_toml(FIG4)
    sol = av.simulate(s, dimensionless=True)
    df = sol.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == ["x_c", "u_c", "g", "g_dot", "f", "f_dot", "mode"]
    assert df.index.name == "t" and np.array_equal(df.index.to_numpy(), sol["t"]) and np.array_equal(df["g"].to_numpy(), sol["g"])
    phys_sol = av.simulate(av.Scenario.from_toml(PHYSICAL))
    phys = phys_sol.to_pandas()
    assert phys.index.name == "time_s" and np.array_equal(phys.index.to_numpy(), phys_sol["time_s"]) and "time_s" not in phys.columns
    with pytest.warns(av.MemberFailureWarning):
        batch = av.simulate_many(s, {"eps_x": [0.1, 20.0]}, outputs="x_c", dimensionless=True)
    frame = batch.to_pandas()
    assert list(frame.columns) == ["x_c", "status"] and frame["status"][0] == "ok" and frame["status"][1].startswith("`eps_x` = 20")


def test_to_xarray_has_the_time_as_coordinate_and_the_units_as_attributes():
    s = av.Scenario.from_toml(PHYSICAL)
    sol = av.simulate(s)
    ds = sol.to_xarray()
    assert isinstance(ds, xr.Dataset) and list(ds.coords) == ["time_s"] and list(ds.data_vars) == sol.columns[1:]
    for name, column in av.columns().items():
        var = ds[name]
        assert var.dims == ("time_s",) and np.array_equal(var.values, sol[name]), name
        assert var.attrs["long_name"] == column["description"] and var.attrs.get("units", "") == column["unit"], name
    assert ds["x_c_m"].attrs["units"] == "m" and "units" not in ds["mode"].attrs and ds["time_s"].attrs["units"] == "s"
    assert ds.attrs["scenario"] == repr(s) and ds.attrs["name"] == "physical_100m"
    assert ds.attrs["validity_warnings"] == "\n".join(sol.warnings)
    assert float(ds["x_c_m"].sel(time_s=ds["time_s"][-1])) == sol["x_c_m"][-1]
    dim = av.simulate(av.Scenario.from_toml(FIG4), dimensionless=True).to_xarray()
    assert list(dim.coords) == ["t"] and dim["g"].attrs["units"] == "1" and dim["mode"].dims == ("t",)


def test_validity_problems_are_also_validity_warnings():
    s = av.Scenario.from_toml(FIG4)  # condition (5.2) fails and the rear moves up-slope
    with pytest.warns(av.ValidityWarning) as caught:
        sol = av.simulate(s)
    ours = [str(w.message) for w in caught if w.category is av.ValidityWarning]
    assert len(sol.warnings) == 2 and ours == ["fig04_eps_xy_1: " + "; ".join(sol.warnings)]
    assert caught[0].filename == __file__  # the warning points at the caller's line
    assert issubclass(av.ValidityWarning, UserWarning) and "ValidityWarning" in av.__all__
    valid = av.Scenario.from_toml(PHYSICAL).replace(t_end_s=5.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", av.ValidityWarning)
        assert av.simulate(valid).warnings == []


class FakeStderr(io.StringIO):
    def __init__(self, terminal):
        super().__init__()
        self.terminal = terminal

    def isatty(self):
        return self.terminal


def test_progress_draws_a_bar_only_on_a_terminal_and_logs_lines_elsewhere(monkeypatch):
    s = av.Scenario.from_toml(FIG4)
    params = {"eps_x": np.linspace(0.1, 0.5, 20_000)}
    monkeypatch.setattr(av._Progress, "every", 0.0)  # a line at every report, not every few seconds
    log = FakeStderr(terminal=False)
    monkeypatch.setattr("sys.stderr", log)
    p = av._Progress(1000, "simulate_many")
    assert p.bar is None  # no bar off a terminal, with tqdm installed
    p(250)
    p(1000)
    p.close()
    assert log.getvalue().splitlines() == [
        "simulate_many: 250 of 1,000 members (25%) in 0 s, about 0 s left",
        "simulate_many: 1,000 members in 0 s",
    ]
    log = FakeStderr(terminal=False)
    monkeypatch.setattr("sys.stderr", log)
    batch = av.simulate_many(s, params, outputs=["x_c"], dimensionless=True, progress=True)
    assert batch.ok.all() and "\r" not in log.getvalue()
    assert all(line.startswith("simulate_many: ") for line in log.getvalue().splitlines())
    terminal = FakeStderr(terminal=True)
    monkeypatch.setattr("sys.stderr", terminal)
    monkeypatch.setattr(av._Progress, "every", 3600.0)
    bar = av._Progress(100, "simulate_many")
    assert isinstance(bar.bar, tqdm.tqdm) and bar.bar.delay == 1.0  # a bar on the terminal, after a second
    bar(100)
    bar.close()
    assert bar.lines == 0
    quiet = FakeStderr(terminal=False)
    monkeypatch.setattr("sys.stderr", quiet)
    av.simulate_many(s, params, outputs=["x_c"], dimensionless=True, progress=True)
    assert quiet.getvalue() == ""  # a batch shorter than the interval logs nothing


def test_the_version_is_the_workspace_version():
    # The wheel's metadata and its licence texts: tests/python/test_repository.py.
    workspace = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["package"]["version"]
    assert av.__version__ == workspace == importlib.metadata.version("avalanche-simsol")


def test_a_batch_with_a_progress_bar_gives_the_same_numbers(capsys):
    s = av.Scenario.from_toml(FIG4)
    params = {"eps_x": np.linspace(0.1, 0.5, 2000)}
    quiet = av.simulate_many(s, params, outputs=["x_c", "mode"], dimensionless=True)
    shown = av.simulate_many(s, params, outputs=["x_c", "mode"], dimensionless=True, progress=True)
    assert np.array_equal(quiet["x_c"], shown["x_c"]) and np.array_equal(quiet["mode"], shown["mode"])
    assert repr(shown) == "<Batch: 2000 members, 0 failed; outputs x_c, mode>"
    with pytest.raises(TypeError, match="progress must be True or False"):
        av.simulate_many(s, params, outputs=["x_c"], dimensionless=True, progress="yes")


def test_the_constructors_signatures_and_docstrings_are_the_parameter_table():
    for form in ("dimensionless", "physical"):
        table = av.parameters(form)
        sig = inspect.signature(getattr(av.Scenario, form))
        assert list(sig.parameters)[-3:] == ["probes", "sections", "grid"]  # the stations, not the table's
        assert sorted(sig.parameters) == sorted([p["key"] for p in table] + ["probes", "sections", "grid"])
        for p in table:
            param = sig.parameters[p["key"]]
            assert param.kind == inspect.Parameter.KEYWORD_ONLY
            assert param.default == (inspect.Parameter.empty if p["required"] else p["default"])
            assert p["description"] in getattr(av.Scenario, form).__doc__
    # The required keys alone make a scenario (rk4_step in seconds falls back to 0.01 T, the
    # dimensionless default), and None for that key is not giving it.
    pile = dict(semi_length_m=50.0, semi_width_m=50.0, height_m=5.0, internal_deg=35.0, angle_deg=40.0)
    run = dict(bed_front_deg=30.0, bed_rear_deg=25.0, t_end_s=10.0, output_dt_s=1.0)
    assert {p["key"] for p in av.parameters("physical") if p["required"]} == set(pile) | set(run)
    s = av.Scenario.physical(**pile, **run, method="rk4")
    assert s.values == av.Scenario.physical(**pile, **run, method="rk4", rk4_step=None).values
    explicit = av.Scenario.physical(**pile, **run, method="rk4", rk4_step=0.01 * np.sqrt(50.0 / 9.81))
    assert np.allclose(av.simulate(s)["x_c_m"], av.simulate(explicit)["x_c_m"], rtol=1e-12, atol=0)
    assert "Raises" in av.simulate.__doc__ and "time_limit" in av.simulate_many.__doc__


def typed_constructors():
    """The Scenario constructors as type checkers see them: the TYPE_CHECKING block of the class."""
    tree = ast.parse((PACKAGE / "__init__.py").read_text())
    scenario = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Scenario")
    block = next(n for n in scenario.body if isinstance(n, ast.If) and ast.unparse(n.test) == "TYPE_CHECKING")
    return {f.name: f for f in block.body if isinstance(f, ast.FunctionDef)}


def names(fn):
    a = fn.args
    every = a.posonlyargs + a.args + ([a.vararg] if a.vararg else []) + a.kwonlyargs + ([a.kwarg] if a.kwarg else [])
    return [x.arg for x in every if x.arg not in ("self", "cls")]


def test_the_typed_constructors_are_the_parameter_tables_and_each_signature_is_written_once():
    typed = typed_constructors()
    for form in ("dimensionless", "physical"):
        fn = typed[form]
        assert names(fn) == list(inspect.signature(getattr(av.Scenario, form)).parameters)
        required = [a.arg for a, d in zip(fn.args.kwonlyargs, fn.args.kw_defaults) if d is None]
        assert required == [p["key"] for p in av.parameters(form) if p["required"]], form
    # No stub repeats the package's signatures: type checkers read the annotated modules, and the
    # Dask path is simulate_many itself (client=).
    assert sorted(p.name for p in PACKAGE.glob("*.pyi")) == ["_native.pyi"]
    assert avd.simulate_many is av.simulate_many and "client" in inspect.signature(av.simulate_many).parameters
    for public in av.__all__:
        assert getattr(av, public).__doc__, public
