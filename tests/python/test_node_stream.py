"""A Python subscriber (eclipse-zenoh from PyPI) in its own process receives every step that
avalanche-node publishes and checks every message against the node's JSON Schema
(node/messages.schema.json, generated from its wire types): once with the node as a peer of the
subscriber, once with both as clients of a router (a session opened here with mode "router"),
once through the production router zenohd. The reader installed with the package
(avalanche_simsol.stream, the `stream` extra) reads a CBOR run exactly as the JSON one.
node_support.py says where the binaries come from.
"""

import contextlib
import importlib.metadata
import json
import subprocess
import sys

import jsonschema
import pytest

import avalanche_simsol
from avalanche_simsol.stream import Reader, ReaderError, decode
from node_support import (  # noqa: F401
    ROOT, Node, Subscription, Zenohd, client_of, free_port, node_bin, peer_of, scenario, session,
)

ENVELOPE = ["schema_version", "scenario", "seq"]
SCHEMA_VERSION = 4
SCHEMA = json.loads((ROOT / "node" / "messages.schema.json").read_text())


# One probe ahead of the release on the centre line and one section through it.
STATIONS = '[[probe]]\nname = "gauge"\nx = 3.0\ny = 0.0\n[[section]]\nname = "line"\nx = 3.0\n'


def query_one(session, key):
    replies = list(session.get(key))
    assert len(replies) == 1, f"one reply to {key}"
    ok = replies[0].ok
    assert ok is not None, f"{key}: error reply"
    assert str(ok.encoding) == "application/json"
    return json.loads(ok.payload.to_bytes())


def validator(definition=None):
    """A validator of the node's schema: of any message, or of one of its $defs."""
    schema = SCHEMA if definition is None else {"$ref": f"#/$defs/{definition}", "$defs": SCHEMA["$defs"]}
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    return jsonschema.Draft202012Validator(schema)


def assert_valid(message, definition):
    """The message is valid as `definition` and as a message of the node (exactly one kind)."""
    validator(definition).validate(message)
    validator().validate(message)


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

    # Every message is valid by the node's schema; a state is the envelope, then the outputs the
    # scenario reply lists, in its order.
    sc = query_one(sub_session, "pytest/node/py/scenario")
    assert sc["schema_version"] == SCHEMA_VERSION and sc["scenario"] == "py" and sc["steps"] == steps
    assert_valid(sc, "ScenarioMessage")
    for m in [started, *events, end]:
        assert_valid(m, "StatusMessage")
    assert started["version"] == avalanche_simsol.__version__, "one version: the node's and the package's"
    names = [o["name"] for o in sc["outputs"]]
    state_validator = validator("StateMessage")
    for m in states:
        assert list(m) == ENVELOPE + names
        state_validator.validate(m)
        assert m["scenario"] == "py"

    # The scenario's probe and section are in every state, and no other slot.
    assert [p["name"] for p in sc["probes"]] == ["gauge"] and [c["name"] for c in sc["sections"]] == ["line"]
    assert sc["density_kg_per_m3"] == 200.0
    assert "probe_0_depth" in names and "section_0_flux" in names
    assert not any(n.startswith(("probe_1_", "section_1_")) for n in names)
    # The margin reaches the gauge once, at a time located between output times: not arrived
    # before it, arrived from then on with that same time.
    arrival = [m["probe_0_arrival_time"] for m in states if m["probe_0_arrived"]]
    assert arrival and len(set(arrival)) == 1
    for m in states:
        assert m["probe_0_arrived"] == (m["time"] >= arrival[0])
        assert (m["probe_0_depth"] > 0) <= m["probe_0_arrived"]
    assert states[-1]["section_0_volume"] > 0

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


def test_the_schema_refuses_what_the_node_does_not_write():
    state = {"schema_version": SCHEMA_VERSION, "scenario": "a", "seq": 0}
    names = SCHEMA["$defs"]["StateMessage"]["required"]
    assert "x_c" in names and "mode" in names and not any(n.startswith("probe_") for n in names)
    errors = lambda m, d: list(validator(d).iter_errors(m))  # noqa: E731
    assert errors(state, "StateMessage"), "the outputs are required"
    started = {"schema_version": SCHEMA_VERSION, "scenario": "a", "status": "started", "version": "0.1.0",
               "steps": 3, "t_end_s": 1.0, "output_dt_s": 0.5, "pace": 0.0, "history": 10}
    assert not errors(started, "StatusMessage")
    for bad in [dict(started, status="begun"), dict(started, schema_version=3), {k: v for k, v in started.items() if k != "version"}]:
        assert errors(bad, "StatusMessage"), bad
    event = {"schema_version": SCHEMA_VERSION, "scenario": "a", "status": "event", "event": "x_switch",
             "from": "extend", "to": "contract", "time": 1.0, "t": 0.5, "text": "t = 0.5"}
    assert not errors(event, "StatusMessage")
    assert errors(dict(event, event="explosion"), "StatusMessage") and errors(dict(event, to="rest"), "StatusMessage")


