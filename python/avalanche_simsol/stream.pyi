"""Type stubs of avalanche_simsol.stream (the reader of an avalanche-node run)."""

from collections.abc import Iterator
from typing import Any

import zenoh

__all__: list[str]

class ReaderError(Exception): ...

def decode(payload: bytes, encoding: str | zenoh.Encoding) -> dict[str, Any]: ...

class Reader(Iterator[dict[str, Any]]):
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
    ) -> None: ...
    @property
    def final_status(self) -> dict[str, Any] | None: ...
    @property
    def recovered(self) -> int: ...
    def close(self) -> None: ...
    def __enter__(self) -> Reader: ...
    def __exit__(self, *exc: object) -> None: ...
    def __iter__(self) -> Reader: ...
    def __next__(self) -> dict[str, Any]: ...
