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
import time
import warnings
from collections.abc import Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from . import _native
from ._native import InternalError, SimulationError

__version__: str = _native.__version__

__all__ = [
    "Batch",
    "ExceedanceMap",
    "Event",
    "InternalError",
    "MemberFailureWarning",
    "Scenario",
    "SimulationError",
    "Solution",
    "Stations",
    "ValidityWarning",
    "columns",
    "exceedance_map",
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


class ValidityWarning(UserWarning):
    """A run left the similarity model's assumptions (docs/model.md section 7): its numbers are the
    model's, but the model may not describe the avalanche there. :func:`simulate` warns once per
    run, naming each problem; :attr:`Solution.warnings` lists them and the ``valid`` column says
    when."""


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

    if TYPE_CHECKING:
        # The constructors' keywords for type checkers and editors. At run time both are made from
        # the core's parameter table (after the class); tests/python/test_python_api.py checks that
        # these are the table's keys.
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
            probes: Sequence[tuple[float, float] | Mapping[str, Any]] | None = ...,
            sections: Sequence[float | Mapping[str, Any]] | None = ...,
            grid: Mapping[str, float] | None = ...,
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
            probes: Sequence[tuple[float, float] | Mapping[str, Any]] | None = ...,
            sections: Sequence[float | Mapping[str, Any]] | None = ...,
            grid: Mapping[str, float] | None = ...,
        ) -> Scenario: ...

    @staticmethod
    def from_toml(path: str | os.PathLike[str]) -> Scenario:
        """Reads a scenario file (TOML, physical or dimensionless form, as the CLI reads it).

        A missing file is a ``FileNotFoundError``; a file that is not a valid scenario a
        ``ValueError`` naming the file, the key, the value and the allowed range. The file's
        ``[[probe]]``, ``[[section]]`` and ``[grid]`` are kept (:attr:`probes`, :attr:`sections`,
        :attr:`grid`). A ``[sweep]`` table is accepted and not used: run families with
        :func:`simulate_many`."""
        return Scenario._wrap(_native.Scenario.from_file(os.fspath(path)))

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

    @property
    def probes(self) -> list[dict[str, Any]]:
        """The probes, as a scenario file's ``[[probe]]`` tables: ``{"name", "x_m", "y_m"}`` (metres
        from the release centre, down-slope and across) or ``{"name", "x", "y"}`` (semi-axes)."""
        return self._s.field()[0]

    @property
    def sections(self) -> list[dict[str, Any]]:
        """The sections (lines across the slope), as ``[[section]]`` tables: ``{"name", "x_m"}`` or
        ``{"name", "x"}``."""
        return self._s.field()[1]

    def station_outputs(self, dimensionless: bool = False) -> list[str]:
        """The values located over a run at this scenario's probes and sections, by the names
        :func:`simulate_many` takes as outputs: ``"<station>.<quantity>"`` (``dam.arrival_time_s``,
        ``dam.peak_pressure_pa``, ``dam_line.volume_passed_m3``; without the unit suffix with
        ``dimensionless=True``), each probe's then each section's."""
        return _native.station_outputs(self._s, _check_flag("dimensionless", dimensionless))

    @property
    def grid(self) -> dict[str, float]:
        """Where the release centre lies in the raster frame, ``[grid]``: ``{"x0_m", "y0_m"}``."""
        return self._s.field()[2]

    def _field_args(self) -> dict[str, Any]:
        probes, sections, grid = self._s.field()
        args: dict[str, Any] = {"probes": probes, "sections": sections}
        if any(grid.values()):
            args["grid"] = grid
        return {k: v for k, v in args.items() if v}

    def __repr__(self) -> str:
        values = [*self._s.given(), *self._field_args().items()]
        args = ", ".join(f"{k}={_show(v)}" for k, v in values)
        return f"Scenario.{self.form}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._s == other._s

    def __hash__(self) -> int:
        return hash(self._s)

    def __reduce__(self) -> tuple[Any, ...]:
        probes, sections, grid = self._s.field()
        return (_restore, (self.form, self._s.given(), self.name, self.description, probes, sections, grid))