def test_the_reader_reads_a_cbor_run_exactly_as_the_json_one(node_bin, tmp_path):
    """The same scenario run twice, --encoding json and cbor, read by the package's reader: equal
    states, and the CBOR statuses and scenario reply valid by the schema."""
    path = scenario(tmp_path, 5.0, 0.01, extra=STATIONS)
    port = free_port()
    runs = {}
    with session("router", listen=port), session("client", connect=port) as s:
        for encoding in ("json", "cbor"):
            id = f"enc_{encoding}"
            statuses = Subscription(s, f"pytest/enc/{id}/status")
            with Reader(s, "pytest/enc", id) as reader:
                args = [path, *client_of(port), "--prefix", "pytest/enc", "--id", id, "--encoding", encoding, "--hold"]
                with Node(node_bin, args) as node:
                    states = list(reader)
                    replies = list(s.get(f"pytest/enc/{id}/scenario"))
                    assert len(replies) == 1 and str(replies[0].ok.encoding) == f"application/{encoding}"
                    sc = decode(replies[0].ok.payload.to_bytes(), replies[0].ok.encoding)
                    assert_valid(sc, "ScenarioMessage")
                    assert_valid(reader.final_status, "StatusMessage")
                    _, started_encoding, started = statuses.samples.get(timeout=10)
                    assert node.end_hold() == 0, node.text()
            started = decode(started, started_encoding)
            assert started["status"] == "started", started
            assert_valid(started, "StatusMessage")
            assert started["version"] == avalanche_simsol.__version__
            runs[encoding] = (states, sc)
    (js, jsc), (cs, csc) = runs["json"], runs["cbor"]
    assert len(js) == len(cs) == 501
    for j, c in zip(js, cs):
        assert c == dict(j, scenario="enc_cbor"), f"state {j['seq']}"
        assert list(c) == list(j)
        validator("StateMessage").validate(c)
    assert csc == dict(jsc, scenario="enc_cbor")


def test_decode_refuses_what_the_node_does_not_write():
    assert decode(b'{"a": 1}', "application/json") == {"a": 1}
    assert decode(bytes.fromhex("a1616101"), "application/cbor") == {"a": 1}
    with pytest.raises(ReaderError, match="application/json or application/cbor"):
        decode(b"x", "text/plain")
    with pytest.raises(ReaderError, match="application/cbor payload that does not decode"):
        decode(b"\xff\x00", "application/cbor")
    with pytest.raises(ReaderError, match="application/json payload that does not decode"):
        decode(b"{", "application/json")


def test_the_reader_is_installed_with_the_package_and_its_extra_names_what_it_needs():
    import avalanche_simsol.stream as stream

    # Installed with the package (no path to the repository needed), and the only reader.
    assert not (ROOT / "node" / "python" / "avalanche_subscriber.py").exists()
    assert "site-packages" in stream.__file__ or "dist-packages" in stream.__file__, stream.__file__
    meta = importlib.metadata.metadata("avalanche-simsol")
    assert "stream" in meta.get_all("Provides-Extra")
    needs = [r for r in meta.get_all("Requires-Dist") if r.replace('"', "'").endswith("extra == 'stream'")]
    assert any(r.startswith("eclipse-zenoh") for r in needs) and any(r.startswith("cbor2") for r in needs), needs
    # Without the extra: an ImportError that says how to install it.
    for missing in ("zenoh", "cbor2"):
        code = f"import sys; sys.modules[{missing!r}] = None; import avalanche_simsol.stream"
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        assert r.returncode != 0
        assert f"avalanche_simsol.stream needs eclipse-zenoh and cbor2 ({missing} is missing)" in r.stderr, r.stderr
        assert "pip install 'avalanche-simsol[stream]'" in r.stderr
