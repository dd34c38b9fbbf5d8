"""Nothing lost without saying so, through the production router zenohd ($ZENOHD) with its default
configuration: a slow reader gets every state; a router killed mid-run is reported by the node
(stderr, a reconnected status, exit status 3) and the reader still gets every state, the gap
filled from the node's history; a subscriber declared before the node sees step 0, start after
start. The reader is the one the package ships, avalanche_simsol.stream.
"""

import contextlib
import time

from node_support import (  # noqa: F401
    Node, Subscription, Zenohd, client_of, free_port, node_bin, peer_of, scenario, session,
)
from avalanche_simsol.stream import Reader, ReaderError

import pytest


@contextlib.contextmanager
def reading_through_zenohd(node_bin, path, prefix, id, *flags):
    """zenohd; a Reader of node `<prefix>/<id>` on a client session of it; then that node, another
    client, running `path` with `flags`. Yields (zenohd, reader, node)."""
    with (
        Zenohd() as zenohd,
        session("client", connect=zenohd.port) as s,
        Reader(s, prefix, id) as reader,
        Node(node_bin, [path, *client_of(zenohd.port), "--prefix", prefix, "--id", id, *flags]) as node,
    ):
        yield zenohd, reader, node


def test_a_reader_taking_10_ms_per_state_through_zenohd_gets_all_6001_states_in_order(node_bin, tmp_path):
    with reading_through_zenohd(node_bin, scenario(tmp_path, 60.0, 0.01), "pytest/slow", "s") as (_, reader, node):
        seqs = []
        for state in reader:
            assert state["scenario"] == "s"
            seqs.append(state["seq"])
            time.sleep(0.01)
        assert seqs == list(range(6001))
        assert reader.final_status["status"] == "finished" and reader.final_status["steps"] == 6001
        assert node.wait() == 0, node.text()


def test_a_router_killed_mid_run_is_reported_and_the_reader_still_gets_every_state(node_bin, tmp_path):
    # 2001 states over 40 × 0.319 s / 4 ≈ 3.2 s, published in real time × 4.
    path, flags = scenario(tmp_path, 40.0, 0.02), ["--pace", "4", "--hold"]
    with reading_through_zenohd(node_bin, path, "pytest/killed", "k", *flags) as (zenohd, reader, node):
        seqs = [next(reader)["seq"] for _ in range(100)]
        zenohd.kill()
        node.wait_stderr("lost the connection to router")
        zenohd.start()
        node.wait_stderr("connected to router")
        seqs += [state["seq"] for state in reader]
        assert seqs == list(range(2001)), "every state, in order, once"
        assert reader.recovered > 0, "the gap came from the history"
        end = reader.final_status
        assert end["status"] == "finished" and end["steps"] == 2001
        assert [loss["whatami"] for loss in end["link_losses"]] == ["router"], end
        node.wait_stderr("but 1 connection(s) closed during the run")
        assert node.end_hold() == 3, "exit status 3: finished with a lost connection"


def test_a_reader_of_a_node_that_never_comes_fails_naming_the_first_missing_state():
    # No router, no node: the session is a lone peer; the reader gives up after its patience.
    with session("peer") as s, Reader(s, "pytest/never", "n", idle=0.1, patience=0.5) as reader:
        with pytest.raises(ReaderError, match=r"state 0 of pytest/never/n cannot be had: .* unreachable"):
            next(reader)


def test_a_subscriber_declared_before_the_node_sees_step_0_in_each_of_50_starts_through_zenohd(node_bin, tmp_path):
    # The subscriber is a peer behind the router: the node, a peer too, learns of it from the
    # router and connects to it directly; the node's first states would reach no one before that
    # connection and its declarations are in (the start-up race).
    path = scenario(tmp_path, 1.0, 0.001)
    with Zenohd() as zenohd, session("peer", listen=free_port(), connect=zenohd.port) as s:
        messages = Subscription(s, "pytest/startup/**")
        for i in range(50):
            link = peer_of(zenohd.port, free_port())
            with Node(node_bin, [path, *link, "--prefix", "pytest/startup", "--id", f"s{i}", "--hold"]) as node:
                _, states, _, end = messages.read_run(f"pytest/startup/s{i}")
                got = [m["seq"] for m in states]
                assert got == list(range(1001)), f"start {i}: {len(got)} states, first {got[:1]}"
                assert end["status"] == "finished", f"start {i}: {end}"
                assert node.end_hold() == 0, node.text()
