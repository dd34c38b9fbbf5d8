"""The similarity solution of a finite granular avalanche on an inclined plane (Coulomb and
Voellmy friction), from Python.

A thin layer over the Rust core of avalanche-simsol: the core validates every value against its
parameter table, runs the model and computes every output from its output table; this package
turns them into Python objects and NumPy arrays.

- :class:`Scenario`: an immutable, validated scenario, from a TOML file
  (:meth:`Scenario.from_toml`) or from keyword values (:meth:`Scenario.dimensionless`,
  :meth:`Scenario.physical`).
- :func:`simulate`: one run, a :class:`Solution` with the CSV's columns as arrays.
- :func:`simulate_many`: one run per member of an ensemble on all cores, the outputs at each
  member's end time and each member's status (:class:`Batch`).
- :mod:`avalanche_simsol.dask`: the same ensemble over a ``dask.distributed`` cluster.

Errors: a value out of its range is a ``ValueError`` with the core's message (key, value, allowed
range); a key the scenario's form does not have, or a value of the wrong type, a ``TypeError``; a
missing scenario file a ``FileNotFoundError``; a run that used up its step or time limit a
:class:`SimulationError`; a bug in the core an :class:`InternalError` (never a crash).
"""

from __future__ import annotations

import inspect
import math
import os
import sys
import warnings
from collections.abc import Iterator, Mapping
from typing import Any, NamedTuple

import numpy as np

from . import _native
from ._native import InternalError, SimulationError

__version__: str = _native.__version__

__all__ = [
    "Batch",
    "Event",
    "InternalError",
    "MemberFailureWarning",
    "Scenario",
    "SimulationError",
    "Solution",
    "columns",
    "parameters",
    "simulate",
    "simulate_many",
]

_FORMS = ("physical", "dimensionless")
_MODES = np.array(_native.mode_names())
# Column header -> (output name, unit, kind, description), for both kinds of result.
_COLUMNS = {d: {h: (n, u, k, desc) for h, n, u, k, desc in _native.columns(d)} for d in (False, True)}
# Column header -> (position, kind).
_INDEX = {d: {h: (j, c[2]) for j, (h, c) in enumerate(_COLUMNS[d].items())} for d in (False, True)}


class MemberFailureWarning(UserWarning):
    """Some members of a batch failed: their values are missing (NaN) and their status says why."""


def parameters(form: str) -> list[dict[str, Any]]:
    """The parameters of a scenario form (``"physical"`` or ``"dimensionless"``), from the core's
    parameter table, in its order: dicts with ``key``, ``section``, ``kind`` (``"real"``,
    ``"count"`` or ``"choice"``), ``unit``, ``min``, ``max``, ``default`` (``None``: none of its
    own), ``required`` (no default, and no other parameter stands in: the description says which
    does), ``choices``, ``allowed`` (the accepted values in words) and ``description``."""
    return _native.parameters(form)


def columns(dimensionless: bool = False) -> dict[str, dict[str, str]]:
    """The columns of a :class:`Solution` (and the outputs :func:`simulate_many` can return), from
    the core's output table: header -> ``{"output", "unit", "kind", "description"}``. Physical
    (``dimensionless=False``): the CLI's CSV headers with units (``time_s``, ``x_c_m``, ...,
    ``mode``, ``valid``, ``events``); dimensionless: ``t, x_c, u_c, g, g_dot, f, f_dot, mode``."""
    return {
        h: {"output": n, "unit": u, "kind": k, "description": d} for h, (n, u, k, d) in _COLUMNS[bool(dimensionless)].items()
    }


def _show(value: Any) -> str:
    if isinstance(value, float) and math.isinf(value):
        return "float('inf')"
    return repr(value)


