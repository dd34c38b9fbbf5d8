"""FMI 2.0 Model Exchange through FMPy: its CVode (rtol 1e-10) and its explicit Euler integrate
the six states, and must agree with the Co-Simulation run of the same FMU: every Real output to
1e-6 of its scale (CVode), the same modes in the same order, the same events at the same times
within 1e-6 s. Cases: the default experiment, a stick (the paper's Fig. 4), a deposit, a slope
lowered mid-run, a deposited pile whose slope steepens again. Also the Model Exchange state machine (every call in every reachable state
against the standard's table) and the refusals of states and sizes an importer gets wrong."""

import ctypes
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model, fmi2EventInfo

from conftest import _CALLBACKS, _MESSAGES, FIG4, Fmu, on_grid, output_names, reach_state

ERROR = 3
LOWERED = np.array(
    [(0.0, math.radians(40)), (20.0, math.radians(40)), (20.0, math.radians(15)), (60.0, math.radians(15))],
    dtype=[("time", float), ("slope.angle", float)],
)

RESTARTED = np.array(
    [(0.0, math.radians(40)), (20.0, math.radians(40)), (20.0, math.radians(15)), (40.0, math.radians(15)),
     (40.0, math.radians(45)), (60.0, math.radians(45))],
    dtype=[("time", float), ("slope.angle", float)],
)

EARLY_SWITCH = {
    "pile.height": 0.03476638911526655 * 100,
    "pile.semi_width": 1.0,
    "friction.voellmy_xi": math.inf,
    "slope.angle": math.radians(28.94980065278213),
    "friction.internal": math.radians(24.663817913591963),
    "friction.bed_front": math.radians(14.496775401034615),
    "friction.bed_rear": math.radians(10.481922076034321),
}

# name: (start values, input signal, stop time [s], the mode sequence)
CASES = {
    "default": ({}, None, 60.0, [2, 4]),
    "stick_fig4": (FIG4, None, 31.9, [2, 4]),
    "deposit": ({"slope.angle": math.radians(25), "pile.initial_speed": 15.0, "friction.voellmy_xi": 500.0}, None, 30.0, [2, 5]),
    "slope_lowered": ({}, LOWERED, 60.0, [2, 4, 5]),
    "deposited_then_steepened": ({}, RESTARTED, 60.0, [2, 4, 5, 4]),
    # The oracle's early_switch (eps_xy = 0.01): the pile sticks down-slope at t = 0.0238 T, on
    # the early-time series, before its tolerances' hand-over; then contracts.
    "switch_on_the_series": (EARLY_SWITCH, None, 5.0 * math.sqrt(100 / 9.81), [2, 4, 3]),
}


def run(fmu_path, kind, case, solver="CVode", output_interval=0.5):
    start, signal, stop, _ = CASES[case]
    return simulate_fmu(
        fmu_path,
        fmi_type=kind,
        solver=solver,
        relative_tolerance=1e-10,
        start_values=start,
        input=signal,
        stop_time=stop,
        output_interval=output_interval,
        output=output_names_of(fmu_path),
    )


def cs_events(md, unzipdir, case):
    """The events a Co-Simulation run logs, (time [s], what): stepped by 0.5 s, the input applied
    at its communication point, as simulate_fmu does."""
    start, signal, stop, _ = CASES[case]
    f = Fmu(md, unzipdir, logging_on=True).init(stop=stop, tolerance=1e-10, **start)
    while f.time < stop - 1e-9:
        if signal is not None:
            # The value after the last jump at or before this communication point.
            f.set(**{"slope.angle": float(signal["slope.angle"][np.searchsorted(signal["time"], f.time + 1e-9, side="right") - 1])})
        f.step(min(0.5, stop - f.time))
    out = []
    for _, cat, m in f.messages:
        if cat == "logEvents" and "handed over" not in m and "rear moves" not in m:
            head, what = m.split(": ", 1)
            out.append((float(head.split()[1]), what))
    f.free()
    return out


def me_event_times(result):
    """The times at which the event counter of a Model Exchange result steps, once per event."""
    times = []
    for prev, row in zip(result[:-1], result[1:]):
        times += [float(row["time"])] * int(row["events"] - prev["events"])
    return times


_NAMES = {}


def output_names_of(fmu_path):
    if fmu_path not in _NAMES:
        from fmpy import read_model_description

        _NAMES[fmu_path] = output_names(read_model_description(fmu_path), types=("Real", "Integer", "Enumeration"))
    return _NAMES[fmu_path]


