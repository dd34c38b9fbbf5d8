"""A Python subscriber (eclipse-zenoh from PyPI) in its own process receives every step that
avalanche-node publishes and checks the payload schema: once with the node as a peer of the
subscriber, once with both as clients of a router (a session opened here with mode "router"),
once through the production router zenohd. node_support.py says where the binaries come from.
"""

import contextlib
import json

import jsonschema
import pytest

from node_support import (  # noqa: F401
    Node, Subscription, Zenohd, client_of, free_port, node_bin, peer_of, scenario, session,
)

ENVELOPE = ["schema_version", "scenario", "seq"]
MODES = ["rest", "extend", "contract", "stick", "deposited"]
JSON_TYPES = {"real": "number", "integer": "integer", "boolean": "boolean"}
SCHEMA_VERSION = 4


# One probe ahead of the release on the centre line and one section through it.
STATIONS = '[[probe]]\nname = "gauge"\nx = 3.0\ny = 0.0\n[[section]]\nname = "line"\nx = 3.0\n'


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
    """Starts a node publishing to a subscriber in this process; yields (session, subscription, node).

    peer: the subscriber's session listens, the node (a peer) connects to it.
    router: a session opened here with mode "router" listens; the subscriber's session and the
    node are both its clients.
    zenohd: the same with the production router zenohd as a separate process.
    """
    with contextlib.ExitStack() as stack:
        if request.param == "peer":
            port = free_port()
            sub_session = stack.enter_context(session("peer", listen=port))
            link = peer_of(port, free_port())
        else:
            if request.param == "router":
                port = free_port()
                stack.enter_context(session("router", listen=port))
            else:
                port = stack.enter_context(Zenohd()).port
            sub_session = stack.enter_context(session("client", connect=port))
            link = client_of(port)
        subscription = Subscription(sub_session, "pytest/node/**")
        path = scenario(tmp_path, 10.0, 0.005, extra=STATIONS)
        node = Node(node_bin, [path, *link, "--prefix", "pytest/node", "--id", "py", "--wait-subscriber", "--hold"])
        with node:
            yield sub_session, subscription, node


def test_python_subscriber_receives_every_step_with_the_documented_schema(run):
    sub_session, subscription, node = run
    started, states, events, end = subscription.read_run("pytest/node/py")
    steps = started["steps"]
    assert end["status"] == "finished", end
    assert end["steps"] == steps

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

    # The scenario's probe and section are in every state, and no other slot.
    assert [p["name"] for p in sc["probes"]] == ["gauge"] and [c["name"] for c in sc["sections"]] == ["line"]
    assert sc["density_kg_per_m3"] == 200.0
    assert "probe[0].depth" in names and "section[0].flux" in names
    assert not any(n.startswith(("probe_1_", "section_1_")) for n in names)
    # The margin reaches the gauge once, at a time located between output times: not arrived
    # before it, arrived from then on with that same time.
    arrival = [m["probe[0].arrival_time"] for m in states if m["probe[0].arrived"]]
    assert arrival and len(set(arrival)) == 1
    for m in states:
        assert m["probe[0].arrived"] == (m["time"] >= arrival[0])
        assert (m["probe[0].depth"] > 0) <= m["probe[0].arrived"]
    assert states[-1]["section[0].volume"] > 0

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
    assert node.end_hold() == 0, node.text()
