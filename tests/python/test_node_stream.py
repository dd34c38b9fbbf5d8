"""A Python subscriber (eclipse-zenoh from PyPI) in its own process receives every step that
avalanche-node publishes and checks the payload schema: once with the node as a peer of the
subscriber, once with both as clients of a router (a session opened here with mode "router"),
once through the production router zenohd ($ZENOHD, installed by scripts/test.sh).

The node binary is $AVALANCHE_NODE_BIN, by default target/debug/avalanche-node (built by
`cargo test --workspace`; built here with `cargo build -p avalanche-node` when missing).
Everything runs on 127.0.0.1 with multicast scouting off, on ports found free by the OS.
"""

import json
import queue
import signal
import subprocess

import jsonschema
import pytest

from node_support import HANG_GUARD, free_port, node_bin, scenario, session, start_zenohd  # noqa: F401

ENVELOPE = ["schema_version", "scenario", "seq"]
MODES = ["rest", "extend", "contract", "stick", "deposited"]
JSON_TYPES = {"real": "number", "integer": "integer", "boolean": "boolean"}
SCHEMA_VERSION = 2


def query_one(session, key):
    replies = list(session.get(key))
    assert len(replies) == 1, f"one reply to {key}"
    ok = replies[0].ok
    assert ok is not None, f"{key}: error reply"
    assert str(ok.encoding) == "application/json"
    return json.loads(ok.payload.to_bytes())


def state_schema(outputs):
    """A JSON Schema of the state message, from the output table the node describes."""
    props = {
        "schema_version": {"const": SCHEMA_VERSION},
        "scenario": {"type": "string"},
        "seq": {"type": "integer", "minimum": 0},
    }
    for o in outputs:
        props[o["name"]] = {"enum": MODES} if o["kind"] == "mode" else {"type": JSON_TYPES[o["kind"]]}
    return {
        "type": "object",
        "properties": props,
        "required": list(props),
        "additionalProperties": False,
    }


@pytest.fixture(params=["peer", "router", "zenohd"])
def run(request, node_bin, tmp_path):
    """Starts a node publishing to a subscriber in this process; yields (session, messages, node).

    peer: the subscriber's session listens, the node (a peer) connects to it.
    router: a session opened here with mode "router" listens; the subscriber's session and the
    node are both its clients.
    zenohd: the same with the production router zenohd as a separate process.
    """
    port = free_port()
    zenohd = None
    if request.param == "peer":
        router = None
        sub_session = session("peer", listen=port)
        node_flags = ["--mode", "peer", "--listen", f"tcp/127.0.0.1:{free_port()}"]
    elif request.param == "router":
        router = session("router", listen=port)
        sub_session = session("client", connect=port)
        node_flags = ["--mode", "client"]
    else:
        router = None
        zenohd = start_zenohd(port)
        sub_session = session("client", connect=port)
        node_flags = ["--mode", "client"]
    messages = queue.Queue()
    sub = sub_session.declare_subscriber(
        "pytest/node/**",
        lambda s: messages.put((str(s.key_expr), str(s.encoding), s.payload.to_bytes())),
    )
    path = scenario(tmp_path, 10.0, 0.005)
    node = subprocess.Popen(
        [
            str(node_bin), str(path), *node_flags, "--connect", f"tcp/127.0.0.1:{port}",
            "--no-multicast", "--prefix", "pytest/node", "--id", "py", "--wait-subscriber", "--hold",
        ],
        stdin=subprocess.DEVNULL,
    )
    try:
        yield sub_session, messages, node
    finally:
        if node.poll() is None:
            node.kill()
            node.wait()
        sub.undeclare()
        sub_session.close()
        if router is not None:
            router.close()
        if zenohd is not None:
            zenohd.terminate()
            zenohd.wait(timeout=HANG_GUARD)


def next_message(messages):
    try:
        return messages.get(timeout=HANG_GUARD)
    except queue.Empty:
        pytest.fail("no message from the node before the hang guard")


def test_python_subscriber_receives_every_step_with_the_documented_schema(run):
    sub_session, messages, node = run
    key, enc, payload = next_message(messages)
    started = json.loads(payload)
    assert (key, enc, started["status"]) == ("pytest/node/py/status", "application/json", "started")
    steps = started["steps"]

    states, events = [], []
    while True:
        key, enc, payload = next_message(messages)
        assert enc == "application/json"
        msg = json.loads(payload)
        if key == "pytest/node/py/state":
            states.append(msg)
        elif msg["status"] == "event":
            events.append(msg)
        else:
            assert msg["status"] == "finished", msg
            assert msg["steps"] == steps
            break

    # Every step, in order, no gap.
    assert len(states) == steps == 2001
    assert [m["seq"] for m in states] == list(range(steps))
    assert events and events[0]["event"] == "start"

    # The schema: the envelope, then the outputs of the table in its order, each of its kind.
    sc = query_one(sub_session, "pytest/node/py/scenario")
    assert sc["schema_version"] == SCHEMA_VERSION and sc["scenario"] == "py" and sc["steps"] == steps
    names = [o["name"] for o in sc["outputs"]]
    schema = state_schema(sc["outputs"])
    validator = jsonschema.Draft202012Validator(schema)
    for m in states:
        assert list(m) == ENVELOPE + names
        validator.validate(m)
        assert m["scenario"] == "py"

    # The values hang together: geometry and the time scale.
    ts = sc["time_scale_s"]
    for m in states:
        assert m["time"] == pytest.approx(m["t"] * ts, rel=1e-12)
        assert m["front"] - m["rear"] == pytest.approx(2 * m["semi_length"], rel=1e-9, abs=1e-9)
        assert m["front_speed"] - m["rear_speed"] == pytest.approx(2 * m["semi_length_rate"], rel=1e-9, abs=1e-9)
    assert states[0]["t"] == 0.0 and states[-1]["t"] == pytest.approx(10.0)
    assert len({m["mode"] for m in states}) >= 2, "the run switches modes"

    # A late query gets the last state; SIGTERM while holding ends with exit status 0.
    assert query_one(sub_session, "pytest/node/py/state") == states[-1]
    node.send_signal(signal.SIGTERM)
    assert node.wait(timeout=HANG_GUARD) == 0
