"""Every failure mode of the Python package is the Python exception a user expects, with the
core's message; a batch with bad members reports them and computes the rest; a panic in the core
becomes an exception (never a crash), also inside one member of a batch."""

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import avalanche_simsol as av
from avalanche_simsol import _native

# Most runs here leave the model's validity conditions: test_python_api.py tests the warnings.
pytestmark = pytest.mark.filterwarnings("ignore::avalanche_simsol.ValidityWarning")

ROOT = Path(__file__).resolve().parents[2]
FIG4 = dict(eps_x=0.5, eps_xy=1.0, xi=10.0, zeta_deg=40.0, phi_deg=35.0, delta_front_deg=35.0, delta_rear_deg=25.0, t_end=10.0, output_dt=0.1)


@pytest.fixture
def fig4():
    return av.Scenario.dimensionless(**FIG4)


def test_a_value_out_of_range_is_a_value_error_with_the_cores_message():
    with pytest.raises(ValueError, match=r"^`zeta_deg` = 95 deg is out of range: allowed \[0, 89\] deg$"):
        av.Scenario.dimensionless(**{**FIG4, "zeta_deg": 95.0})
    with pytest.raises(ValueError, match="`eps_x` = nan is out of range"):
        av.Scenario.dimensionless(**{**FIG4, "eps_x": float("nan")})
    with pytest.raises(ValueError, match="mean bed friction angle .* exceeds `phi_deg`"):
        av.Scenario.dimensionless(**{**FIG4, "delta_rear_deg": 45.0})
    with pytest.raises(ValueError, match="`method` = \"euler\" is not one of rk4, dopri5"):
        av.Scenario.dimensionless(**FIG4, method="euler")


def test_a_missing_key_is_a_value_error_that_says_what_to_give():
    values = {k: v for k, v in FIG4.items() if k != "xi"}
    with pytest.raises(ValueError, match=r"`xi` is missing: give \[1e-6, inf\]"):
        av.Scenario.dimensionless(**values)


def test_an_unknown_key_or_a_key_of_the_other_form_is_a_type_error_listing_the_keys(fig4):
    with pytest.raises(TypeError, match="unknown key `eps_z`: the dimensionless form's keys are .*eps_x"):
        av.Scenario.dimensionless(**FIG4, eps_z=1.0)
    with pytest.raises(TypeError, match="`angle_deg` is a key of the physical form, but this scenario is dimensionless"):
        fig4.replace(angle_deg=30.0)
    with pytest.raises(TypeError, match="`t_end` is a key of the dimensionless form, but this scenario is physical"):
        av.Scenario.from_toml(ROOT / "examples" / "physical_100m.toml").replace(t_end=3.0)


def test_a_value_of_the_wrong_type_is_a_type_error_naming_what_to_give(fig4):
    for bad in ([1.0], None, True, {"x": 1}):
        with pytest.raises(TypeError, match=r"`eps_x` = .* is not a value: give \[1e-6, 10\]"):
            fig4.replace(eps_x=bad)
    with pytest.raises(ValueError, match="`eps_x` = \"big\" is not a number"):
        fig4.replace(eps_x="big")
    assert fig4.replace(xi="inf")["xi"] == float("inf") == fig4.replace(xi=float("inf"))["xi"]
    assert fig4.replace(eps_x=np.float32(0.25), max_steps=np.int64(10))["eps_x"] == 0.25