def modes(result):
    seq = []
    for m in result["mode"]:
        if not seq or seq[-1] != m:
            seq.append(int(m))
    return seq


def compare(cs, me, tolerance, names=None):
    a, b = on_grid(cs, 0.5), on_grid(me, 0.5)
    assert sorted(a) == sorted(b)
    worst = (0.0, "")
    for name in names or cs.dtype.names[1:]:
        if cs.dtype[name].kind != "f":
            continue
        scale = max(1.0, float(np.max(np.abs(cs[name]))))
        for k in a:
            d = abs(float(a[k][name]) - float(b[k][name])) / scale
            worst = max(worst, (d, f"{name} at {k * 0.5} s"))
    assert worst[0] < tolerance, f"largest scaled difference {worst[0]:.3e} ({worst[1]})"


@pytest.mark.parametrize("case", list(CASES))
def test_cvode_agrees_with_co_simulation_in_values_modes_and_event_times(fmu_path, model_description, unzipdir, case):
    cs = run(fmu_path, "CoSimulation", case)
    me = run(fmu_path, "ModelExchange", case)
    compare(cs, me, 1e-6)
    assert modes(me) == modes(cs) == CASES[case][3]
    logged = cs_events(model_description, unzipdir, case)
    seen = me_event_times(me)
    # An event at the start is in the first row of both (the start from rest at t = 0).
    seen = [0.0] * int(me["events"][0]) + seen
    assert len(seen) == len(logged) == int(cs["events"][-1]), (logged, seen)
    for (ta, what), tb in zip(logged, seen):
        assert abs(ta - tb) < 1e-6, f"{what}: {ta} s (Co-Simulation) against {tb} s (Model Exchange)"


def test_explicit_euler_follows_co_simulation_to_its_first_order_on_the_default_experiment(fmu_path):
    cs = run(fmu_path, "CoSimulation", "default")
    # FMPy's own choice for the default experiment: Euler steps (and outputs) of 0.1 s. The start
    # from rest is exact (the series' time event); the rest carries Euler's first-order error: in
    # the positions and semi-axes a few 1e-3 of their scale, in the rates more (g' jumps to 0 at
    # the stick, detected at the end of the Euler step that crosses it).
    me = run(fmu_path, "ModelExchange", "default", solver="Euler", output_interval=None)
    compare(cs, me, 5e-3, ["x_c", "u_c", "semi_length", "semi_width", "front", "rear", "peak_depth", "footprint_area"])
    assert modes(me) == modes(cs)
    assert int(me["events"][-1]) == int(cs["events"][-1])
    assert me["g_dot"][-1] == 0.0  # stuck: g' held at 0 by the derivatives


THRESHOLD = {"slope.angle": math.atan(0.5 * (math.tan(math.radians(35)) + math.tan(math.radians(25)))) + 1e-4}


def test_cvode_copes_near_the_friction_threshold_where_the_start_stays_stiff(fmu_path):
    # tan(slope) just above the mean bed friction: u_c stays small and C/u_c large all run long.
    out = ["x_c", "valid"]
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", start_values=THRESHOLD, relative_tolerance=1e-10, output=out)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", start_values=THRESHOLD, relative_tolerance=1e-10, output=out)
    assert me["x_c"][-1] == pytest.approx(cs["x_c"][-1], rel=1e-6)
    # The rear moves up-slope from the release on, on the early-time series: `valid` is 0 from
    # the start in both (Model Exchange: from the event at t = 0, as a discrete variable holds
    # from its event on; Co-Simulation reports t = 0 itself, where the rear is still at rest),
    # until the pile sticks at 26.5 s; the same at every output time after t = 0.
    cs, me = on_grid(cs, 0.5), on_grid(me, 0.5)
    assert sorted(me) == sorted(cs) == list(range(121))
    valid = [bool(cs[k]["valid"]) for k in range(1, 121)]
    assert [bool(me[k]["valid"]) for k in range(1, 121)] == valid
    assert valid[:3] == [False] * 3 and not all(valid) and any(valid)


def test_explicit_euler_near_the_friction_threshold_loses_accuracy_as_fmu_readme_says(fmu_path):
    # fmu/README.md, "Explicit Euler near the friction threshold": FMPy's Euler at its default
    # step (10^(round(log10 stopTime) - 3) = 0.1 s) gives x_c(60 s) = 2.036 m, CVode and Co-Simulation 2.039 m.
    euler = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", start_values=THRESHOLD, output=["x_c"])
    cvode = simulate_fmu(fmu_path, fmi_type="ModelExchange", start_values=THRESHOLD, relative_tolerance=1e-10, output=["x_c"])
    assert round(euler["x_c"][-1], 3) == 2.036
    assert round(cvode["x_c"][-1], 3) == 2.039


