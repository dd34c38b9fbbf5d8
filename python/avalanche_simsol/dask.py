"""Ensembles over a ``dask.distributed`` cluster: :func:`simulate_many` is
:func:`avalanche_simsol.simulate_many` (the one function), whose ``client=`` runs it here. The
members are split into chunks, each chunk runs on a worker with the local batch (all the worker's
cores), and the results are joined in member order. A member's result depends on its own inputs
only, so the result is bit for bit the local one's, on any cluster.

Every worker needs this package, the same version as the client (it is checked)::

    from dask.distributed import Client
    from dask_jobqueue import SLURMCluster          # or LocalCluster, or any Dask cluster

    cluster = SLURMCluster(cores=32, processes=1, memory="16GB", walltime="01:00:00")
    cluster.scale(jobs=8)                           # 8 nodes, one worker process each
    client = Client(cluster)
    batch = avalanche_simsol.simulate_many(base, params, outputs=["front_m"], client=client)

One worker process per node (``processes=1``) is best: inside a task the members run on all the
node's cores (rayon; ``RAYON_NUM_THREADS`` limits them), and the worker's threads share that pool.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import avalanche_simsol as _av
from avalanche_simsol import simulate_many

__all__ = ["exceedance_map", "simulate_many"]

# The members of a batch without a chunk size: about this many tasks per worker thread, each of
# at least MIN_CHUNK members, so that the tasks balance and each amortizes its overhead.
TASKS_PER_THREAD = 4
MIN_CHUNK = 1000


def _chunk(
    scenario: _av.Scenario,
    keys: list[str],
    arrays: list[np.ndarray],
    outputs: list[str],
    dimensionless: bool,
    time_limit: float | None,
) -> tuple[str, np.ndarray, np.ndarray, list[tuple[int, str]], list[tuple[int, str]]]:
    """One task: the local batch of some members (indices from 0 within the chunk)."""
    return (_av.__version__, *_av._run_members(scenario, keys, arrays, outputs, dimensionless, time_limit))


def _on_cluster(
    client: Any,
    chunk: Any,
    s: _av.Scenario,
    keys: list[str],
    arrays: list[np.ndarray],
    names: list[str],
    dimensionless: bool,
    time_limit: float | None,
    progress: bool,
) -> tuple[np.ndarray, np.ndarray, list[tuple[int, str]], list[tuple[int, str]]]:
    """The batch on ``client``'s cluster, ``(values, ok, errors, notes)`` as the local batch gives them;
    everything is checked here (a batch of no members) before anything is sent."""
    _av._run_members(s, keys, [a[:0] for a in arrays], names, dimensionless, time_limit)
    bounds = _bounds(client, len(arrays[0]), chunk)
    parts = _run_chunks(client, _chunk, bounds, arrays, ((s, keys), (names, dimensionless, time_limit)),
                        "dask simulate_many", progress)
    width = len(names)
    values = np.concatenate([p[1] for p in parts], axis=1) if parts else np.empty((width, 0))
    ok = np.concatenate([p[2] for p in parts]) if parts else np.empty(0, dtype=bool)
    errors = [(lo + i, e) for (lo, _), p in zip(bounds, parts) for i, e in p[3]]
    notes = [(lo + i, e) for (lo, _), p in zip(bounds, parts) for i, e in p[4]]
    return values, ok, errors, notes


def _extent_chunk(scenario: _av.Scenario, keys: list[str], arrays: list[np.ndarray], frame: str, thickness: str,
                  time_limit: float | None) -> tuple[str, Any, list[tuple[int, str]]]:
    """One task of the extent pass: the union of some members' footprints."""
    return (_av.__version__, *_av._native.exceedance_extent(scenario._s, keys, arrays, frame, thickness, time_limit))


def _counts_chunk(scenario: _av.Scenario, keys: list[str], arrays: list[np.ndarray], quantity: str,
                  thresholds: list[float], grid: tuple, frame: str, thickness: str, min_depth: float,
                  time_limit: float | None) -> tuple[str, np.ndarray, int, int, list[tuple[int, str]]]:
    """One task of the map: some members' exceedance counts."""
    return (_av.__version__, *_av._native.exceedance_counts(scenario._s, keys, arrays, quantity, thresholds, grid,
                                                            frame, thickness, min_depth, time_limit))