def test_scenario_files_missing_unreadable_or_invalid_raise_os_errors_and_value_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="cannot read .*nowhere.toml"):
        av.Scenario.from_toml(tmp_path / "nowhere.toml")
    with pytest.raises(IsADirectoryError):
        av.Scenario.from_toml(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text("[dimensionless]\neps_x = 0.5\nwhat = 1\n")
    with pytest.raises(ValueError, match="bad.toml: unknown key `what` in \\[dimensionless\\]"):
        av.Scenario.from_toml(bad)
    with pytest.raises(TypeError):
        av.Scenario.from_toml(42)


def test_scenarios_are_immutable_and_made_only_by_their_constructors(fig4):
    with pytest.raises(AttributeError, match="immutable: use scenario.replace"):
        fig4.eps_x = 1.0
    with pytest.raises(TypeError, match="Scenario.from_toml"):
        av.Scenario()
    assert fig4.replace(eps_x=0.2)["eps_x"] == 0.2 and fig4["eps_x"] == 0.5


def test_simulate_refuses_wrong_arguments_with_the_right_exceptions(fig4):
    with pytest.raises(TypeError, match="expected a Scenario, not dict"):
        av.simulate(FIG4)
    with pytest.raises(TypeError, match="dimensionless must be True or False"):
        av.simulate(fig4, dimensionless="yes")
    with pytest.raises(ValueError, match="`rtol` = 2 is out of range"):
        av.simulate(fig4, rtol=2.0)
    with pytest.raises(ValueError, match="cannot give the state at t = 1: the run is at t = 2 and only moves forward"):
        av.simulate(fig4, dimensionless=True, t=[0.0, 2.0, 1.0])
    with pytest.raises(ValueError, match="cannot give the state at t = 1: the run is at t = 2 and only moves forward"):
        av.simulate(av.Scenario.from_toml(ROOT / "examples" / "physical_100m.toml"), t=[0.0, 2.0, 1.0])
    with pytest.raises(ValueError, match="cannot give the state at t = NaN"):
        av.simulate(fig4, t=[float("nan")])
    with pytest.raises(TypeError, match="t must be numbers"):
        av.simulate(fig4, t=["soon"])
    with pytest.raises(ValueError, match="time_limit = 0 is not a time limit"):
        av.simulate(fig4, time_limit=0.0)


def test_a_run_that_uses_up_its_step_limit_is_a_simulation_error_saying_what_to_raise(fig4):
    with pytest.raises(av.SimulationError, match=r"integrator steps at t = .*\(raise max_steps"):
        av.simulate(fig4.replace(max_steps=5))
    with pytest.raises(av.SimulationError, match="the fixed step h = 1e-2 of rk4 misses the tolerance .* adaptive method"):
        av.simulate(av.Scenario.dimensionless(**{**FIG4, "zeta_deg": 20.0, "u0": 2.0, "xi": 1.0}), method="rk4")


def test_a_batch_reports_its_invalid_and_failing_members_and_computes_the_rest(fig4):
    eps_x = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.2])
    zeta = np.array([40.0, 95.0, 40.0, 40.0, 40.0, 40.0])
    rear = np.array([25.0, 25.0, 45.0, 25.0, 25.0, 25.0])
    steps = np.array([1e6, 1e6, 1e6, 3, 1e6, 10.5])
    with pytest.warns(av.MemberFailureWarning, match="4 of 6 members failed"):
        batch = av.simulate_many(
            fig4,
            {"eps_x": eps_x, "zeta_deg": zeta, "delta_rear_deg": rear, "max_steps": steps},
            outputs=["x_c", "mode", "g"],
            dimensionless=True,
        )
    status = list(batch["status"])
    assert status[0] == status[4] == "ok"
    assert status[1] == "`zeta_deg` = 95 deg is out of range: allowed [0, 89] deg"
    assert "mean bed friction angle" in status[2]
    assert status[3].startswith("stopped after 3 integrator steps")
    assert status[5] == "`max_steps` = 10.5 is out of range: allowed a whole number in [1, 1e9]"
    assert list(batch.ok) == [True, False, False, False, True, False]
    assert sorted(batch.errors) == [1, 2, 3, 5]
    assert np.isnan(batch["x_c"][[1, 2, 3, 5]]).all() and list(batch["mode"][[1, 3]]) == ["", ""]
    for i in (0, 4):
        single = av.simulate(fig4.replace(eps_x=eps_x[i]), dimensionless=True)
        assert batch["x_c"][i] == single["x_c"][-1] and batch["mode"][i] == single["mode"][-1]


def test_a_batch_refuses_wrong_keys_types_lengths_and_outputs(fig4):
    run = lambda params, **kw: av.simulate_many(fig4, params, **{"outputs": ["x_c"], "dimensionless": True, **kw})
    with pytest.raises(TypeError, match="`t_end_s` is a key of the physical form, but this scenario is dimensionless"):
        run({"t_end_s": [1.0]})
    with pytest.raises(TypeError, match="unknown key `slope`"):
        run({"slope": [1.0]})
    with pytest.raises(TypeError, match=r"params\['eps_x'\] must be numbers"):
        run({"eps_x": ["a", "b"]})
    with pytest.raises(TypeError, match="params must be a mapping"):
        run([("eps_x", [0.1])])
    with pytest.raises(TypeError, match="`method` takes a name"):
        run({"method": [1.0]})
    with pytest.raises(ValueError, match="one length: `eps_x` has 2, `xi` has 3"):
        run({"eps_x": [0.1, 0.2], "xi": [1.0, 2.0, 3.0]})
    with pytest.raises(ValueError, match="must be a 1-D array"):
        run({"eps_x": 0.1})
    with pytest.raises(ValueError, match="params is empty"):
        run({})
    with pytest.raises(ValueError, match="`x_c_m` is a column of the physical results: pass dimensionless=False"):
        run({"eps_x": [0.1]}, outputs=["x_c_m"])
    with pytest.raises(ValueError, match="`speed` is not an output: the outputs are t, x_c"):
        run({"eps_x": [0.1]}, outputs=["speed"])
    with pytest.raises(TypeError, match="outputs must be output names"):
        run({"eps_x": [0.1]}, outputs=[1])