class Scenario:
    """An immutable, validated scenario: the values of one form of the core's parameter table.

    Make one with :meth:`from_toml`, :meth:`dimensionless` or :meth:`physical`; change one with
    :meth:`replace` (a new scenario, validated again). ``scenario[key]`` is a value as given or its
    default; :attr:`values` the values given. Scenarios compare equal when their form, values,
    name and description are equal, hash, and pickle (to send them to Dask workers).
    """

    __slots__ = ("_s",)
    _s: _native.Scenario

    def __init__(self) -> None:
        raise TypeError("make a Scenario with Scenario.from_toml(path), Scenario.dimensionless(...) or Scenario.physical(...)")

    @classmethod
    def _wrap(cls, native: _native.Scenario) -> Scenario:
        obj = object.__new__(cls)
        object.__setattr__(obj, "_s", native)
        return obj

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"a Scenario is immutable: use scenario.replace({name}=...) for a changed copy")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("a Scenario is immutable")

    @staticmethod
    def from_toml(path: str | os.PathLike[str]) -> Scenario:
        """Reads a scenario file (TOML, physical or dimensionless form, as the CLI reads it).

        A missing file is a ``FileNotFoundError``; a file that is not a valid scenario a
        ``ValueError`` naming the file, the key, the value and the allowed range. A ``[sweep]``
        table is accepted and not used: run families with :func:`simulate_many`."""
        return Scenario._wrap(_native.Scenario.from_file(os.fspath(path)))

    @classmethod
    def _from_values(cls, form: str, values: dict[str, Any]) -> Scenario:
        return cls._wrap(_native.Scenario.from_values(form, list(values.items())))

    def replace(self, **values: Any) -> Scenario:
        """This scenario with some values changed (keys of its form), validated again."""
        return Scenario._wrap(self._s.replace(list(values.items())))

    @property
    def form(self) -> str:
        """``"physical"`` or ``"dimensionless"``."""
        return self._s.form

    @property
    def name(self) -> str:
        """The scenario's name (a file's ``name``, else its stem; ``"scenario"`` when made from values)."""
        return self._s.name

    @property
    def description(self) -> str | None:
        """A file's ``description``."""
        return self._s.description

    @property
    def values(self) -> dict[str, Any]:
        """The values given (not the defaults), by key, in the table's order; angles in degrees,
        choices by name."""
        return dict(self._s.given())

    @property
    def time_scale(self) -> float:
        """Seconds per dimensionless time unit, T = sqrt(L_x / g)."""
        return self._s.time_scale

    def keys(self) -> list[str]:
        """The keys of this scenario's form, in the table's order."""
        return [p["key"] for p in _native.parameters(self.form)]

    def __getitem__(self, key: str) -> Any:
        return self._s.get(key)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={_show(v)}" for k, v in self._s.given())
        return f"Scenario.{self.form}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._s == other._s

    def __hash__(self) -> int:
        return hash(self._s)

    def __reduce__(self) -> tuple[Any, ...]:
        return (_restore, (self.form, self._s.given(), self.name, self.description))


def _restore(form: str, values: list[tuple[str, Any]], name: str, description: str | None) -> Scenario:
    return Scenario._wrap(_native.Scenario.from_values(form, values, name, description))


def _parameter_doc(p: dict[str, Any]) -> str:
    kind = {"real": "float", "count": "int", "choice": "str"}[p["kind"]]
    if p["required"]:
        default = "required"
    elif p["default"] is None:
        default = "optional"
    else:
        default = f"default {_show(p['default'])}"
    return f"{p['key']} : {kind}, {default}\n    {p['description']}; {p['allowed']}."


def _form_constructor(form: str, summary: str) -> classmethod:
    # Required keys first, then the others, each in the table's order.
    table = sorted(_native.parameters(form), key=lambda p: not p["required"])
    derived = {p["key"] for p in table if not p["required"] and p["default"] is None}

    def make(cls: type[Scenario], **values: Any) -> Scenario:
        # None for a key another parameter stands in for (rk4_step in seconds) is not giving it.
        return cls._from_values(form, {k: v for k, v in values.items() if not (v is None and k in derived)})

    make.__name__ = make.__qualname__ = form
    make.__signature__ = inspect.Signature(  # type: ignore[attr-defined]
        [inspect.Parameter("cls", inspect.Parameter.POSITIONAL_ONLY)]
        + [
            inspect.Parameter(
                p["key"],
                inspect.Parameter.KEYWORD_ONLY,
                default=inspect.Parameter.empty if p["required"] else p["default"],
            )
            for p in table
        ]
    )
    make.__doc__ = (
        f"{summary}\n\nEvery key is the scenario file's key, in the unit it names (angles in degrees); a value is "
        "checked against the core's parameter table: out of range is a ValueError naming the key, the value and "
        "the allowed range, a key of the other form or a value of the wrong type a TypeError.\n\nParameters\n"
        "----------\n" + "\n".join(_parameter_doc(p) for p in table)
    )
    return classmethod(make)


