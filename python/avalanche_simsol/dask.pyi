"""Type stubs of avalanche_simsol.dask."""

from collections.abc import Mapping
from typing import Any

import numpy.typing as npt

from . import Batch, Scenario

__all__: list[str]

def simulate_many(
    base: Scenario,
    params: Mapping[str, npt.ArrayLike],
    *,
    outputs: list[str] | str,
    client: Any,
    chunk: int | None = None,
    dimensionless: bool = False,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    time_limit: float | None = 10.0,
    progress: bool = False,
) -> Batch: ...