def test_explicit_euler_near_the_friction_threshold_gives_finite_numbers_or_an_error_never_nan(fmu_path):
    try:
        r = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", start_values=THRESHOLD, output=["x_c", "f_dot"])
    except FMICallException as e:
        assert e.status == ERROR
        return
    assert np.all(np.isfinite(r["x_c"])) and np.all(np.isfinite(r["f_dot"]))


# --- the Model Exchange state machine (FMI 2.0.4, 3.2.3) -----------------------------------------

STATES = ["instantiated", "initializationMode", "eventMode", "continuousTimeMode", "terminated", "error"]
READABLE = ["initializationMode", "eventMode", "continuousTimeMode", "terminated", "error"]
LEGAL = {
    "setupExperiment": ["instantiated"],
    "enterInitializationMode": ["instantiated"],
    "exitInitializationMode": ["initializationMode"],
    "terminate": ["eventMode", "continuousTimeMode"],
    "reset": STATES,
    "getReal": READABLE,
    "setReal": ["instantiated", "initializationMode", "eventMode", "continuousTimeMode"],
    "setInteger": ["instantiated", "initializationMode", "eventMode"],
    "enterEventMode": ["eventMode", "continuousTimeMode"],
    "newDiscreteStates": ["eventMode"],
    "enterContinuousTimeMode": ["eventMode"],
    "completedIntegratorStep": ["continuousTimeMode"],
    "setTime": ["continuousTimeMode"],
    "setContinuousStates": ["continuousTimeMode"],
    "getDerivatives": READABLE,
    "getEventIndicators": READABLE,
    "getContinuousStates": READABLE,
    "getNominalsOfContinuousStates": STATES,
    "doStep": [],
}


class Me:
    """An FMI 2.0 Model Exchange instance through fmpy's FMU2Model."""

    count = 0

    def __init__(self, md, unzipdir):
        Me.count += 1
        self.name = f"me{Me.count}"
        _MESSAGES[self.name] = []
        self.vars = {v.name: v.valueReference for v in md.modelVariables}
        self.n_indicators = md.numberOfEventIndicators
        self.m = FMU2Model(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.modelExchange.modelIdentifier, instanceName=self.name)
        self.m.instantiate(callbacks=_CALLBACKS)

    def last(self):
        return _MESSAGES[self.name][-1][2] if _MESSAGES[self.name] else ""

    def reach(self, state):
        m = self.m
        reach_state(state, "instantiated", {
            "error": ("instantiated", lambda: pytest.raises(FMICallException, m.exitInitializationMode)),
            "initializationMode": ("instantiated", lambda: (m.setupExperiment(startTime=0.0), m.enterInitializationMode())),
            "eventMode": ("initializationMode", m.exitInitializationMode),
            "continuousTimeMode": ("eventMode", lambda: (m.newDiscreteStates(), m.enterContinuousTimeMode())),
            "terminated": ("eventMode", m.terminate),
        })

    def attempt(self, call):
        m, c = self.m, self.m.component
        x = (ctypes.c_double * 6)()
        if call == "setupExperiment":
            return m.setupExperiment(startTime=0.0)
        if call in ("enterInitializationMode", "exitInitializationMode", "terminate", "reset", "enterEventMode", "enterContinuousTimeMode"):
            return getattr(m, call)()
        if call == "getReal":
            return m.getReal([self.vars["x_c"]])
        if call == "setReal":
            return m.setReal([self.vars["slope.angle"]], [math.radians(39)])
        if call == "setInteger":
            return m.fmi2SetInteger(c, (ctypes.c_uint * 0)(), 0, (ctypes.c_int * 0)())
        if call == "newDiscreteStates":
            return m.fmi2NewDiscreteStates(c, ctypes.byref(fmi2EventInfo()))
        if call == "completedIntegratorStep":
            return m.completedIntegratorStep()
        if call == "setTime":
            return m.setTime(0.1)
        if call == "setContinuousStates":
            # A state of the model (both semi-axes positive): a legal call succeeds.
            return m.fmi2SetContinuousStates(c, (ctypes.c_double * 6)(*[1.0] * 6), 6)
        if call == "getDerivatives":
            return m.fmi2GetDerivatives(c, x, 6)
        if call == "getEventIndicators":
            return m.fmi2GetEventIndicators(c, (ctypes.c_double * self.n_indicators)(), self.n_indicators)
        if call == "getContinuousStates":
            return m.fmi2GetContinuousStates(c, x, 6)
        if call == "getNominalsOfContinuousStates":
            return m.fmi2GetNominalsOfContinuousStates(c, x, 6)
        if call == "doStep":
            do_step = m.dll.fmi2DoStep
            do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
            do_step.restype = ctypes.c_int
            if do_step(c, 0.0, 0.1, 1) != 0:
                raise FMICallException(function="fmi2DoStep", status=ERROR)
            return None
        raise AssertionError(call)


