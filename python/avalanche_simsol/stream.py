"""Reads an avalanche-node run: every state, in order of ``seq``, exactly once, whatever the
network lost on the way. The same algorithm as the Rust reader ``avalanche_node::subscriber``;
node/README.md ("Recovering what was missed") describes the protocol.

Install with the ``stream`` extra, which brings eclipse-zenoh and cbor2::

    pip install 'avalanche-simsol[stream]'

    import zenoh
    from avalanche_simsol.stream import Reader

    with zenoh.open(config) as session, Reader(session, "avalanche", "fig04") as reader:
        for state in reader:              # dicts: the state messages, seq 0, 1, 2, ...
            ...
        print(reader.final_status)        # the node's finished / stopped / failed status

The reader subscribes to the node's state and status keys and to its liveliness tokens. A thread
of its own handles what arrives, at the pace of the network rather than of the consumer, and
queries the node's history (``<prefix>/<id>/history/*?seq=A..B``, in chunks) as soon as it knows
or suspects that states went missing: a state arrives beyond the first one not received yet; a
final status says how many states the run published; a ``reconnected`` status says how many were
published while a connection was down; the node's liveliness token comes back, or nothing arrived
for ``idle`` seconds while the node is reachable (then it asks the status queryable how the run
stands, and the history for every state not received yet). States received twice are delivered
once; states are kept until the consumer reads them. A state that cannot be had (beyond the
node's ``--history``, or the node gone: it holds ``--hold`` seconds after the run) raises
ReaderError, after every state before it; a gap is never silent.

Both of the node's encodings are read, each message by its Zenoh encoding: JSON
(``application/json``, ``--encoding json``, the default) and CBOR (``application/cbor``,
``--encoding cbor``). ``decode(payload, encoding)`` is the decoder, for a subscriber of its own.
"""

from __future__ import annotations

import json
import queue
import threading
import time
from collections.abc import Iterator
from typing import Any

try:
    import cbor2
    import zenoh
except ImportError as e:  # pragma: no cover -- the message is the point
    raise ImportError(
        f"avalanche_simsol.stream needs eclipse-zenoh and cbor2 ({e.name} is missing): "
        "pip install 'avalanche-simsol[stream]'"
    ) from e

__all__ = ["Reader", "ReaderError", "decode"]


class ReaderError(Exception):
    """A state of the run cannot be had, or a message of the node cannot be read."""


def decode(payload: bytes, encoding: str | zenoh.Encoding) -> dict[str, Any]:
    """A message of the node as a dict: ``payload`` (bytes) decoded by its Zenoh ``encoding``
    (``application/json`` or ``application/cbor``); ReaderError for anything else."""
    encoding = str(encoding)
    try:
        if encoding == "application/json":
            return json.loads(payload)
        if encoding == "application/cbor":
            return cbor2.loads(payload)
    except (ValueError, cbor2.CBORDecodeError) as e:
        raise ReaderError(f"a {encoding} payload that does not decode: {e}") from e
    raise ReaderError(
        f"a payload of encoding {encoding!r}: the node writes application/json or application/cbor "
        "(is this key published by avalanche-node?)"
    )


def _seq(message):
    seq = message.get("seq")
    if not isinstance(seq, int):
        raise ReaderError(f"a state message without a seq: {message}")
    return seq