def _bounds(client: Any, n: int, chunk: Any) -> list[tuple[int, int]]:
    """The members ``0..n`` cut into chunks of ``chunk`` members (None: ``TASKS_PER_THREAD`` tasks
    per worker thread of ``client``, at least ``MIN_CHUNK`` members a task), as ``(lo, hi)``."""
    if chunk is None:
        threads = max(1, sum(client.nthreads().values()))
        chunk = max(MIN_CHUNK, math.ceil(n / (TASKS_PER_THREAD * threads)))
    if isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)):
        raise TypeError(f"chunk must be a number of members (int), not {chunk!r}")
    if chunk < 1:
        raise ValueError(f"chunk = {chunk} is not a number of members: give 1 or more")
    return [(lo, min(n, lo + int(chunk))) for lo in range(0, n, int(chunk))]


def _run_chunks(client: Any, task: Any, bounds: list[tuple[int, int]], arrays: list[np.ndarray], args: tuple,
                label: str, progress: bool) -> list[Any]:
    """``task`` on each chunk of members (``args`` before and after the member arrays: ``(before, after)``),
    the results in chunk order, every worker's version checked."""
    before, after = args
    futures = [client.submit(task, *before, [a[lo:hi] for a in arrays], *after, pure=False) for lo, hi in bounds]
    bar = _av._Progress(bounds[-1][1] if bounds else 0, label) if progress else None
    try:
        if bar is None:
            parts = client.gather(futures)
        else:
            from distributed import as_completed

            where = {f.key: i for i, f in enumerate(futures)}
            parts = [None] * len(futures)
            done = 0
            for future in as_completed(futures):
                i = where[future.key]
                parts[i] = future.result()
                done += bounds[i][1] - bounds[i][0]
                bar(done)
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        if bar is not None:
            bar.close()
    versions = {p[0] for p in parts}
    if versions - {_av.__version__}:
        raise RuntimeError(
            f"the workers run avalanche_simsol {', '.join(sorted(versions))}, this client {_av.__version__}: "
            "install the same version on every worker"
        )
    return parts


def exceedance_map(
    base: _av.Scenario,
    params: Mapping[str, Any],
    *,
    client: Any,
    chunk: int | None = None,
    quantity: str = "pressure",
    thresholds: Any,
    cell: float | None = None,
    extent: Any = None,
    frame: str = "plane",
    thickness: str = "normal",
    min_depth: float = 0.0,
    method: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    time_limit: float | None = 10.0,
    progress: bool = False,
) -> Any:
    """:func:`avalanche_simsol.exceedance_map` on a ``dask.distributed`` cluster: the members split
    into chunks, each chunk's counts made on a worker (all its cores) and summed; the automatic
    extent the union of the chunks' extents. Counts are integers and a member's counts depend on
    its own inputs only, so the map is the local one bit for bit.

    Parameters
    ----------
    client : dask.distributed.Client
        The cluster to run on.
    chunk : int, optional
        Members per task. None: about four tasks per worker thread, at least 1000 members a task.
    Everything else
        As for :func:`avalanche_simsol.exceedance_map`, checked on the client before anything is sent.
    """
    from . import hazard

    s, keys, arrays, quantity, t, frame, thickness, min_depth = hazard._prepare_map(
        base, params, quantity, thresholds, frame, thickness, min_depth, method, rtol, atol
    )
    show = _av._check_flag("progress", progress)
    # Every member is built on the client first (a ValueError names an invalid one), and the
    # thresholds and raster are checked, before any task is sent.
    ext = hazard._extent(extent)
    bounds = _bounds(client, len(arrays[0]), chunk)
    check_grid = _av._native.exceedance_grid(s._s, ext if ext is not None else (-1.0, 1.0, -1.0, 1.0), cell)
    _av._native.exceedance_check(s._s, keys, arrays, quantity, t, check_grid, frame, thickness, min_depth)
    if ext is None:
        parts = _run_chunks(client, _extent_chunk, bounds, arrays, ((s, keys), (frame, thickness, time_limit)),
                            "dask extent", show)
        found = [p[1] for p in parts if p[1] is not None]
        if not found:
            raise hazard._no_extent([(lo + i, e) for (lo, _), p in zip(bounds, parts) for i, e in p[2]])
        ext = (min(e[0] for e in found), max(e[1] for e in found), min(e[2] for e in found), max(e[3] for e in found))
    grid = _av._native.exceedance_grid(s._s, ext, cell)
    after = (quantity, t, grid, frame, thickness, min_depth, time_limit)
    parts = _run_chunks(client, _counts_chunk, bounds, arrays, ((s, keys), after), "dask exceedance_map", show)
    counts = np.zeros(parts[0][1].shape, dtype=np.uint64)
    for p in parts:
        counts += p[1]
    failed = {lo + i: e for (lo, _), p in zip(bounds, parts) for i, e in p[4]}
    members = sum(p[2] for p in parts)
    outside = sum(p[3] for p in parts)
    return hazard._result(quantity, t, counts.astype(np.uint32), grid, members, outside, failed, frame, thickness,
                          min_depth)