@pytest.mark.parametrize("state", STATES)
@pytest.mark.parametrize("call", list(LEGAL))
def test_model_exchange_state_machine(model_description, unzipdir, state, call):
    f = Me(model_description, unzipdir)
    try:
        f.reach(state)
        if call == "doStep":
            # Not a Model Exchange function: the symbol exists, the call is illegal everywhere.
            with pytest.raises(FMICallException):
                f.attempt(call)
            assert "illegal call" in f.last()
        elif state in LEGAL[call]:
            n = len(_MESSAGES[f.name])
            f.attempt(call)
            assert not any("illegal call" in m for _, _, m in _MESSAGES[f.name][n:])
        else:
            with pytest.raises(FMICallException) as e:
                f.attempt(call)
            assert e.value.status == ERROR
            assert f"fmi2{call[0].upper()}{call[1:]}: illegal call in state {state}" in f.last(), f.last()
    finally:
        f.m.freeInstance()


def test_the_start_from_rest_is_a_time_event_with_finite_derivatives_at_time_zero(model_description, unzipdir):
    f = Me(model_description, unzipdir)
    m = f.m
    m.setupExperiment(startTime=0.0)
    m.enterInitializationMode()
    m.exitInitializationMode()
    info = m.newDiscreteStates()
    assert info[4] and info[5] == pytest.approx(0.5 * math.sqrt(100 / 9.81), rel=0.05)  # the hand-over
    m.enterContinuousTimeMode()
    c = m.component
    d = (ctypes.c_double * 6)()
    m.fmi2GetDerivatives(c, d, 6)
    assert all(math.isfinite(v) for v in d) and d[1] > 0  # u_c' = (A - C)/T, no 0/0
    n = model_description.numberOfEventIndicators
    z = (ctypes.c_double * n)()
    m.fmi2GetEventIndicators(c, z, n)
    assert list(z) == [1.0] * n  # the switches idle on the series, no probe in use
    # An importer that lands at the hand-over with wrong states is put right there.
    m.setTime(info[5])
    m.fmi2SetContinuousStates(c, (ctypes.c_double * 6)(*[9.0] * 6), 6)
    m.enterEventMode()
    info = m.newDiscreteStates()
    assert info[3] and not info[4]  # states changed, no further time event
    x = (ctypes.c_double * 6)()
    m.fmi2GetContinuousStates(c, x, 6)
    assert 0 < x[1] < 1 and x[2] > 1
    m.freeInstance()


def test_states_and_sizes_an_importer_gets_wrong_are_errors(model_description, unzipdir):
    f = Me(model_description, unzipdir)
    m, c = f.m, f.m.component
    f.reach("continuousTimeMode")
    x = (ctypes.c_double * 6)(0.0, 0.1, math.nan, 0.0, 1.0, 0.0)
    with pytest.raises(FMICallException):
        m.fmi2SetContinuousStates(c, x, 6)
    assert "state 2 (`g`) = NaN is not finite" in f.last()
    m.reset()
    f.reach("continuousTimeMode")
    with pytest.raises(FMICallException):
        m.fmi2GetDerivatives(c, x, 5)
    assert "has 5 elements, but the FMU has 6" in f.last()
    m.reset()
    f.reach("continuousTimeMode")
    # A stage at u_c = 0 with f' != 0 while moving: C f'/u_c is infinite there.
    m.setTime(5.0)
    m.fmi2SetContinuousStates(c, (ctypes.c_double * 6)(1.0, 0.0, 1.2, 0.1, 1.1, 0.2), 6)
    with pytest.raises(FMICallException):
        m.fmi2GetDerivatives(c, x, 6)
    assert "are not finite" in f.last() and "reduce its step size" in f.last()
    m.freeInstance()