class Reader(Iterator[dict[str, Any]]):
    """Reads the run of node ``<prefix>/<id>`` on ``session``; iterate over it for the states.

    chunk: states per history query; query_timeout: seconds per query (a query sent while a
    connection is being re-established can go unanswered: the reader waits this long before it goes
    on, and asks again later); idle: seconds without
    anything received before asking the node how the run stands; patience: seconds the node may
    be unreachable (no liveliness token) before the reader gives up.
    """

    def __init__(
        self,
        session: zenoh.Session,
        prefix: str,
        id: str,
        *,
        chunk: int = 1000,
        query_timeout: float = 2.0,
        idle: float = 1.0,
        patience: float = 60.0,
    ) -> None:
        for name, value in (("prefix", prefix), ("id", id)):
            if not value or any(c in value for c in "*$?#"):
                raise ValueError(f"{name} {value!r}: give a key expression without wildcards")
        if "/" in id:
            raise ValueError(f"id {id!r}: one key-expression chunk, no '/'")
        self._session = session
        self._base = f"{prefix}/{id}"
        self._chunk, self._query_timeout, self._idle, self._patience = chunk, query_timeout, idle, patience
        self._events = queue.SimpleQueue()
        self._changed = threading.Condition()
        # Shared with the thread, under self._changed:
        self._pending = {}  # states received and not delivered yet, by seq
        self._received = 0  # every state below this one was received (delivered or pending)
        self._end = None  # (final status message, number of states of the run)
        self._error = None  # why state self._received cannot be had
        self._recovered = 0
        self._quit = False
        # The thread's own:
        self._alive = set()
        self._unreachable_since = time.monotonic()
        self._refusals = []
        self._gap_fetched = None  # (first missing seq, when): one query per gap and idle period
        self._next = 0  # the consumer's
        put = self._events.put
        self._subscribers = [
            session.declare_subscriber(
                f"{self._base}/state", lambda s: put(("state", s.payload.to_bytes(), str(s.encoding)))
            ),
            session.declare_subscriber(
                f"{self._base}/status", lambda s: put(("status", s.payload.to_bytes(), str(s.encoding)))
            ),
            session.liveliness().declare_subscriber(
                f"{self._base}/alive/*",
                lambda s: put(("alive", s.kind == zenoh.SampleKind.PUT, str(s.key_expr))),
                history=True,
            ),
        ]
        self._thread = threading.Thread(target=self._work, name="reader", daemon=True)
        self._thread.start()

    @property
    def final_status(self) -> dict[str, Any] | None:
        """The final status message (finished, stopped or failed), once received; else None."""
        with self._changed:
            return self._end[0] if self._end else None

    @property
    def recovered(self) -> int:
        """How many states came from the history rather than live."""
        with self._changed:
            return self._recovered

    def close(self) -> None:
        with self._changed:
            self._quit = True
        for s in self._subscribers:
            s.undeclare()
        self._subscribers = []

    def __enter__(self) -> Reader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __iter__(self) -> Reader:
        return self

    def __next__(self) -> dict[str, Any]:
        with self._changed:
            while True:
                message = self._pending.pop(self._next, None)
                if message is not None:
                    self._next += 1
                    return message
                if self._end is not None and self._next >= self._end[1]:
                    raise StopIteration
                if self._error is not None:
                    raise ReaderError(self._error)
                self._changed.wait()

    # The thread.

    def _work(self):
        try:
            self._run()
        except Exception as e:  # noqa: BLE001 -- handed to the consumer, who raises it
            with self._changed:
                self._error = self._error or str(e)
                self._changed.notify_all()

    def _run(self):
        while True:
            with self._changed:
                if self._quit:
                    return
                end = self._end[1] if self._end else None
            if end is not None:
                if self._first_missing() < end:
                    self._fetch(self._first_missing(), end)
                if self._first_missing() < end:
                    raise self._unavailable(f"the run published {end} states")
                return
            try:
                event = self._events.get(timeout=self._idle)
            except queue.Empty:
                since = self._unreachable_since
                if since is None:
                    self._catch_up()
                elif time.monotonic() - since >= self._patience:
                    raise self._unavailable(
                        f"the node {self._base} has been unreachable for {time.monotonic() - since:.0f} s "
                        "(no liveliness token)"
                    ) from None
                # Unreachable: its token coming back brings a catch-up; until then a query would only wait.
                continue
            self._handle(event)

    def _first_missing(self):
        with self._changed:
            return self._received

    def _unavailable(self, why):
        said = f"; the node said: {'; '.join(self._refusals)}" if self._refusals else ""
        return ReaderError(f"state {self._first_missing()} of {self._base} cannot be had: {why}{said}")

    def _keep(self, seq, message):
        """Keeps a state for the consumer; True if it was new."""
        with self._changed:
            if seq < self._received or seq in self._pending:
                return False
            self._pending[seq] = message
            while self._received in self._pending:
                self._received += 1
            self._changed.notify_all()
            return True

    def _handle(self, event):
        kind = event[0]
        if kind == "state":
            message = decode(event[1], event[2])
            seq = _seq(message)
            first_missing = self._first_missing()
            g = self._gap_fetched
            again = g is None or g[0] != first_missing or time.monotonic() - g[1] >= self._idle
            if self._keep(seq, message) and seq > first_missing and again:
                self._gap_fetched = (first_missing, time.monotonic())
                self._fetch(first_missing, seq)
        elif kind == "status":
            self._status(decode(event[1], event[2]))
        elif event[1]:
            self._alive.add(event[2])
            self._unreachable_since = None
            self._catch_up()
        else:
            self._alive.discard(event[2])
            if not self._alive and self._unreachable_since is None:
                self._unreachable_since = time.monotonic()

    def _status(self, m):
        status = m.get("status")
        if status in ("finished", "stopped", "failed"):
            if not isinstance(m.get("steps"), int):
                raise ReaderError(f"a final status without steps: {m}")
            with self._changed:
                self._end = (m, m["steps"])
                self._changed.notify_all()
        elif status == "reconnected" and isinstance(m.get("published"), int):
            self._fetch(self._first_missing(), m["published"])

    def _catch_up(self):
        """Asks how the run stands (the status queryable) and for every state not received yet."""
        for reply in self._session.get(f"{self._base}/status", timeout=self._query_timeout):
            if reply.ok is not None:
                self._status(decode(reply.ok.payload.to_bytes(), str(reply.ok.encoding)))
        with self._changed:
            end = self._end[1] if self._end else None
        self._fetch(self._first_missing(), end)

    def _fetch(self, start, stop):
        """Queries the history for the states start <= seq < stop (stop None: up to the last one
        published), in chunks, keeping those not had yet."""
        a = start
        while stop is None or a < stop:
            b = a + self._chunk if stop is None else min(stop, a + self._chunk)
            got = self._query(a, b)
            if stop is None and got < b - a:
                break
            a = b

    def _query(self, a, b):
        got = 0
        replies = self._session.get(
            f"{self._base}/history/*?seq={a}..{b}",
            consolidation=zenoh.ConsolidationMode.NONE,
            timeout=self._query_timeout,
        )
        for reply in replies:
            if reply.ok is not None:
                message = decode(reply.ok.payload.to_bytes(), str(reply.ok.encoding))
                got += 1
                if self._keep(_seq(message), message):
                    with self._changed:
                        self._recovered += 1
            else:
                text = reply.err.payload.to_string()
                if text not in self._refusals:
                    self._refusals.append(text)
        return got