Scenario.dimensionless = _form_constructor(  # type: ignore[method-assign]
    "dimensionless",
    "A scenario in the paper's dimensionless form (the [dimensionless] and [run] tables of a file). "
    'xi=float("inf") (or "inf") is no Voellmy drag; times are in units of sqrt(L_x/g).',
)
Scenario.physical = _form_constructor(  # type: ignore[method-assign]
    "physical",
    "A scenario in SI units (the [pile], [friction], [slope] and [run] tables of a file). "
    "voellmy_xi_m_per_s2 defaults to infinity (no drag); times are in seconds.",
)


class Event(NamedTuple):
    """An event of a run: its time (in the unit of the solution's time column), its kind
    (``start``, ``handover``, ``x_switch``, ``y_switch``, ``deposit``, ``rear_upslope``) and a
    detail (``"extend->stick"`` for a switch, else empty)."""

    time: float
    kind: str
    detail: str


def _column(kind: str, values: np.ndarray) -> np.ndarray:
    """A column as its output's kind: reals as they are, modes by name, booleans, integers."""
    if kind == "mode":
        return _MODES[values.astype(np.intp) - 1]
    if kind == "boolean":
        return values != 0
    if kind == "integer":
        return values.astype(np.int64)
    return values


class Solution(Mapping[str, np.ndarray]):
    """The result of :func:`simulate`: a read-only mapping from column name to a NumPy array,
    one element per output time, named as the CLI's CSV columns (:attr:`columns`, with
    :attr:`units`), each computed from the run's output records when first asked for. Reals are float64, ``mode`` and ``mode_y`` strings, ``moving`` and ``valid``
    booleans, ``events`` integers. :attr:`events` lists the run's events, :attr:`warnings` its
    validity warnings (docs/model.md section 7: reported, never refused)."""

    __slots__ = ("scenario", "dimensionless", "events", "warnings", "_run", "_index", "_cache")

    def __init__(self, scenario: Scenario, dimensionless: bool, run: _native.Run, events: list[Event], warnings: list[str]) -> None:
        self.scenario = scenario
        self.dimensionless = dimensionless
        self.events = events
        self.warnings = warnings
        self._run = run
        self._index = _INDEX[dimensionless]
        self._cache: dict[str, np.ndarray] = {}

    @property
    def columns(self) -> list[str]:
        """The column names, in the CSV's order."""
        return list(self._index)

    @property
    def units(self) -> dict[str, str]:
        """Column name -> unit (SI; ``"1"`` dimensionless, ``""`` for the discrete columns)."""
        return {h: u for h, (_, u, _, _) in _COLUMNS[self.dimensionless].items()}

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._cache:
            if name not in self._index:
                raise KeyError(f"{name!r} is not a column: the columns are {', '.join(self._index)}")
            j, kind = self._index[name]
            column = _column(kind, self._run.column(j))
            column.flags.writeable = False
            self._cache[name] = column
        return self._cache[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)

    def __repr__(self) -> str:
        return f"<Solution of {self.scenario!r}: {self._run.rows} rows, columns {', '.join(self._index)}>"

    def field(self, x: Any, y: Any, t: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The flow at points ``(x, y)`` and times ``t`` (docs/model.md section 10, the core's field):
        ``(h, u, v)`` depth (normal to the bed), down-slope and cross-slope velocity, each 0
        outside the footprint. ``x``, ``y``, ``t`` broadcast as NumPy arrays do; the result has
        their shape. Units are the solution's: ``x`` down-slope from the release centre and ``y``
        across in m, ``t`` in s, ``h`` in m, ``u``, ``v`` in m/s for the physical columns; units of
        ``L_x``, ``L_y``, ``sqrt(L_x/g)``, ``H``, ``sqrt(g L_x)`` and ``L_y/T`` for the
        dimensionless ones. A time outside the run (``[0, last output time]``) or a position that
        is not finite is a ``ValueError``. The field is exact in the similarity model's sense:
        :attr:`warnings` tell where the model's assumptions break (docs/model.md section 7)."""
        xs, ys, ts = np.broadcast_arrays(_reals("x", x), _reals("y", y), _reals("t", t))
        flat = [np.ascontiguousarray(a).ravel() for a in (xs, ys, ts)]
        return tuple(a.reshape(xs.shape) for a in self._run.field(*flat))  # type: ignore[return-value]

    def probes(self, x: Any, y: Any) -> dict[str, np.ndarray]:
        """What happens at points ``(x, y)`` over the whole run (the core's point histories,
        located on the dense output, not on the output grid): ``arrival`` and ``passage_end``
        times, ``passages``, ``covered_at_end``, ``peak_depth``, ``peak_speed``, ``peak_pressure``
        (``rho |u|^2`` with the scenario's ``density_kg_per_m3``, 200 kg/m^3 by default) and the
        times of the depth and speed peaks. Each an array of the broadcast shape of ``x`` and ``y``;
        NaN where there is none (a point never reached). Units as for :meth:`field`."""
        xs, ys = np.broadcast_arrays(_reals("x", x), _reals("y", y))
        flat = [np.ascontiguousarray(a).ravel() for a in (xs, ys)]
        out = {}
        for name, column in self._run.probes(*flat):
            column = column.reshape(xs.shape)
            out[name] = column.astype(np.int64) if name == "passages" else column != 0 if name == "covered_at_end" else column
        return out

    def to_pandas(self) -> Any:
        """The columns as a ``pandas.DataFrame`` (needs pandas)."""
        pd = _import("pandas", "to_pandas()", "pandas")
        return pd.DataFrame({h: self[h] for h in self._index})


def _import(module: str, what: str, extra: str) -> Any:
    try:
        return __import__(module)
    except ImportError as e:
        raise ImportError(f"{what} needs {module}: pip install {module} (or avalanche-simsol[{extra}])") from e


def _check_scenario(scenario: Any) -> Scenario:
    if not isinstance(scenario, Scenario):
        raise TypeError(f"expected a Scenario, not {type(scenario).__name__}: make one with Scenario.from_toml(...)")
    return scenario


def _check_flag(name: str, value: Any) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, not {value!r}")
    return bool(value)


def _run_scenario(scenario: Any, method: str | None, rtol: float | None, atol: float | None) -> Scenario:
    """The scenario with the run options given (None: the scenario's own, whose default is the
    core's table's)."""
    s = _check_scenario(scenario)
    options = {k: v for k, v in (("method", method), ("rtol", rtol), ("atol", atol)) if v is not None}
    return s.replace(**options) if options else s


def _reals(name: str, values: Any) -> np.ndarray:
    array = np.asarray(values)
    if array.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be numbers, not an array of {array.dtype}")
    return np.asarray(array, dtype=np.float64)


def _numbers(name: str, values: Any) -> np.ndarray:
    array = _reals(name, values)
    if array.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, not of shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float64)


def simulate(
    scenario: Scenario,
    *,
    dimensionless: bool = False,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    t: Any = None,
    time_limit: float | None = None,
) -> Solution:
    """Runs a scenario: the CLI's ``run``, with the CSV's columns as NumPy arrays.

    Parameters
    ----------
    scenario : Scenario
        What to run.
    dimensionless : bool, default False
        False: the physical columns (``time_s, x_c_m, u_c_m_per_s, ..., mode, mode_y, moving,
        valid, events``); True: ``t, x_c, u_c, g, g_dot, f, f_dot, mode``.
    method, rtol, atol : optional
        Override the scenario's integration method (``rk4``, ``dopri5``, ``dop853``, ``rodas4``,
        ``auto``) and tolerances. None: the scenario's own, whose defaults are the core's
        (dopri5, rtol 1e-8, atol 1e-10; see ``parameters("physical")``).
    t : array of float, optional
        Output times, non-decreasing, in the unit of the result's time column (seconds for the
        physical columns, units of sqrt(L_x/g) for the dimensionless ones). None: the scenario's
        grid ``k * output_dt`` up to ``t_end``, exactly as the CLI writes it.
    time_limit : float, optional
        Wall-clock seconds the run may take (None: bounded by its ``max_steps`` only).

    Returns
    -------
    Solution
        ``sol["x_c_m"]``, ``sol.columns``, ``sol.units``, ``sol.events``, ``sol.warnings``,
        ``sol.field(x, y, t)``, ``sol.probes(x, y)``, ``sol.to_pandas()``.

    Raises
    ------
    ValueError
        A method or tolerance out of the table's range; times that go backwards or are not finite.
    SimulationError
        The run used up its ``max_steps`` or ``time_limit``, or its integrator failed (rk4 on a stiff
        stop); the message says where and what to change.
    """
    s = _run_scenario(scenario, method, rtol, atol)
    dimensionless = _check_flag("dimensionless", dimensionless)
    times = None if t is None else _numbers("t", np.atleast_1d(np.asarray(t)))
    run, events, warns = _native.simulate(s._s, dimensionless, times, time_limit)
    return Solution(s, dimensionless, run, [Event(*e) for e in events], warns)


class Batch(Mapping[str, np.ndarray]):
    """The result of :func:`simulate_many`: a mapping from each requested output to an array with
    its value at each member's end time, and ``"status"``: ``"ok"``, or the member's error text.

    A failed member (invalid values, a run that used up its step or time limit, a bug) does not
    stop the others; its real outputs are NaN, ``mode``/``mode_y`` are ``""``, ``moving``/``valid``
    False, ``events`` -1: select members with :attr:`ok`. :attr:`errors` maps each failed member's
    index to its error text.
    """

    __slots__ = ("outputs", "ok", "errors", "_arrays", "_status")

    def __init__(self, outputs: list[str], arrays: dict[str, np.ndarray], ok: np.ndarray, errors: dict[int, str]):
        self.outputs = outputs
        self.ok = ok
        self.errors = errors
        self._arrays = arrays
        self._status: np.ndarray | None = None

    @property
    def status(self) -> np.ndarray:
        """Per member: ``"ok"`` or its error text (an object array of str)."""
        if self._status is None:
            status = np.full(len(self.ok), "ok", dtype=object)
            for i, e in self.errors.items():
                status[i] = e
            self._status = status
        return self._status

    @property
    def members(self) -> int:
        """The number of members."""
        return len(self.ok)

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "status":
            return self.status
        if name not in self._arrays:
            raise KeyError(f"{name!r} was not asked for: this batch has {', '.join(self)}")
        return self._arrays[name]

    def __iter__(self) -> Iterator[str]:
        return iter([*self.outputs, "status"])

    def __len__(self) -> int:
        return len(self.outputs) + 1

    def __repr__(self) -> str:
        return f"<Batch: {self.members} members, {len(self.errors)} failed; outputs {', '.join(self.outputs)}>"

    def to_pandas(self) -> Any:
        """The outputs and the status as a ``pandas.DataFrame``, one row per member (needs pandas)."""
        pd = _import("pandas", "to_pandas()", "pandas")
        return pd.DataFrame({k: self[k] for k in self})


_MISSING = {"mode": "", "boolean": False, "integer": -1}


def _batch(outputs: list[str], dimensionless: bool, values: np.ndarray, ok: np.ndarray, errors: list[tuple[int, str]]) -> Batch:
    """A :class:`Batch` from the native result (``outputs x members`` numbers, NaN where failed)."""
    arrays = {}
    for name, row in zip(outputs, values):
        kind = _COLUMNS[dimensionless][name][2]
        if kind == "real":
            arrays[name] = row
        else:
            column = np.full(len(ok), _MISSING[kind], dtype=_MODES.dtype if kind == "mode" else type(_MISSING[kind]))
            column[ok] = _column(kind, row[ok])
            arrays[name] = column
    batch = Batch(list(outputs), arrays, ok, dict(errors))
    if errors:
        first = min(batch.errors)
        warnings.warn(
            f"{len(errors)} of {len(ok)} members failed (their outputs are missing; see batch.status, batch.errors); "
            f"member {first}: {batch.errors[first]}",
            MemberFailureWarning,
            stacklevel=3,
        )
    return batch


def _members(base: Scenario, params: Any) -> tuple[list[str], list[np.ndarray]]:
    """The member arrays of ``params`` (a mapping from keys of the base's form to 1-D arrays)."""
    if not isinstance(params, Mapping):
        raise TypeError(f"params must be a mapping from scenario keys to arrays, not {type(params).__name__}")
    if not params:
        raise ValueError("params is empty: give at least one key with an array of values, one per member")
    keys = list(params)
    for k in keys:
        if not isinstance(k, str):
            raise TypeError(f"params' keys must be scenario keys (str), not {k!r}")
    return keys, [_numbers(f"params[{k!r}]", params[k]) for k in keys]


def _outputs(outputs: Any) -> list[str]:
    names = [outputs] if isinstance(outputs, str) else list(outputs)
    for n in names:
        if not isinstance(n, str):
            raise TypeError(f"outputs must be column names (str), not {n!r}")
    return names


class _Progress:
    """A tqdm bar on stderr, shown once the batch has run for a second."""

    def __init__(self, total: int, label: str) -> None:
        tqdm = _import("tqdm", "progress=True", "progress")
        self.bar = tqdm.tqdm(total=total, unit=" members", unit_scale=True, delay=1.0, file=sys.stderr, desc=label)

    def __call__(self, done: int) -> None:
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        self.bar.close()


def _prepare(
    base: Any, params: Any, outputs: Any, dimensionless: Any, method: Any, rtol: Any, atol: Any
) -> tuple[Scenario, list[str], list[np.ndarray], list[str], bool]:
    s = _run_scenario(base, method, rtol, atol)
    keys, arrays = _members(s, params)
    return s, keys, arrays, _outputs(outputs), _check_flag("dimensionless", dimensionless)


def _run_members(
    s: Scenario,
    keys: list[str],
    arrays: list[np.ndarray],
    outputs: list[str],
    dimensionless: bool,
    time_limit: float | None,
    progress: Any = None,
) -> tuple[np.ndarray, np.ndarray, list[tuple[int, str]]]:
    """The native batch: ``(values, ok, errors)``."""
    return _native.simulate_many(s._s, keys, arrays, outputs, dimensionless, time_limit, progress)


def simulate_many(
    base: Scenario,
    params: Mapping[str, Any],
    *,
    outputs: list[str] | str,
    dimensionless: bool = False,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    time_limit: float | None = 10.0,
    progress: bool = False,
) -> Batch:
    """Runs an ensemble on all cores: member ``i`` is ``base`` with ``params[key][i]`` for each key.

    Parameters
    ----------
    base : Scenario
        The values every member shares.
    params : mapping of str to 1-D arrays of equal length
        Keys of the base's form (``t_end`` for a dimensionless base, ``t_end_s`` for a physical
        one; a key of the other form is a TypeError that lists the base's keys), one value per
        member, in the key's unit (angles in degrees).
    outputs : list of str
        Columns of :func:`simulate`'s result (physical ones, or with ``dimensionless=True`` the
        dimensionless ones) to return at each member's end time.
    method, rtol, atol : optional
        As for :func:`simulate`, for every member.
    time_limit : float or None, default 10
        Wall-clock seconds one member may take; with the member's ``max_steps`` (default 1e6
        steps) it bounds each member, so one pathological member cannot stall the batch. None: the
        step limit only.
    progress : bool, default False
        A progress bar (tqdm, on stderr) once the batch has run for a second.

    Returns
    -------
    Batch
        ``batch[output]`` (one value per member), ``batch["status"]`` (``"ok"`` or the member's
        error text), ``batch.ok``, ``batch.errors``. A member's result depends on its own inputs
        only: the same as a single :func:`simulate` of it, and bit for bit the same on any number
        of cores or Dask workers. A batch with failed members warns (MemberFailureWarning).

    Raises
    ------
    TypeError
        A key the base's form does not have, arrays that are not numbers.
    ValueError
        Arrays of different lengths, an output that is not a column, a method or tolerance out of
        range.
    KeyboardInterrupt
        Ctrl-C stops the batch within a tenth of a second.
    """
    s, keys, arrays, names, dimensionless = _prepare(base, params, outputs, dimensionless, method, rtol, atol)
    bar = _Progress(len(arrays[0]), "simulate_many") if _check_flag("progress", progress) else None
    try:
        values, ok, errors = _run_members(s, keys, arrays, names, dimensionless, time_limit, bar)
    finally:
        if bar is not None:
            bar.close()
    return _batch(names, dimensionless, values, ok, errors)
