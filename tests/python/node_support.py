"""What the node's Python tests share: the node binary, free ports, loopback sessions, the node's
flags for them, scenarios, the production router zenohd, a node process whose stderr lines can be
waited for, and a subscriber that reads a run up to its final status.

The node binary is $AVALANCHE_NODE_BIN, by default target/debug/avalanche-node (built by
`cargo test --workspace`; built here with `cargo build -p avalanche-node` when missing). zenohd is
$ZENOHD (installed by scripts/test.sh). Everything runs on 127.0.0.1 with multicast scouting off.
"""

import json
import os
import queue
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import zenoh

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_BIN = ROOT / "target" / "debug" / "avalanche-node"
HANG_GUARD = 120.0  # seconds: a broken node fails the test instead of hanging it


@pytest.fixture(scope="module")
def node_bin():
    given = os.environ.get("AVALANCHE_NODE_BIN")
    if given:
        path = Path(given)
        assert path.is_file(), f"AVALANCHE_NODE_BIN={given} does not exist"
        return path
    if not DEFAULT_BIN.is_file():
        subprocess.run(["cargo", "build", "-p", "avalanche-node"], cwd=ROOT, check=True)
    return DEFAULT_BIN


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def endpoint(port):
    return f"tcp/127.0.0.1:{port}"


def session(mode, listen=None, connect=None):
    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(mode))
    conf.insert_json5("listen/endpoints", json.dumps([endpoint(listen)] if listen else []))
    if connect:
        conf.insert_json5("connect/endpoints", json.dumps([endpoint(connect)]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(conf)


def client_of(port):
    """The node's flags as a client of the router on `port`."""
    return ["--mode", "client", "--connect", endpoint(port), "--no-multicast"]


def peer_of(port, listen):
    """The node's flags as a peer connected to `port` and listening on `listen`."""
    return ["--mode", "peer", "--connect", endpoint(port), "--listen", endpoint(listen), "--no-multicast"]


def scenario(tmp_path, t_end, output_dt, name="py_stream", extra=""):
    """Fig. 4's avalanche (dimensionless), with the given end time and output step; `extra` is
    appended to the file (probe and section tables)."""
    p = tmp_path / f"{name}.toml"
    p.write_text(
        "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\n"
        f"delta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = {t_end}\noutput_dt = {output_dt}\n"
        + extra
    )
    return p


def stop(proc):
    """Ends a process this test started (by its handle), if it still runs."""
    if proc.poll() is None:
        proc.kill()
    proc.wait(timeout=HANG_GUARD)


class Zenohd:
    """The production router, zenohd from crates.io ($ZENOHD, installed by scripts/test.sh), on a
    free loopback port with multicast scouting off and otherwise its default configuration; a
    context manager that ends it."""

    def __init__(self):
        self.port = free_port()
        self.start()

    def start(self):
        """Starts zenohd on its port; returns once it accepts connections."""
        exe = os.environ.get("ZENOHD")
        if not exe:
            pytest.skip("ZENOHD is not set (scripts/test.sh installs zenohd and sets it)")
        self.proc = subprocess.Popen(
            [exe, "--listen", endpoint(self.port), "--no-multicast-scouting"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        for _ in range(int(HANG_GUARD * 10)):
            if self.proc.poll() is not None:
                pytest.fail(f"zenohd exited with status {self.proc.returncode}")
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.1).close()
                return
            except OSError:
                time.sleep(0.1)
        self.proc.kill()
        pytest.fail("zenohd did not listen before the hang guard")

    def kill(self):
        """SIGKILL: the router has no chance to say goodbye."""
        self.proc.kill()
        self.proc.wait(timeout=HANG_GUARD)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        stop(self.proc)


class Node:
    """The node as a child process; its stderr lines are echoed and kept for wait_stderr. A context
    manager that ends it if it still runs."""

    def __init__(self, node_bin, args):
        self.proc = subprocess.Popen(
            [str(node_bin), *map(str, args)], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
        )
        self.lines = queue.Queue()
        self.stderr = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stderr:
            sys.stderr.write(f"[node] {line}")
            self.stderr.append(line)
            self.lines.put(line)

    def wait_stderr(self, needle):
        deadline = time.monotonic() + HANG_GUARD
        while True:
            try:
                line = self.lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                pytest.fail(f"no stderr line with {needle!r} before the hang guard")
            if needle in line:
                return line

    def wait(self):
        return self.proc.wait(timeout=HANG_GUARD)

    def end_hold(self):
        """Ends a node that holds after its run (SIGTERM) once the test has what it needs from
        it (a node that exits at once can lose the tail of its queue to a subscriber still reading
        a backlog); returns the exit status."""
        self.wait_stderr("holding")
        self.proc.send_signal(signal.SIGTERM)
        return self.wait()

    def text(self):
        return "".join(self.stderr)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        stop(self.proc)


class Subscription:
    """A subscriber of `key_expr` on `session` whose samples wait in a queue."""

    def __init__(self, session, key_expr):
        self.samples = queue.Queue()
        self.subscriber = session.declare_subscriber(
            key_expr, lambda s: self.samples.put((str(s.key_expr), str(s.encoding), s.payload.to_bytes()))
        )

    def next(self):
        """The next sample as (key, message); the node's payloads here are JSON."""
        try:
            key, encoding, payload = self.samples.get(timeout=HANG_GUARD)
        except queue.Empty:
            pytest.fail("no message from the node before the hang guard")
        assert encoding == "application/json", f"{key}: {encoding}"
        return key, json.loads(payload)

    def read_run(self, base):
        """Reads the run of the node that publishes under `base` (`<prefix>/<id>`): its `started`
        status first, then its states and events up to its final status (finished, stopped or
        failed). Returns (started, states, events, final)."""
        key, started = self.next()
        first = (key, started.get("status"))
        assert first == (f"{base}/status", "started"), f"the started status first: {key} {started}"
        states, events = [], []
        while True:
            key, msg = self.next()
            if key == f"{base}/state":
                states.append(msg)
                continue
            assert key == f"{base}/status", f"{key}: {msg}"
            if msg["status"] == "event":
                events.append(msg)
            elif msg["status"] in ("finished", "stopped", "failed"):
                return started, states, events, msg
            else:
                pytest.fail(f"unexpected status: {msg}")