def _restore(
    form: str,
    values: list[tuple[str, Any]],
    name: str,
    description: str | None,
    probes: list[dict[str, Any]] = [],  # noqa: B006 (read, never changed)
    sections: list[dict[str, Any]] = [],  # noqa: B006
    grid: dict[str, float] | None = None,
) -> Scenario:
    return Scenario._wrap(_native.Scenario.from_values(form, values, name, description, probes, sections, grid))


def _stations(form: str, what: str, items: Any) -> list[dict[str, Any]]:
    """Probes (``what="probe"``) or sections as the file's tables: a dict of its keys as it is; a
    probe ``(x, y)`` or a section ``x`` in the form's unit (metres for a physical scenario,
    semi-axes for a dimensionless one), named ``probe1``, ``probe2``, ... (``section1``, ...)."""
    if items is None:
        return []
    if isinstance(items, (str, Mapping)) or not isinstance(items, (list, tuple)):
        raise TypeError(f"{what}s must be a list, not {type(items).__name__}: give [{'(x, y)' if what == 'probe' else 'x'}, ...]")
    unit = "_m" if form == "physical" else ""
    axes = ("x", "y") if what == "probe" else ("x",)
    out = []
    for k, item in enumerate(items, start=1):
        if isinstance(item, Mapping):
            out.append(dict(item))
            continue
        number = isinstance(item, (int, float, np.integer, np.floating)) and not isinstance(item, bool)
        position = item if what == "probe" else (item,) if number else None
        if isinstance(position, (str, bytes)) or not isinstance(position, (list, tuple, np.ndarray)) or len(position) != len(axes):
            shape = '(x, y) or {"name": ..., "x%s": ..., "y%s": ...}' % (unit, unit) if what == "probe" else 'x or {"name": ..., "x%s": ...}' % unit
            raise TypeError(f"{what} {k} = {item!r} is not a {what}: give {shape}")
        out.append({"name": f"{what}{k}", **{f"{a}{unit}": v for a, v in zip(axes, position)}})
    return out


def _parameter_doc(p: dict[str, Any]) -> str:
    kind = {"real": "float", "count": "int", "choice": "str"}[p["kind"]]
    if p["required"]:
        default = "required"
    elif p["default"] is None:
        default = "optional"
    else:
        default = f"default {_show(p['default'])}"
    return f"{p['key']} : {kind}, {default}\n    {p['description']}; {p['allowed']}."


_FIELD_DOC = """probes : list, optional
    Points whose arrival, passage and peaks the run reports (Solution.probes(), and the outputs
    "<name>.<quantity>" of simulate_many): each (x, y) in the form's unit (metres from the release
    centre, down-slope and across, for a physical scenario; semi-axes for a dimensionless one),
    named probe1, probe2, ..., or a dict of a scenario file's [[probe]] keys: {"name": "dam",
    "x_m": 99.0, "y_m": -10.0} (or "x", "y" in semi-axes). A name is an identifier, each once.
sections : list, optional
    Lines across the slope whose crossing times and volume passed the run reports
    (Solution.sections()): each x, named section1, ..., or a dict {"name": "road", "x_m": 40.0}.
grid : dict, optional
    Where the release centre lies in the raster frame: {"x0_m": ..., "y0_m": ...} (default 0, 0)."""


def _form_constructor(form: str, summary: str) -> classmethod:
    # Required keys first, then the others, each in the table's order.
    table = sorted(_native.parameters(form), key=lambda p: not p["required"])
    derived = {p["key"] for p in table if not p["required"] and p["default"] is None}

    def make(cls: type[Scenario], *, probes: Any = None, sections: Any = None, grid: Any = None, **values: Any) -> Scenario:
        # None for a key another parameter stands in for (rk4_step in seconds) is not giving it.
        given = [(k, v) for k, v in values.items() if not (v is None and k in derived)]
        if grid is not None and not isinstance(grid, Mapping):
            raise TypeError(f'grid must be a dict {{"x0_m": ..., "y0_m": ...}}, not {grid!r}')
        native = _native.Scenario.from_values(
            form, given, None, None, _stations(form, "probe", probes), _stations(form, "section", sections), None if grid is None else dict(grid)
        )
        return cls._wrap(native)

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
        + [inspect.Parameter(k, inspect.Parameter.KEYWORD_ONLY, default=None) for k in ("probes", "sections", "grid")]
    )
    make.__doc__ = (
        f"{summary}\n\nEvery key is the scenario file's key, in the unit it names (angles in degrees); a value is "
        "checked against the core's parameter table: out of range is a ValueError naming the key, the value and "
        "the allowed range, a key of the other form or a value of the wrong type a TypeError.\n\nParameters\n"
        "----------\n" + "\n".join(_parameter_doc(p) for p in table) + "\n" + _FIELD_DOC
    )
    return classmethod(make)