def test_a_physical_batch_takes_its_end_time_as_t_end_s():
    base = av.Scenario.from_toml(ROOT / "examples" / "physical_100m.toml")
    batch = av.simulate_many(base, {"t_end_s": [1.0, 2.0]}, outputs=["time_s"])
    assert list(batch["time_s"]) == [1.0, 2.0]


def test_a_panic_in_the_core_is_an_internal_error_not_a_crash():
    with pytest.raises(av.InternalError, match="internal error in avalanche_simsol .*: boom") as e:
        _native._panic_for_test("boom")
    assert isinstance(e.value, RuntimeError)


def test_a_panicking_member_is_that_members_status_and_the_others_are_computed():
    values, ok, errors, notes = _native._member_panics_for_test(10_000, 4321)
    assert [i for i, _ in errors] == [4321] and "internal error in avalanche_simsol" in errors[0][1]
    assert notes == []
    assert "member 4321 panics" in errors[0][1]
    assert not ok[4321] and ok.sum() == 9_999 and np.isnan(values[0, 4321])
    others = np.delete(np.arange(10_000.0), 4321)
    assert np.array_equal(np.delete(values[0], 4321), others)


def test_an_error_raised_while_a_batch_runs_stops_it_and_is_raised(fig4):
    def stop(done):
        raise KeyboardInterrupt

    n = 200_000
    with pytest.raises(KeyboardInterrupt):
        _native.simulate_many(fig4._s, ["eps_x"], [np.full(n, 0.3)], ["x_c"], True, None, stop)


def test_ctrl_c_stops_a_batch_and_is_raised(fig4):
    def interrupt(done):
        os.kill(os.getpid(), signal.SIGINT)

    # Python makes SIGINT a KeyboardInterrupt only when it starts with SIGINT not ignored, and a
    # shell's background job inherits it ignored: the test sets the handler it is about.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            _native.simulate_many(fig4._s, ["eps_x"], [np.full(200_000, 0.3)], ["x_c"], True, None, interrupt)
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_time_limit_is_seconds_in_the_clis_range_for_a_run_and_a_batch(fig4):
    message = r"time_limit = .* is not a time limit: give seconds in \(0, 1e6\]"
    for bad in (0.0, -1.0, float("nan"), float("inf"), 1e19, 9.3e18, 1e6 * (1 + 1e-15), 2e6):
        with pytest.raises(ValueError, match=message):
            av.simulate(fig4, time_limit=bad)
        with pytest.raises(ValueError, match=message):
            av.simulate_many(fig4, {"eps_x": [0.3]}, outputs=["x_c"], dimensionless=True, time_limit=bad)
    for good in (0.5, 1e6):
        assert av.simulate(fig4, time_limit=good)["x_c_m"].size == 101
        assert av.simulate_many(fig4, {"eps_x": [0.3]}, outputs=["x_c"], dimensionless=True, time_limit=good).ok.all()


def test_a_run_writes_at_most_the_clis_number_of_output_rows_on_its_grid_or_at_given_times(fig4):
    with pytest.raises(ValueError, match=r"^t has 1000001 times, more than the 1e6 output rows a run writes"):
        av.simulate(fig4, t=np.linspace(0.0, 1.0, 1_000_001))
    with pytest.raises(ValueError, match=r"asks for 1e7 output rows, more than 1e6"):
        fig4.replace(output_dt=1e-6)
    assert av.simulate(fig4, t=np.linspace(0.0, 1.0, 100_000))["time_s"].size == 100_000


def test_chunk_without_a_client_is_refused(fig4):
    with pytest.raises(TypeError, match="chunk = 100 is the members per Dask task: give it with client="):
        av.simulate_many(fig4, {"eps_x": [0.3]}, outputs=["x_c"], dimensionless=True, chunk=100)


def test_a_huge_batch_stopped_at_once_costs_its_outputs_only(tmp_path):
    """Memory per member is bounded by the member's outputs: 10^7 members stopped at the first
    look at Ctrl-C (the work left is not visited) hold their outputs (8 bytes each) and their flags,
    no copy of the inputs and no text per member."""
    code = f"""
import resource
import numpy as np
import avalanche_simsol as av
from avalanche_simsol import _native

s = av.Scenario.dimensionless(**{FIG4!r})
n = 10_000_000
eps = np.full(n, 0.3)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
def stop(done):
    raise KeyboardInterrupt
try:
    _native.simulate_many(s._s, ["eps_x"], [eps], ["x_c"], True, None, stop)
except KeyboardInterrupt:
    print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024 / n)
"""
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert float(out) < 16.0, f"{float(out):.1f} bytes per member"
