"""Type stubs of avalanche_simsol (the runtime module has the docstrings). The keyword names of
Scenario.dimensionless and Scenario.physical are the core's parameter table's keys
(tests/python/test_python_api.py checks them against it)."""

import os
from collections.abc import Iterator, Mapping
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

__version__: str
__all__: list[str]

class InternalError(RuntimeError): ...
class SimulationError(RuntimeError): ...
class MemberFailureWarning(UserWarning): ...

def parameters(form: str) -> list[dict[str, Any]]: ...
def columns(dimensionless: bool = False) -> dict[str, dict[str, str]]: ...

class Scenario:
    def __init__(self) -> None: ...
    @staticmethod
    def from_toml(path: str | os.PathLike[str]) -> Scenario: ...
    @classmethod
    def dimensionless(
        cls,
        *,
        phi_deg: float,
        zeta_deg: float,
        delta_front_deg: float,
        delta_rear_deg: float,
        eps_x: float,
        eps_xy: float,
        xi: float | str,
        t_end: float,
        output_dt: float,
        gravity_m_per_s2: float = ...,
        method: str = ...,
        rtol: float = ...,
        atol: float = ...,
        max_steps: int = ...,
        u0: float = ...,
        length_scale_m: float = ...,
        rk4_step: float = ...,
        model: str = ...,
        density_kg_per_m3: float = ...,
    ) -> Scenario: ...
    @classmethod
    def physical(
        cls,
        *,
        semi_length_m: float,
        semi_width_m: float,
        height_m: float,
        internal_deg: float,
        angle_deg: float,
        bed_front_deg: float,
        bed_rear_deg: float,
        t_end_s: float,
        output_dt_s: float,
        gravity_m_per_s2: float = ...,
        initial_speed_m_per_s: float = ...,
        method: str = ...,
        rtol: float = ...,
        atol: float = ...,
        max_steps: int = ...,
        voellmy_xi_m_per_s2: float | str = ...,
        rk4_step: float | None = ...,
        model: str = ...,
        density_kg_per_m3: float = ...,
    ) -> Scenario: ...

    def replace(self, **values: float | str) -> Scenario: ...
    @property
    def form(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str | None: ...
    @property
    def values(self) -> dict[str, Any]: ...
    @property
    def time_scale(self) -> float: ...
    def keys(self) -> list[str]: ...
    def __getitem__(self, key: str) -> Any: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class Event(NamedTuple):
    time: float
    kind: str
    detail: str

class Solution(Mapping[str, np.ndarray]):
    scenario: Scenario
    dimensionless: bool
    events: list[Event]
    warnings: list[str]
    @property
    def columns(self) -> list[str]: ...
    @property
    def units(self) -> dict[str, str]: ...
    def __getitem__(self, name: str) -> np.ndarray: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    def field(self, x: npt.ArrayLike, y: npt.ArrayLike, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...
    def probes(self, x: npt.ArrayLike, y: npt.ArrayLike) -> dict[str, np.ndarray]: ...
    def to_pandas(self) -> Any: ...

def simulate(
    scenario: Scenario,
    *,
    dimensionless: bool = False,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    t: npt.ArrayLike | None = None,
    time_limit: float | None = None,
) -> Solution: ...

class Batch(Mapping[str, np.ndarray]):
    outputs: list[str]
    ok: np.ndarray
    errors: dict[int, str]
    @property
    def status(self) -> np.ndarray: ...
    @property
    def members(self) -> int: ...
    def __getitem__(self, name: str) -> np.ndarray: ...
    def __iter__(self) -> Iterator[str]: ...
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any: ...

def simulate_many(
    base: Scenario,
    params: Mapping[str, npt.ArrayLike],
    *,
    outputs: list[str] | str,
    dimensionless: bool = False,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    time_limit: float | None = 10.0,
    progress: bool = False,
) -> Batch: ...
