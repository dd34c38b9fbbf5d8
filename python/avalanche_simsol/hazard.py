"""Exceedance maps of an ensemble: per cell, the probability that a member's peak depth, speed or
dynamic pressure at the cell centre exceeds each threshold (the core's located peaks, as the CLI's
``field`` and ``hazard`` locate them).

    members = {"bed_rear_deg": rng.normal(25, 1, 10_000), "voellmy_xi_m_per_s2": rng.lognormal(7, 0.4, 10_000)}
    m = avalanche_simsol.exceedance_map(base, members, quantity="pressure", thresholds=[1e3, 3e4], cell=5.0)
    m.probability[1]        # P(peak pressure > 30 kPa), [row, column], row 0 the top (largest y)
    m.stderr[1]             # its Monte Carlo standard error
    m.to_asc("out/")        # one ESRI grid per threshold
    m.plot("zones.png")     # the zones, contoured

The counts are integers summed over members, so the map is the same, bit for bit, on any number of
cores or Dask workers (:func:`avalanche_simsol.dask.exceedance_map`). Memory does not grow with the
members.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

import avalanche_simsol as _av

from . import _native

__all__ = ["ExceedanceMap", "exceedance_map"]

_UNITS = {"depth": "m", "speed": "m/s", "pressure": "Pa"}
_TAG_UNITS = {"depth": "m", "speed": "m_per_s", "pressure": "Pa"}


def _short(v: float) -> str:
    """A threshold for a file name, as the CLI writes it (six significant digits)."""
    return f"{v:.6g}"


class ExceedanceMap:
    """The result of :func:`exceedance_map`.

    Attributes
    ----------
    probability : ndarray, shape (thresholds, rows, columns)
        The fraction of members whose peak exceeds each threshold at each cell centre.
    counts : ndarray of uint32, same shape
        How many members exceed it.
    x, y : ndarray
        The columns' and the rows' cell-centre coordinates [m] in the raster frame (row 0 is the
        top, the largest ``y``; ``x`` down-slope, on the plane or projected, as ``frame`` says).
    thresholds : ndarray
        In the quantity's unit (:attr:`unit`).
    members : int
        The members counted (failed members are left out and listed in :attr:`failed`).
    failed : dict of int to str
        Each failed member's index and error.
    outside : int
        Members whose footprint reaches beyond the raster at some time: what they exceed outside
        it is not mapped.
    """

    def __init__(
        self,
        quantity: str,
        thresholds: np.ndarray,
        counts: np.ndarray,
        grid: tuple[int, int, float, float, float],
        members: int,
        outside: int,
        failed: dict[int, str],
        frame: str,
        thickness: str,
        min_depth: float,
    ) -> None:
        self.quantity = quantity
        self.unit = _UNITS[quantity]
        self.thresholds = np.asarray(thresholds, dtype=np.float64)
        self.counts = counts
        self.grid = grid
        self.members = int(members)
        self.outside = int(outside)
        self.failed = failed
        self.frame = frame
        self.thickness = thickness
        self.min_depth = min_depth
        ncols, nrows, xll, yll, cell = grid
        self.x = xll + (np.arange(ncols) + 0.5) * cell
        self.y = yll + (nrows - 1 - np.arange(nrows) + 0.5) * cell

    @property
    def probability(self) -> np.ndarray:
        """``counts / members`` per threshold and cell."""
        if self.members == 0:
            return np.full(self.counts.shape, np.nan)
        return self.counts / self.members

    @property
    def stderr(self) -> np.ndarray:
        """The Monte Carlo (binomial) standard error of :attr:`probability`:
        ``sqrt(p (1 - p) / members)``."""
        p = self.probability
        return np.sqrt(p * (1.0 - p) / max(self.members, 1))

    def __repr__(self) -> str:
        t = ", ".join(f"{_short(v)} {self.unit}" for v in self.thresholds)
        ncols, nrows, _, _, cell = self.grid
        return (
            f"<ExceedanceMap of peak {self.quantity} > {t}: {self.members} members, "
            f"{ncols} x {nrows} cells of {_short(cell)} m ({self.frame})>"
        )

    def names(self) -> list[str]:
        """The file names :meth:`to_asc` writes, one per threshold (the CLI's ``hazard`` names)."""
        return [f"exceedance_{self.quantity}_{_short(t)}{_TAG_UNITS[self.quantity]}.asc" for t in self.thresholds]

    def to_asc(self, directory: str | os.PathLike[str]) -> list[Path]:
        """Writes one ESRI ASCII grid of the probability per threshold into ``directory`` (made if
        missing); returns their paths."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths = []
        for name, p in zip(self.names(), self.probability):
            path = d / name
            _native.write_asc(str(path), self.grid, np.ascontiguousarray(p, dtype=np.float64).ravel().tolist())
            paths.append(path)
        return paths

    def plot(
        self,
        path: str | os.PathLike[str] | None = None,
        *,
        levels: Sequence[float] = (0.01, 0.1, 0.5, 0.9),
        ax: Any = None,
        title: str | None = None,
    ) -> Any:
        """The zones of each threshold as filled contours of its probability (needs matplotlib):
        the largest threshold drawn last, each zone's boundary at ``levels``. Writes a PNG to
        ``path`` if given; returns the figure."""
        _av._import("matplotlib", "plot()", "plot")
        import matplotlib
        import matplotlib.patches
        import matplotlib.pyplot as plt

        if ax is None:
            fig, ax = plt.subplots(figsize=(11, 5))
        else:
            fig = ax.figure
        cmaps = ["Blues", "Oranges", "Reds", "Purples", "Greens"]
        xs, ys = np.meshgrid(self.x, self.y)
        handles = []
        for k, (t, p) in enumerate(zip(self.thresholds, self.probability)):
            cmap = matplotlib.colormaps[cmaps[k % len(cmaps)]]
            bounds = [*levels, 1.0 + 1e-9]
            colours = [cmap(0.3 + 0.6 * i / max(len(levels) - 1, 1)) for i in range(len(levels))]
            ax.contourf(xs, ys, p, levels=bounds, colors=colours, alpha=0.75)
            ax.contour(xs, ys, p, levels=list(levels), colors=[cmap(0.95)], linewidths=0.8)
            handles.append(matplotlib.patches.Patch(color=cmap(0.7), label=f"{self.quantity} > {_short(t)} {self.unit}"))
        ax.set_aspect("equal")
        where = "on the plane" if self.frame == "plane" else "horizontal projection"
        ax.set_xlabel(f"x  down-slope, {where}  [m]")
        ax.set_ylabel("y  across  [m]")
        lv = ", ".join(f"{v:g}" for v in levels)
        ax.set_title(title or f"Exceedance of peak {self.quantity}, {self.members} members (contours at P = {lv})")
        ax.legend(handles=handles, loc="upper right")
        if path is not None:
            fig.savefig(path, dpi=120, bbox_inches="tight")
        return fig


def _prepare_map(
    base: Any,
    params: Any,
    quantity: Any,
    thresholds: Any,
    frame: Any,
    thickness: Any,
    min_depth: Any,
    method: Any,
    rtol: Any,
    atol: Any,
) -> tuple[Any, list[str], list[np.ndarray], str, list[float], str, str, float]:
    """The checked arguments of a map: the scenario, the member keys and arrays, the quantity, the
    thresholds, the frame, the thickness and the minimum depth."""
    s = _av._run_scenario(base, method, rtol, atol)
    keys, arrays = _av._members(s, params)
    for name, value, allowed in (
        ("quantity", quantity, tuple(_UNITS)),
        ("frame", frame, ("plane", "horizontal")),
        ("thickness", thickness, ("normal", "vertical")),
    ):
        if value not in allowed:
            raise ValueError(f"{name} = {value!r}: give one of {', '.join(map(repr, allowed))}")
    t = np.atleast_1d(np.asarray(thresholds, dtype=np.float64))
    if t.ndim != 1:
        raise ValueError(f"thresholds must be a list of numbers, not of shape {t.shape}")
    if isinstance(min_depth, bool) or not isinstance(min_depth, (int, float, np.floating, np.integer)):
        raise TypeError(f"min_depth must be a depth in metres, not {min_depth!r}")
    if not (np.isfinite(min_depth) and min_depth >= 0):
        raise ValueError(f"min_depth = {min_depth}: give a depth in metres >= 0 (0: every covered point counts)")
    return s, keys, arrays, quantity, t.tolist(), frame, thickness, float(min_depth)


def _extent(extent: Any) -> tuple[float, float, float, float] | None:
    if extent is None:
        return None
    e = tuple(float(v) for v in extent)
    if len(e) != 4:
        raise ValueError(f"extent = {extent!r}: give (xmin, xmax, ymin, ymax) in metres of the raster frame")
    return e  # type: ignore[return-value]


def _no_extent(failed: list[tuple[int, str]]) -> ValueError:
    first = f": member {failed[0][0]}: {failed[0][1]}" if failed else ""
    return ValueError(f"no member ran to its end, so there is no extent to map{first}")


def exceedance_map(
    base: Any,
    params: Mapping[str, Any],
    *,
    quantity: str = "pressure",
    thresholds: Sequence[float],
    cell: float | None = None,
    extent: Sequence[float] | None = None,
    frame: str = "plane",
    thickness: str = "normal",
    min_depth: float = 0.0,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    time_limit: float | None = 10.0,
    progress: bool = False,
) -> ExceedanceMap:
    """The exceedance map of an ensemble on all cores: member ``i`` is ``base`` with
    ``params[key][i]`` for each key (as for :func:`avalanche_simsol.simulate_many`).

    Parameters
    ----------
    base, params, method, rtol, atol, time_limit
        As for :func:`avalanche_simsol.simulate_many`. Every member is built before any runs: an
        invalid member is a ``ValueError`` that names it and how many are invalid.
    quantity : "depth", "speed" or "pressure"
        The peak mapped: depth [m] (in ``thickness``), speed [m/s], dynamic pressure ``rho |u|^2``
        [Pa] (the base's ``density_kg_per_m3``).
    thresholds : list of float
        Finite, positive, increasing, in the quantity's unit.
    cell : float, optional
        Cell size [m]; None: 1, 2 or 5 times a power of ten, at most 400 cells along the longer side.
    extent : (xmin, xmax, ymin, ymax), optional
        In metres of the raster frame; None: the union of every member's footprint (a first pass
        over the members).
    frame : "plane" or "horizontal"
        The down-slope coordinate: on the plane, or its horizontal projection ``x cos(slope)``.
    thickness : "normal" or "vertical"
        How a depth threshold (and ``min_depth``) is measured: normal to the bed, or vertically.
    min_depth : float, default 0
        Peaks only where the depth exceeds it [m] (hazard practice for speed and pressure).
    progress : bool, default False
        A progress bar (tqdm, on stderr).

    Returns
    -------
    ExceedanceMap
        ``.probability[threshold, row, column]``, ``.x``, ``.y``, ``.thresholds``, ``.members``,
        ``.stderr``, ``.to_asc(dir)``, ``.plot(...)``.
    """
    s, keys, arrays, quantity, t, frame, thickness, min_depth = _prepare_map(
        base, params, quantity, thresholds, frame, thickness, min_depth, method, rtol, atol
    )
    show = _av._check_flag("progress", progress)
    ext = _extent(extent)
    n = len(arrays[0])
    if ext is None:
        bar = _av._Progress(n, "extent") if show else None
        try:
            found, failed = _native.exceedance_extent(s._s, keys, arrays, frame, thickness, time_limit, bar)
        finally:
            if bar is not None:
                bar.close()
        if found is None:
            raise _no_extent(failed)
        ext = found
    grid = _native.exceedance_grid(s._s, ext, cell)
    bar = _av._Progress(n, "exceedance_map") if show else None
    try:
        counts, members, outside, failed = _native.exceedance_counts(
            s._s, keys, arrays, quantity, t, grid, frame, thickness, min_depth, time_limit, bar
        )
    finally:
        if bar is not None:
            bar.close()
    return _result(quantity, t, counts, grid, members, outside, dict(failed), frame, thickness, min_depth)


def _result(
    quantity: str,
    thresholds: list[float],
    counts: np.ndarray,
    grid: tuple[int, int, float, float, float],
    members: int,
    outside: int,
    failed: dict[int, str],
    frame: str,
    thickness: str,
    min_depth: float,
) -> ExceedanceMap:
    """The map, with a warning for failed members and members beyond the raster."""
    import warnings

    m = ExceedanceMap(quantity, np.asarray(thresholds), counts, grid, members, outside, failed, frame, thickness, min_depth)
    if failed:
        first = min(failed)
        warnings.warn(
            f"{len(failed)} of {members + len(failed)} members failed and are left out of the map "
            f"(see .failed); member {first}: {failed[first]}",
            _av.MemberFailureWarning,
            stacklevel=3,
        )
    if outside:
        warnings.warn(
            f"{outside} of {members} members reach beyond the raster: what they exceed outside it is not mapped "
            "(give a wider extent)",
            UserWarning,
            stacklevel=3,
        )
    return m