if not TYPE_CHECKING:
    Scenario.dimensionless = _form_constructor(
        "dimensionless",
        "A scenario in the paper's dimensionless form (the [dimensionless] and [run] tables of a file). "
        'xi=float("inf") (or "inf") is no Voellmy drag; times are in units of sqrt(L_x/g).',
    )
    Scenario.physical = _form_constructor(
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


def _station_column(name: str, column: np.ndarray) -> np.ndarray:
    if name == "passages":
        return column.astype(np.int64)
    if name == "covered_at_end":
        return column != 0
    return column


class Stations(Mapping[str, np.ndarray]):
    """The values at probes or sections (:meth:`Solution.probes`, :meth:`Solution.sections`): a
    mapping from quantity to an array with one value per station; :attr:`names` the stations'
    names (None for points given by position)."""

    __slots__ = ("names", "_columns")

    def __init__(self, names: list[str] | None, columns: dict[str, np.ndarray]) -> None:
        self.names = names
        self._columns = columns

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._columns:
            raise KeyError(f"{name!r} is not a quantity here: they are {', '.join(self._columns)}")
        return self._columns[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def __repr__(self) -> str:
        where = f"stations {', '.join(self.names)}" if self.names is not None else "points"
        return f"<Stations at {where}: {', '.join(self._columns)}>"

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame``, one row per station, indexed by name (needs pandas)."""
        pd = _import("pandas", "to_pandas()", "pandas")
        index = pd.Index(self.names, name="name") if self.names is not None else None
        return pd.DataFrame({k: np.ravel(v) for k, v in self._columns.items()}, index=index)


class Solution(Mapping[str, np.ndarray]):
    """The result of :func:`simulate`: a read-only mapping from column name to a NumPy array,
    one element per output time, named as the CLI's CSV columns (:attr:`columns`, with
    :attr:`units`), each computed from the run's output records when first asked for. Reals are float64, ``mode`` and ``mode_y`` strings, ``moving`` and ``valid``
    booleans, ``events`` integers. :attr:`events` lists the run's events, :attr:`warnings` its
    validity warnings (docs/model.md section 7: reported, never refused; :func:`simulate` also
    warns them as :class:`ValidityWarning`). :meth:`to_pandas` and :meth:`to_xarray` give the
    columns indexed by time."""

    __slots__ = ("scenario", "dimensionless", "warnings", "_run", "_index", "_cache", "_events")

    def __init__(self, scenario: Scenario, dimensionless: bool, run: _native.Run, warnings: list[str]) -> None:
        self.scenario = scenario
        self.dimensionless = dimensionless
        self.warnings = warnings
        self._run = run
        self._index = _INDEX[dimensionless]
        self._cache: dict[str, np.ndarray] = {}
        self._events: list[Event] | None = None

    @property
    def events(self) -> list[Event]:
        """The run's events in order (made when first asked for)."""
        if self._events is None:
            self._events = [Event(*e) for e in self._run.events()]
        return self._events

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

    def probes(self, x: Any = None, y: Any = None) -> Stations:
        """What happens at points over the whole run (the core's point histories, located on the
        dense output, not on the output grid): ``arrival`` and ``passage_end`` times,
        ``passages``, ``covered_at_end``, ``peak_depth``, ``peak_speed``, ``peak_pressure``
        (``rho |u|^2`` with the scenario's ``density_kg_per_m3``, 200 kg/m^3 by default) and the
        peaks' times ``peak_depth_time``, ``peak_speed_time``, ``peak_pressure_time`` (the
        pressure peaks with the speed); NaN where there is none (a point never reached).

        Without arguments: at the scenario's probes (:attr:`Scenario.probes`), one row each,
        named (``to_pandas()`` is indexed by name). With ``x`` and ``y``: at those points, each
        column of their broadcast shape. Units as for :meth:`field`."""
        if x is None and y is None:
            names, columns = self._run.scenario_probes()
            return Stations(names, {name: _station_column(name, c) for name, c in columns})
        if x is None or y is None:
            raise TypeError("give both x and y, or neither (the scenario's probes)")
        xs, ys = np.broadcast_arrays(_reals("x", x), _reals("y", y))
        flat = [np.ascontiguousarray(a).ravel() for a in (xs, ys)]
        return Stations(None, {name: _station_column(name, c.reshape(xs.shape)) for name, c in self._run.probes(*flat)})

    def sections(self) -> Stations:
        """What passes through the scenario's sections (:attr:`Scenario.sections`) over the whole
        run, one row each, named: ``first`` and ``last`` (when the first and the last material
        crosses; NaN: not within the run), ``covered_at_end``, ``volume_passed`` (over the run) and
        ``volume_total`` (the pile's volume), in s and m^3 for the physical columns (units of
        ``sqrt(L_x/g)`` and ``H L_x L_y`` for the dimensionless ones)."""
        names, columns = self._run.sections()
        return Stations(names, {name: _station_column(name, c) for name, c in columns})

    @property
    def _time(self) -> str:
        # The output table's first column is the time (``time_s``, or ``t`` dimensionless).
        return next(iter(self._index))

    def to_pandas(self) -> Any:
        """The columns as a ``pandas.DataFrame`` indexed by time (the index is the time column,
        ``time_s`` or ``t``), one row per output time (needs pandas)."""
        pd = _import("pandas", "to_pandas()", "pandas")
        t = self._time
        return pd.DataFrame({h: self[h] for h in self._index if h != t}, index=pd.Index(self[t], name=t))

    def to_xarray(self) -> Any:
        """The columns as an ``xarray.Dataset`` with the time as its coordinate (``time_s``, or ``t``
        dimensionless) and each variable's ``units`` (SI, ``"1"`` dimensionless; none for the
        discrete columns) and ``long_name`` as attributes; the dataset's attributes are the
        scenario (``scenario``: the call that makes it), its ``name`` and the validity warnings
        (``validity_warnings``, one per line). Needs xarray (``avalanche-simsol[xarray]``)."""
        xr = _import("xarray", "to_xarray()", "xarray")
        t = self._time
        table = _COLUMNS[self.dimensionless]

        def variable(h: str) -> tuple[tuple[str], np.ndarray, dict[str, str]]:
            _, unit, _, description = table[h]
            return (t,), self[h], {"long_name": description, **({"units": unit} if unit else {})}

        return xr.Dataset(
            {h: variable(h) for h in self._index if h != t},
            coords={t: variable(t)},
            attrs={"name": self.scenario.name, "scenario": repr(self.scenario), "validity_warnings": "\n".join(self.warnings)},
        )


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
    if method is None and rtol is None and atol is None:
        return s
    options = {k: v for k, v in (("method", method), ("rtol", rtol), ("atol", atol)) if v is not None}
    return s.replace(**options)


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
        Wall-clock seconds the run may take, in (0, 1e6] (None: bounded by its ``max_steps`` only).

    Returns
    -------
    Solution
        ``sol["x_c_m"]``, ``sol.columns``, ``sol.units``, ``sol.events``, ``sol.warnings``,
        ``sol.field(x, y, t)``, ``sol.probes(x, y)``, ``sol.to_pandas()``, ``sol.to_xarray()``.

    Raises
    ------
    ValueError
        A method or tolerance out of the table's range; times that go backwards or are not finite,
        or more than 10^6 of them (the most rows a run writes, as for the CLI); a ``time_limit``
        that is not seconds in (0, 1e6].
    SimulationError
        The run used up its ``max_steps`` or ``time_limit``, or its integrator failed (rk4 on a stiff
        stop); the message says where and what to change.

    Warns
    -----
    ValidityWarning
        Once per run that leaves the model's assumptions, naming each problem
        (:attr:`Solution.warnings`).
    """
    s = _run_scenario(scenario, method, rtol, atol)
    dimensionless = _check_flag("dimensionless", dimensionless)
    times = None if t is None else _numbers("t", np.atleast_1d(np.asarray(t)))
    run, warns = _native.simulate(s._s, dimensionless, times, time_limit)
    if warns:
        warnings.warn(f"{s.name}: {'; '.join(warns)}", ValidityWarning, stacklevel=2)
    return Solution(s, dimensionless, run, warns)


class Batch(Mapping[str, np.ndarray]):
    """The result of :func:`simulate_many`: a mapping from each requested output to an array with
    one value per member, and ``"status"``: ``"ok"``, ``"ok: ..."`` (an output that does not occur
    in the member's run, NaN: ``"ok: probe `dam` is never reached (NaN)"``), or the member's error
    text.

    A failed member (invalid values, a run that used up its step or time limit, a bug) does not
    stop the others; its real outputs are NaN, ``mode``/``mode_y`` are ``""``, ``moving``/``valid``
    False, ``events`` -1: select members with :attr:`ok`. :attr:`errors` maps each failed member's
    index to its error text, :attr:`notes` each succeeded member with a NaN output to what it is
    (such a member is ok: a probe the avalanche never reaches has no arrival time).
    """

    __slots__ = ("outputs", "ok", "errors", "notes", "_arrays", "_status")

    def __init__(
        self,
        outputs: list[str],
        arrays: dict[str, np.ndarray],
        ok: np.ndarray,
        errors: dict[int, str],
        notes: dict[int, str] | None = None,
    ):
        self.outputs = outputs
        self.ok = ok
        self.errors = errors
        self.notes = notes if notes is not None else {}
        self._arrays = arrays
        self._status: np.ndarray | None = None

    @property
    def status(self) -> np.ndarray:
        """Per member: ``"ok"``, ``"ok: ..."`` saying which outputs do not occur in its run, or its
        error text (an object array of str)."""
        if self._status is None:
            status = np.full(len(self.ok), "ok", dtype=object)
            for i, e in self.notes.items():
                status[i] = e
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


def _batch(
    outputs: list[str],
    dimensionless: bool,
    values: np.ndarray,
    ok: np.ndarray,
    errors: list[tuple[int, str]],
    notes: list[tuple[int, str]],
) -> Batch:
    """A :class:`Batch` from the native result (``outputs x members`` numbers, NaN where failed or
    where an output does not occur)."""
    arrays = {}
    for name, row in zip(outputs, values):
        # The run's columns have their kinds; the stations' values and the run-out are reals.
        kind = _COLUMNS[dimensionless][name][2] if name in _COLUMNS[dimensionless] else "real"
        if kind == "real":
            arrays[name] = row
        else:
            column = np.full(len(ok), _MISSING[kind], dtype=_MODES.dtype if kind == "mode" else type(_MISSING[kind]))
            column[ok] = _column(kind, row[ok])
            arrays[name] = column
    batch = Batch(list(outputs), arrays, ok, dict(errors), dict(notes))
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
            raise TypeError(f"outputs must be output names (str: columns, \"<station>.<quantity>\", runout_m), not {n!r}")
    return names


def _on_terminal(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


class _Progress:
    """The progress of a batch on stderr. On a terminal a tqdm bar (when tqdm is installed: the
    ``progress`` extra), shown once the batch has run for a second; elsewhere (a file, a SLURM
    job's log, a notebook) and without tqdm one line every :attr:`every` seconds with the members
    done, the time so far and the time left, and a last line with the total time."""

    every = 5.0

    def __init__(self, total: int, label: str) -> None:
        self.total, self.label = total, label
        self.start = time.monotonic()
        self.next = self.start + self.every
        self.done, self.lines = 0, 0
        self.bar = None
        if _on_terminal(sys.stderr):
            try:
                import tqdm
            except ImportError:
                pass
            else:
                self.bar = tqdm.tqdm(total=total, unit=" members", unit_scale=True, delay=1.0, file=sys.stderr, desc=label)

    def __call__(self, done: int) -> None:
        self.done = done
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            return
        now = time.monotonic()
        if now >= self.next and done < self.total:
            self.next = now + self.every
            elapsed = now - self.start
            left = f", about {_seconds(elapsed * (self.total - done) / done)} left" if done else ""
            self._line(f"{done:,} of {self.total:,} members ({done / max(self.total, 1):.0%}) in {_seconds(elapsed)}{left}")

    def _line(self, text: str) -> None:
        print(f"{self.label}: {text}", file=sys.stderr, flush=True)
        self.lines += 1

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.lines and self.done == self.total:
            self._line(f"{self.total:,} members in {_seconds(time.monotonic() - self.start)}")


def _seconds(s: float) -> str:
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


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
) -> tuple[np.ndarray, np.ndarray, list[tuple[int, str]], list[tuple[int, str]]]:
    """The native batch: ``(values, ok, errors, notes)``."""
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
    client: Any = None,
    chunk: int | None = None,
) -> Batch:
    """Runs an ensemble on all cores, or on a Dask cluster: member ``i`` is ``base`` with
    ``params[key][i]`` for each key.

    Parameters
    ----------
    base : Scenario
        The values every member shares.
    params : mapping of str to 1-D arrays of equal length
        Keys of the base's form (``t_end`` for a dimensionless base, ``t_end_s`` for a physical
        one; a key of the other form is a TypeError that lists the base's keys), one value per
        member, in the key's unit (angles in degrees).
    outputs : list of str
        What to return per member:

        - columns of :func:`simulate`'s result (physical ones, or with ``dimensionless=True`` the
          dimensionless ones) at the member's end time;
        - the values located over the whole run at the base's probes and sections
          (:attr:`Scenario.probes`, :attr:`Scenario.sections`), named ``"<station>.<quantity>"``:
          for a probe ``arrival_time_s``, ``passage_end_s``, ``peak_depth_m``,
          ``peak_depth_time_s``, ``peak_speed_m_per_s``, ``peak_speed_time_s``,
          ``peak_pressure_pa``, ``peak_pressure_time_s``; for a section ``first_s``, ``last_s``,
          ``volume_passed_m3`` (``"dam.peak_pressure_pa"``), the same values as
          :meth:`Solution.probes` and :meth:`Solution.sections` and the CLI's ``probe``; with
          ``dimensionless=True`` the same names without the unit suffix, in the field's units;
        - ``runout_m`` (``runout``): the front of the deposit ``(x_c + g) L_x`` at the end time.

        A value that does not occur in a member's run (a probe never reached, no deposit yet) is
        NaN, the member ok and its status saying so (:attr:`Batch.notes`). An unknown name is a
        ValueError that lists the valid ones.
    method, rtol, atol : optional
        As for :func:`simulate`, for every member.
    time_limit : float or None, default 10
        Wall-clock seconds one member may take, in (0, 1e6]; with the member's ``max_steps``
        (default 1e6 steps) it bounds each member, so one pathological member cannot stall the
        batch. None: the step limit only.
    progress : bool, default False
        Progress on stderr: a tqdm bar on a terminal (once the batch has run for a second), else
        (a log file, a SLURM job's output) a line every few seconds.
    client : dask.distributed.Client, optional
        Run on this Dask cluster (:mod:`avalanche_simsol.dask`): the members are split into
        chunks, each chunk runs on a worker with all its cores, the results are joined in member
        order, bit for bit the local result. Every worker needs this package, the same version.
        None: on this machine's cores.
    chunk : int, optional
        With ``client``: members per task. None: about four tasks per worker thread, at least 1000
        members a task.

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
        A key the base's form does not have, arrays that are not numbers, ``chunk`` without
        ``client``.
    ValueError
        Arrays of different lengths, an output that is not a column, a method or tolerance out of
        range, a ``time_limit`` that is not seconds in (0, 1e6].
    RuntimeError
        A Dask worker runs another version of avalanche_simsol.
    KeyboardInterrupt
        Ctrl-C stops the batch within a tenth of a second, however many members it has.
    """
    s, keys, arrays, names, dimensionless = _prepare(base, params, outputs, dimensionless, method, rtol, atol)
    show = _check_flag("progress", progress)
    if client is not None:
        from . import dask

        values, ok, errors, notes = dask._on_cluster(client, chunk, s, keys, arrays, names, dimensionless, time_limit, show)
    elif chunk is not None:
        raise TypeError(f"chunk = {chunk!r} is the members per Dask task: give it with client=, or leave it out")
    else:
        bar = _Progress(len(arrays[0]), "simulate_many") if show else None
        try:
            values, ok, errors, notes = _run_members(s, keys, arrays, names, dimensionless, time_limit, bar)
        finally:
            if bar is not None:
                bar.close()
    return _batch(names, dimensionless, values, ok, errors, notes)


from .hazard import ExceedanceMap, exceedance_map  # noqa: E402  (needs the helpers above)
