"""The FMU through fmpy's low-level API (FMU2Slave): interleaved instances, FMU state get/set and
serialization with bit-exact replay, the state machine (every illegal call in every reachable
state), bad values, unknown value references, null pointers, time checks, logging, and a slope
lowered mid-run until the pile deposits."""

import ctypes
import math
import random
import re

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2ModelExchange, fmi2PendingStatus, fmi2Terminated

from conftest import _CALLBACKS, _MESSAGES, FIG4, Fmu, output_names, reach_state

ERROR, DISCARD, FATAL = 3, 2, 4


def run(f, h, n):
    for _ in range(n):
        f.step(h)


def snapshot(f):
    return f.reals(output_names(f.md))


def fails(status, fn, *args):
    with pytest.raises(FMICallException) as e:
        fn(*args)
    assert e.value.status == status
    return e.value


# --- several instances --------------------------------------------------------------------------


def test_two_instances_interleaved_equal_their_solo_runs(make_fmu):
    a, b = make_fmu().init(), make_fmu().init(**FIG4)
    for k in range(200):
        a.step(0.1)
        b.step(0.07)
    ra, rb = snapshot(a), snapshot(b)
    sa, sb = make_fmu().init(), make_fmu().init(**FIG4)
    run(sa, 0.1, 200)
    run(sb, 0.07, 200)
    assert ra == snapshot(sa)
    assert rb == snapshot(sb)
    assert ra != rb


# --- FMU state ----------------------------------------------------------------------------------


def test_get_and_set_state_replays_bit_exactly(make_fmu):
    f = make_fmu().init(**FIG4)
    run(f, 0.05, 300)
    state = f.slave.getFMUstate()
    t0 = f.time
    first = []
    for _ in range(400):
        f.step(0.05)
        first.append(snapshot(f))
    f.slave.terminate()
    f.slave.setFMUstate(state)  # legal in terminated: back to stepComplete at t0
    f.time = t0
    for k in range(400):
        f.step(0.05)
        assert snapshot(f) == first[k]
    # The same state object again (a state may be set many times), and overwritten in place.
    f.slave.setFMUstate(state)
    f.time = t0
    f.slave.fmi2GetFMUstate(f.slave.component, ctypes.byref(state))
    f.slave.freeFMUstate(state)
    assert not state


def test_serialized_state_replays_in_another_instance(make_fmu):
    f = make_fmu().init(**FIG4)
    run(f, 0.1, 150)
    state = f.slave.getFMUstate()
    data = f.slave.serializeFMUstate(state)
    f.slave.freeFMUstate(state)
    t0 = f.time
    run(f, 0.1, 150)
    expected = snapshot(f)

    g = make_fmu()  # freshly instantiated, never initialized
    restored = g.slave.deSerializeFMUstate(data)
    g.slave.setFMUstate(restored)
    g.slave.freeFMUstate(restored)
    g.time = t0
    assert g.get("time") == pytest.approx(t0, abs=1e-12)
    run(g, 0.1, 150)
    assert snapshot(g) == expected
    # Serializing the restored state gives the same bytes.
    s2 = g.slave.getFMUstate()
    h = make_fmu()
    again = h.slave.deSerializeFMUstate(data)
    assert h.slave.serializeFMUstate(again) == data
    g.slave.freeFMUstate(s2)
    h.slave.freeFMUstate(again)


def test_state_taken_before_initialization_restores_instantiated(make_fmu):
    f = make_fmu()
    f.set(release_height=20.0)
    s = f.slave.getFMUstate()
    f.init()
    run(f, 1.0, 5)
    f.slave.setFMUstate(s)
    f.slave.freeFMUstate(s)
    fails(ERROR, f.slave.doStep, 0.0, 1.0)  # instantiated again: stepping is illegal
    assert "illegal call in state instantiated" in f.last_message()
    f.slave.reset()
    f.slave.enterInitializationMode()
    assert f.get("release_height") == 10.0  # reset gives start values


def garbage_cases(data):
    rnd = random.Random(7)
    yield "empty", b""
    yield "truncated", data[:-1]
    yield "half", data[: len(data) // 2]
    yield "one more byte", data + b"\0"
    yield "random", bytes(rnd.randrange(256) for _ in range(len(data)))
    yield "other magic", b"XXXXXXXX" + data[8:]
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0x10
    yield "flipped payload byte", bytes(flipped)
    version = bytearray(data)
    version[8] += 1
    yield "future version", bytes(version)
    guid = bytearray(data)
    guid[12] ^= 0xFF
    yield "foreign GUID", bytes(guid)


def test_garbage_bytes_are_errors_and_the_instance_recovers_from_a_state(make_fmu):
    f = make_fmu().init()
    run(f, 0.5, 10)
    good = f.slave.getFMUstate()
    data = f.slave.serializeFMUstate(good)
    before = snapshot(f)
    for label, bad in garbage_cases(data):
        fails(ERROR, f.slave.deSerializeFMUstate, bad)
        assert "fmi2DeSerializeFMUstate" in f.last_message(), label
        # In the error state only what the standard allows: reading yes, stepping no.
        assert snapshot(f) == before
        fails(ERROR, f.slave.doStep, f.time, 0.5)
        f.slave.setFMUstate(good)  # allowed in error, and leaves it
    assert "foreign" not in f.last_message()
    f.step(0.5)
    f.slave.freeFMUstate(good)


def test_foreign_pointers_are_errors(make_fmu):
    f = make_fmu().init()
    fails(ERROR, f.slave.fmi2SetFMUstate, f.slave.component, None)
    f.slave.reset()
    # An instance pointer is not an FMU state.
    fails(ERROR, f.slave.fmi2SetFMUstate, f.slave.component, f.slave.component)
    assert "not an FMU state" in f.last_message()


def test_serialize_with_wrong_size_is_an_error(make_fmu):
    f = make_fmu().init()
    s = f.slave.getFMUstate()
    size = ctypes.c_size_t()
    f.slave.fmi2SerializedFMUstateSize(f.slave.component, s, ctypes.byref(size))
    buf = (ctypes.c_char * (size.value + 8))()
    fails(ERROR, f.slave.fmi2SerializeFMUstate, f.slave.component, s, buf, size.value + 8)
    assert "ask for the serialized state's size first" in f.last_message()
    f.slave.setFMUstate(s)
    f.slave.freeFMUstate(s)


# --- the state machine --------------------------------------------------------------------------

# The standard's table (FMI 2.0.4, 4.2.4) for the states an instance can reach here.
STATES = ["instantiated", "initializationMode", "stepComplete", "terminated", "error"]
LEGAL = {
    "setDebugLogging": STATES,
    "setupExperiment": ["instantiated"],
    "enterInitializationMode": ["instantiated"],
    "exitInitializationMode": ["initializationMode"],
    "terminate": ["stepComplete"],
    "reset": STATES,
    "getReal": ["initializationMode", "stepComplete", "terminated", "error"],
    "getInteger": ["initializationMode", "stepComplete", "terminated", "error"],
    "getBoolean": ["initializationMode", "stepComplete", "terminated", "error"],
    "getString": ["initializationMode", "stepComplete", "terminated", "error"],
    "setReal": ["instantiated", "initializationMode", "stepComplete"],
    "setInteger": ["instantiated", "initializationMode", "stepComplete"],
    "setBoolean": ["instantiated", "initializationMode", "stepComplete"],
    "setString": ["instantiated", "initializationMode", "stepComplete"],
    "getFMUstate": STATES,
    "setFMUstate": STATES,
    "freeFMUstate": STATES,
    "serializedFMUstateSize": STATES,
    "serializeFMUstate": STATES,
    "deSerializeFMUstate": STATES,
    "getDirectionalDerivative": ["initializationMode", "stepComplete", "terminated", "error"],
    "setRealInputDerivatives": ["instantiated", "initializationMode", "stepComplete"],
    "getRealOutputDerivatives": ["stepComplete", "terminated", "error"],
    "doStep": ["stepComplete"],
    "cancelStep": [],
    "getStatus": ["stepComplete", "terminated"],
    "getRealStatus": ["stepComplete", "terminated"],
    "getIntegerStatus": ["stepComplete", "terminated"],
    "getBooleanStatus": ["stepComplete", "terminated"],
    "getStringStatus": ["stepComplete", "terminated"],
}


def reach(f, state):
    s = f.slave
    reach_state(state, "instantiated", {
        "error": ("instantiated", lambda: fails(ERROR, s.exitInitializationMode)),  # illegal in instantiated
        "initializationMode": ("instantiated", lambda: (s.setupExperiment(startTime=0.0), s.enterInitializationMode())),
        "stepComplete": ("initializationMode", s.exitInitializationMode),
        "terminated": ("stepComplete", s.terminate),
    })


def attempt(f, call, saved):
    """Makes `call` with arguments that are valid wherever the call is legal."""
    s, c = f.slave, f.slave.component
    vr_slope, vr_method, vr_moving = f.vr("slope"), f.vr("method"), f.vr("moving")
    vr_x = f.vr("x_c")
    arr = lambda t, *v: (t * len(v))(*v)
    VR = ctypes.c_uint
    if call == "setDebugLogging":
        return s.setDebugLogging(True, ["logEvents"])
    if call == "setupExperiment":
        return s.setupExperiment(startTime=0.0)
    if call in ("enterInitializationMode", "exitInitializationMode", "terminate", "reset", "cancelStep"):
        return getattr(s, call)()
    if call == "getReal":
        return s.getReal([vr_x])
    if call == "getInteger":
        return s.getInteger([vr_method])
    if call == "getBoolean":
        return s.getBoolean([vr_moving])
    if call == "getString":
        return s.fmi2GetString(c, arr(VR), 0, (ctypes.c_char_p * 1)())
    if call == "setReal":
        return s.setReal([vr_slope], [math.radians(39)])
    if call == "setInteger":
        return s.fmi2SetInteger(c, arr(VR), 0, arr(ctypes.c_int))
    if call == "setBoolean":
        return s.fmi2SetBoolean(c, arr(VR), 0, arr(ctypes.c_int))
    if call == "setString":
        return s.fmi2SetString(c, arr(VR), 0, (ctypes.c_char_p * 1)())
    if call == "getFMUstate":
        st = s.getFMUstate()
        return s.freeFMUstate(st)
    if call == "setFMUstate":
        return s.setFMUstate(saved)
    if call == "freeFMUstate":
        return s.fmi2FreeFMUstate(c, ctypes.byref(ctypes.c_void_p()))
    if call == "serializedFMUstateSize":
        n = ctypes.c_size_t()
        return s.fmi2SerializedFMUstateSize(c, saved, ctypes.byref(n))
    if call == "serializeFMUstate":
        n = ctypes.c_size_t()
        f.other.slave.fmi2SerializedFMUstateSize(f.other.slave.component, saved, ctypes.byref(n))
        buf = (ctypes.c_char * n.value)()
        return s.fmi2SerializeFMUstate(c, saved, buf, n.value)
    if call == "deSerializeFMUstate":
        st = s.deSerializeFMUstate(f.other_bytes)
        return s.freeFMUstate(st)
    if call == "getDirectionalDerivative":
        return s.fmi2GetDirectionalDerivative(c, arr(VR), 0, arr(VR), 0, arr(ctypes.c_double), arr(ctypes.c_double))
    if call == "setRealInputDerivatives":
        return s.fmi2SetRealInputDerivatives(c, arr(VR), 0, arr(ctypes.c_int), arr(ctypes.c_double))
    if call == "getRealOutputDerivatives":
        return s.fmi2GetRealOutputDerivatives(c, arr(VR), 0, arr(ctypes.c_int), arr(ctypes.c_double))
    if call == "doStep":
        return s.doStep(0.0, 0.1)
    if call == "getStatus":
        return s.getStatus(fmi2DoStepStatus)
    if call == "getRealStatus":
        return s.getRealStatus(fmi2LastSuccessfulTime)
    if call == "getIntegerStatus":
        return s.getIntegerStatus(fmi2DoStepStatus)
    if call == "getBooleanStatus":
        return s.getBooleanStatus(fmi2Terminated)
    if call == "getStringStatus":
        return s.fmi2GetStringStatus(c, fmi2PendingStatus, ctypes.byref(ctypes.c_char_p()))
    raise AssertionError(call)


# Legal calls that still refuse, by design: no directional derivatives, no input
# interpolation, no output derivatives; status kinds that only follow fmi2Pending/fmi2Discard.
REFUSED_WHEN_LEGAL = {
    "getDirectionalDerivative": ERROR,
    "setRealInputDerivatives": ERROR,
    "getRealOutputDerivatives": ERROR,
    "getStatus": DISCARD,
    "getIntegerStatus": DISCARD,
    "getStringStatus": DISCARD,
}


@pytest.mark.parametrize("state", STATES)
@pytest.mark.parametrize("call", list(LEGAL))
def test_state_machine(model_description, unzipdir, state, call):
    f = Fmu(model_description, unzipdir)
    other = Fmu(model_description, unzipdir).init()
    saved = other.slave.getFMUstate()
    f.other, f.other_bytes = other, other.slave.serializeFMUstate(saved)
    try:
        reach(f, state)
        n_before = len(f.messages)
        if state in LEGAL[call]:
            expected = REFUSED_WHEN_LEGAL.get(call)
            if expected is None:
                attempt(f, call, saved)
            else:
                fails(expected, attempt, f, call, saved)
            assert not any("illegal call" in m for _, _, m in f.messages[n_before:]), f.messages
        else:
            fails(ERROR, attempt, f, call, saved)
            msg = f.last_message()
            assert f"fmi2{call[0].upper()}{call[1:]}: illegal call in state {state}" in msg, msg
            # After fmi2Error only what the standard allows: stepping is refused ...
            fails(ERROR, f.slave.doStep, 0.0, 0.1)
            assert "illegal call in state error" in f.last_message()
            # ... resetting is allowed and starts afresh.
            f.slave.reset()
            f.init()
            f.step(0.1)
    finally:
        other.slave.freeFMUstate(saved)
        other.free()
        f.free()


def test_status_inquiries(make_fmu):
    f = make_fmu(logging_on=True).init()
    run(f, 0.25, 4)
    assert f.slave.getRealStatus(fmi2LastSuccessfulTime) == 1.0
    assert f.slave.getBooleanStatus(fmi2Terminated) is False
    fails(DISCARD, f.slave.getStatus, fmi2DoStepStatus)
    assert "never returns fmi2Pending" in f.last_message()
    # A status kind outside the enumeration is an error.
    fails(ERROR, f.slave.fmi2GetRealStatus, f.slave.component, 17, ctypes.byref(ctypes.c_double()))
    assert "unknown fmi2StatusKind 17" in f.last_message()


# --- instantiation -------------------------------------------------------------------------------


def test_wrong_guid_and_wrong_type_are_refused(model_description, unzipdir):
    with pytest.raises(Exception, match="Failed to instantiate"):
        Fmu(model_description, unzipdir, name="wrongguid", guid="{00000000-0000-0000-0000-000000000000}")
    assert any("wrong GUID" in m for _, _, m in _MESSAGES["wrongguid"])
    s = FMU2Slave(
        guid=model_description.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=model_description.coSimulation.modelIdentifier,
        instanceName="asme",
    )
    _MESSAGES["asme"] = []
    made = s.fmi2Instantiate(b"asme", 7, model_description.guid.encode(), b"", ctypes.byref(_CALLBACKS), 0, 0)
    assert not made
    assert any("fmuType = 7 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)" in m for _, _, m in _MESSAGES["asme"])
    s.freeLibrary()


def test_a_refused_instantiation_is_logged_under_the_instance_name_as_given(model_description, unzipdir):
    # The instance name is a plain string argument of the logger, not part of the printf format:
    # a `%` in it stays single, as in every later message of the instance.
    with pytest.raises(Exception, match="Failed to instantiate"):
        Fmu(model_description, unzipdir, name="100% wrong", guid="{00000000-0000-0000-0000-000000000000}")
    assert any("wrong GUID" in m for _, _, m in _MESSAGES["100% wrong"])


# --- values --------------------------------------------------------------------------------------

BAD_REALS = [
    ("release_semi_length", [math.nan, math.inf, -math.inf, 0.0, -1.0]),
    ("release_semi_width", [math.nan, math.inf, 0.0]),
    ("release_height", [math.nan, -math.inf, -5.0]),
    ("gravity", [math.nan, math.inf, 0.0]),
    ("internal_friction", [math.nan, -1e-9, math.pi / 2, 2.0]),
    ("initial_speed", [math.nan, math.inf, -0.1]),
    ("rtol", [math.nan, 0.0, 1e-16, 1.0, math.inf]),
    ("atol", [math.nan, -1e-12, 0.0, 1.0]),
    ("slope", [math.nan, math.inf, -0.01, math.pi / 2]),
    ("bed_friction_front", [math.nan, -math.inf, -0.1, 1.6]),
    ("bed_friction_rear", [math.nan, math.inf, -1e-9]),
    ("voellmy_xi", [math.nan, -math.inf, 0.0, -3.0]),
]


@pytest.mark.parametrize("name,values", BAD_REALS)
def test_bad_real_values_are_errors_naming_variable_value_and_range(make_fmu, name, values):
    for v in values:
        f = make_fmu()
        f.slave.enterInitializationMode()
        old = f.get(name)
        e = fails(ERROR, f.slave.setReal, [f.vr(name)], [v])
        msg = f.last_message()
        assert f"`{name}`" in msg and "out of range: allowed" in msg, msg
        shown = float(re.search(r"\(the value set: (\S+)\)", msg).group(1))
        assert shown == v or (math.isnan(shown) and math.isnan(v)), msg
        assert f.get(name) == old  # unchanged (readable in the error state)
        f.slave.reset()


def test_bad_value_in_a_batch_changes_nothing(make_fmu):
    f = make_fmu()
    f.slave.enterInitializationMode()
    fails(ERROR, f.slave.setReal, [f.vr("release_height"), f.vr("gravity")], [20.0, -1.0])
    assert f.get("release_height") == 10.0


def test_bad_inputs_while_running_leave_the_run_unchanged(make_fmu):
    f = make_fmu().init()
    run(f, 0.5, 10)
    state = f.slave.getFMUstate()
    before = snapshot(f)
    for name, v in [("slope", math.nan), ("slope", 2.0), ("voellmy_xi", -1.0), ("bed_friction_rear", math.inf)]:
        fails(ERROR, f.slave.setReal, [f.vr(name)], [v])
        assert f"`{name}`" in f.last_message()
        assert snapshot(f) == before
        f.slave.setFMUstate(state)
    # Each angle in range, together too rough for the internal friction: named jointly.
    fails(ERROR, f.slave.setReal, [f.vr("bed_friction_front")], [math.radians(50)])
    msg = f.last_message()
    assert "mean bed friction angle" in msg and "`bed_friction_front`" in msg and "`internal_friction` = 35" in msg, msg
    f.slave.setFMUstate(state)
    # A fixed parameter cannot change while running.
    fails(ERROR, f.slave.setReal, [f.vr("gravity")], [9.8])
    assert "fixed parameter" in f.last_message() and "stepComplete" in f.last_message()
    f.slave.setFMUstate(state)
    f.step(0.5)
    f.slave.freeFMUstate(state)


def test_joint_parameter_check_at_exit_initialization(make_fmu):
    f = make_fmu()
    f.set(internal_friction=math.radians(20))  # below the mean bed friction of 30.3 degrees
    f.slave.setupExperiment()
    f.slave.enterInitializationMode()
    fails(ERROR, f.slave.exitInitializationMode)
    assert "`internal_friction`" in f.last_message()


def test_bad_integers_booleans_and_strings(make_fmu):
    f = make_fmu()
    for v in [0, 6, -1]:
        fails(ERROR, f.slave.setInteger, [f.vr("method")], [v])
        assert "`method`" in f.last_message() and "one of rk4, dopri5, dop853, rodas4, auto" in f.last_message()
        f.slave.reset()
    fails(ERROR, f.slave.setBoolean, [f.vr("moving")], [True])
    assert "`moving` is an output" in f.last_message()
    f.slave.reset()
    fails(ERROR, f.slave.setReal, [f.vr("x_c")], [1.0])
    assert "`x_c` is an output" in f.last_message()
    f.slave.reset()
    fails(ERROR, f.slave.setReal, [f.vr("time")], [1.0])
    assert "`time` is an independent" in f.last_message()


def test_unknown_and_mistyped_value_references(make_fmu):
    f = make_fmu().init()
    n = len(f.md.modelVariables)
    for call, args in [
        (f.slave.getReal, ([n],)),
        (f.slave.getInteger, ([10**6],)),
        (f.slave.getBoolean, ([2**32 - 1],)),
        (f.slave.setReal, ([n + 5], [1.0])),
    ]:
        fails(ERROR, call, *args)
        assert "unknown value reference" in f.last_message()
        f.slave.reset()
        f.init()
    fails(ERROR, f.slave.getInteger, [f.vr("x_c")])
    assert "of type Real: use fmi2GetReal" in f.last_message()
    f.slave.reset()
    f.init()
    fails(ERROR, f.slave.getReal, [f.vr("mode")])
    assert "Enumeration" in f.last_message()
    f.slave.reset()
    f.init()
    fails(ERROR, f.slave.getString, [f.vr("x_c")])


def test_null_pointers_are_errors(make_fmu):
    f = make_fmu().init()
    s, c = f.slave, f.slave.component
    fails(ERROR, s.fmi2GetReal, c, None, 1, None)
    assert "vr[] is NULL" in f.last_message()
    s.reset()
    f.init()
    vr = (ctypes.c_uint * 1)(f.vr("x_c"))
    fails(ERROR, s.fmi2GetReal, c, vr, 1, None)
    assert "value[] is NULL" in f.last_message()
    s.reset()
    fails(ERROR, s.fmi2GetFMUstate, c, None)
    s.reset()
    fails(ERROR, s.fmi2SetDebugLogging, c, 1, 2, None)
    # A null instance is an error, not a crash.
    fails(ERROR, s.fmi2DoStep, None, 0.0, 1.0, 1)


# --- time ----------------------------------------------------------------------------------------


def test_communication_point_must_match_and_steps_must_be_positive(make_fmu):
    f = make_fmu().init()
    f.step(1.0)
    fails(ERROR, f.slave.doStep, 2.0, 1.0)
    assert "does not match the FMU's time 1 s" in f.last_message()
    for t, h in [(1.0, 0.0), (1.0, -1.0), (1.0, math.nan), (1.0, math.inf), (math.nan, 1.0)]:
        f.slave.reset()
        f.init()
        f.step(1.0)
        fails(ERROR, f.slave.doStep, t, h)


def test_a_step_past_stop_time_is_an_error(make_fmu):
    f = make_fmu().init(stop=10.0)
    run(f, 2.5, 4)  # lands on stopTime
    fails(ERROR, f.slave.doStep, 10.0, 0.1)
    assert "past stopTime = 10 s" in f.last_message()
    f.slave.reset()
    fails(ERROR, f.slave.setupExperiment, None, 5.0, 1.0)  # stop before start
    f.slave.reset()
    fails(ERROR, f.slave.setupExperiment, None, -1.0, None)
    assert "startTime = -1" in f.last_message()
    f.slave.reset()
    fails(ERROR, f.slave.setupExperiment, 2.0, 0.0, None)
    assert "tolerance = 2" in f.last_message()


def test_a_step_that_needs_more_than_max_steps_is_an_error_that_says_what_to_do(make_fmu):
    f = make_fmu()
    f.set(max_steps=5)
    f.init()
    fails(ERROR, f.slave.doStep, 0.0, 60.0)
    msg = f.last_message()
    assert "stopped after 5 integrator steps" in msg and "raise `max_steps`" in msg, msg
    # The instance keeps what it reached, readable in the error state.
    assert math.isfinite(f.get("x_c"))


def test_start_time_after_release_continues_the_run(make_fmu):
    a = make_fmu().init()
    run(a, 0.5, 40)
    b = make_fmu().init(start=20.0)
    assert b.get("time") == pytest.approx(20.0, rel=1e-15)
    assert b.get("x_c") == pytest.approx(a.get("x_c"), rel=1e-7)
    run(a, 0.5, 20)
    run(b, 0.5, 20)
    assert b.get("u_c") == pytest.approx(a.get("u_c"), rel=1e-7)


def test_experiment_tolerance_replaces_rtol(make_fmu):
    loose = make_fmu().init(tolerance=1e-3)
    tight = make_fmu().init(tolerance=1e-10)
    run(loose, 5.0, 6)
    run(tight, 5.0, 6)
    assert loose.get("x_c") != tight.get("x_c")
    assert loose.get("x_c") == pytest.approx(tight.get("x_c"), rel=1e-3)


def test_reset_returns_to_start_values(make_fmu):
    f = make_fmu()
    f.init(release_height=30.0, slope=math.radians(45))
    run(f, 1.0, 5)
    f.slave.reset()
    f.slave.enterInitializationMode()
    assert f.get("release_height") == 10.0 and f.get("slope") == math.radians(40)
    fresh = make_fmu()
    fresh.slave.enterInitializationMode()
    assert snapshot(f) == snapshot(fresh)


# --- logging -------------------------------------------------------------------------------------


def test_debug_logging_categories(make_fmu):
    f = make_fmu(logging_on=False).init(**FIG4)
    run(f, 1.0, 3)
    assert not any(cat == "logEvents" for _, cat, _ in f.messages)
    f.slave.setDebugLogging(True, ["logEvents"])
    run(f, 1.0, 25)
    events = [m for _, cat, m in f.messages if cat == "logEvents"]
    assert any("down-slope extend -> stick" in m for m in events), events
    assert all(m.startswith("time ") for m in events)
    f.slave.setDebugLogging(False, [])  # all off, errors included
    n = len(f.messages)
    fails(ERROR, f.slave.doStep, 0.0, 1.0)
    assert len(f.messages) == n
    f.slave.reset()  # back to the categories of fmi2Instantiate: errors on
    fails(ERROR, f.slave.setDebugLogging, True, ["logNothing"])
    assert "unknown log category \"logNothing\"" in f.last_message()


def test_validity_warnings_are_logged(make_fmu):
    f = make_fmu(logging_on=True).init(release_semi_width=150.0)  # eps_xy > 1
    assert f.get("valid") is False
    warnings = [(s, m) for s, cat, m in f.messages if cat == "logValidity"]
    assert warnings and all(s == 1 for s, _ in warnings) and any("eps_xy > 1" in m for _, m in warnings)


# --- a track that flattens -----------------------------------------------------------------------


def test_lowering_the_slope_deposits_the_pile_and_raising_it_restarts(make_fmu):
    f = make_fmu(logging_on=True).init()
    run(f, 0.5, 40)
    assert f.get("mode") in (2, 3, 4) and f.get("moving") is True
    events_before = f.get("events")
    f.set(slope=math.radians(15))  # tan 15° < tan of the mean bed friction: it decelerates
    deposited_at = None
    for _ in range(200):
        f.step(0.5)
        if f.get("mode") == 5:
            deposited_at = f.time
            break
    assert deposited_at is not None, "the pile never stopped"
    assert f.get("moving") is False and f.get("u_c") == 0.0
    assert f.get("events") > events_before
    events = [m for _, cat, m in f.messages if cat == "logEvents"]
    assert "stopped, deposited" in events[-1], events
    x = f.get("x_c")
    run(f, 1.0, 10)
    assert f.get("x_c") == x and f.get("mode") == 5
    f.set(slope=math.radians(45))  # steep again: it starts from rest
    f.step(0.5)
    assert f.get("moving") is True and f.get("mode") in (2, 3, 4)
    assert f.get("x_c") > x
