"""STRAGEN on a Dask cluster: batch plans, data sets, parameter sweeps and validation.

An optional part of the package (``pip install './crates/stragen-py[dask]'``): it needs
Dask's ``distributed`` and nothing of ours beyond the ``stragen`` wheel on every worker.
Each function takes a ``distributed.Client`` and does on the workers exactly what the
local call does on one machine, cut into tasks:

* :func:`plan_batch` — ``Map.plan_batch`` with the map scattered once to every worker and
  the pairs in chunks; the trajectories are the local ones, in input order.
* :func:`generate` — ``stragen.generate`` / ``stragen.generate_urdf`` as a Dask array whose
  rows are bit-identical to the local call's (rows are a pure function of the seed and
  their index); :func:`write_csv` writes it byte for byte as ``stragen generate`` does.
* :func:`sweep` — one map per grid point (train, prune, validate, plan a fixed query set),
  a pandas table of the figures, and every map, each identical to a local ``train``.
* :func:`validate` — ``Map.validate`` on a data set held in parts: the largest errors
  exactly the local figures, e and the means up to the order of summation.

The work in every task is one Rust call (``stragen._stragen``); this module only cuts and
joins. Tasks are pure, so Dask may run one again after a worker is lost and the result is
the same. Rust uses every core of a worker's machine (rayon): with several worker
processes on one machine, start them with ``RAYON_NUM_THREADS=1`` (a ``LocalCluster``
takes ``env={"RAYON_NUM_THREADS": "1"}``).

    >>> from distributed import Client, LocalCluster          # doctest: +SKIP
    >>> client = Client(LocalCluster(n_workers=2))             # doctest: +SKIP
    >>> data, layout = stragen.generate("sequential", n=1000)  # doctest: +SKIP
    >>> result = stragen.dask.sweep(client, data, layout, {"p": [0.01, 0.02], "seed": [0, 1]})
    ... # doctest: +SKIP
    >>> result.table[["p", "seed", "nodes", "e"]]              # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import itertools
import os
import tempfile
import time
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

import stragen
from stragen import _stragen

__all__ = ["SweepResult", "generate", "plan_batch", "sweep", "validate", "write_csv"]

#: Grid keys that are not ``stragen.train`` arguments.
_SWEEP_KEYS = {"prune"}


def _aligned(rows) -> np.ndarray:
    """C-ordered, aligned float64: what the extension reads in place. An array received
    from another process may be C-ordered but not aligned (its buffer came over the
    network); this copies it then, and only then."""
    return np.require(rows, dtype=np.float64, requirements="CA")


def _dask():
    try:
        import dask  # noqa: F401
        import distributed  # noqa: F401
    except ImportError as e:  # pragma: no cover - the extra installs both
        raise ImportError(
            "stragen.dask needs Dask: pip install 'stragen[dask]' (dask[array], distributed)"
        ) from e
    return dask, distributed


def _spans(n: int, size: int) -> list[tuple[int, int]]:
    if size < 1:
        raise stragen.ParameterError(f"a chunk needs at least one item, got {size}")
    return [(a, min(a + size, n)) for a in range(0, n, size)]


def _results_in_order(futures) -> list:
    """Every future's result, in order; raises the first one's error (as the local call
    raises its first pair's), after all have finished."""
    _, distributed = _dask()
    distributed.wait(futures)
    return [f.result() for f in futures]


# --- batch plans -----------------------------------------------------------------------


def _plan_chunk(m: stragen.Map, pairs, options: dict) -> bytes:
    if isinstance(pairs, np.ndarray):  # k × 2 × D full rows, sent as one buffer
        pairs = [(p[0], p[1]) for p in pairs]
    # One message of raw floats for the whole chunk, made on every core of the worker.
    return _stragen._trajectories_to_bytes(m.plan_batch(pairs, **options))


def _chunk_of(pairs: list, d: int):
    """Full-row pairs as one k × 2 × D array (one buffer to send), else the list."""
    try:
        stacked = np.asarray(pairs, dtype=np.float64)
    except (TypeError, ValueError):
        return pairs
    return stacked if stacked.ndim == 3 and stacked.shape[1:] == (2, d) else pairs


def plan_batch(client, m: stragen.Map, pairs: Sequence, *, chunk_size: int = 1000, **options):
    """``m.plan_batch(pairs, **options)`` on the cluster: the map scattered once to every
    worker, the pairs in chunks of ``chunk_size``, the trajectories in input order and
    equal to the local call's (nodes, rows, costs). Raises the first pair's error, as the
    local call does. A worker keeps the map, and its planner (a roadmap, say), between
    chunks; each chunk's plans come back as one message of raw floats
    (``Trajectory.to_bytes``), decoded here on every core."""
    _dask()
    pairs = list(pairs)
    if not pairs:
        return []
    d = len(m.layout)
    shared = client.scatter(m, broadcast=True, hash=False)
    futures = [
        client.submit(_plan_chunk, shared, _chunk_of(pairs[a:b], d), options, pure=False)
        for a, b in _spans(len(pairs), chunk_size)
    ]
    return [t for chunk in _results_in_order(futures)
            for t in _stragen._trajectories_from_bytes(chunk)]


# --- data sets ---------------------------------------------------------------------------


def _is_urdf(source) -> bool:
    return isinstance(source, os.PathLike) or (
        isinstance(source, str) and (source.endswith(".urdf") or os.sep in source)
    )


def _rows(source, n: int, seed: int, start: int, stop: int, options: dict) -> np.ndarray:
    if _is_urdf(source):
        rows, _ = stragen.generate_urdf(source, n=n, seed=seed, start=start, stop=stop, **options)
    else:
        rows, _ = stragen.generate(source, n=n, seed=seed, start=start, stop=stop, **options)
    return rows


def generate(client, source="sequential", n: int = 1000, seed: int = 0, *,
             chunk_rows: int = 100_000, **options):
    """A data set made on the workers: ``(rows, layout)`` where ``rows`` is a Dask array
    (``chunk_rows`` rows to a chunk) equal bit for bit to ``stragen.generate(source, n,
    seed, **options)`` — or, for ``source`` a URDF path, ``stragen.generate_urdf`` — and
    ``layout`` its layout. Nothing is computed until the array is (``rows.compute()``,
    :func:`write_csv`). A URDF must be at the same path on every worker.
    ``collision_free`` sets are refused: the rows they keep depend on every row before
    them, so they are made in one pass by ``stragen.generate_urdf``."""
    _dask()
    import dask
    import dask.array as da

    if options.get("collision_free"):
        # Rows in contact are left out, so which row a worker's chunk starts at depends on
        # every row before it: such a set is made in one pass (stragen.generate_urdf).
        raise stragen.ParameterError(
            "stragen.dask.generate cannot make collision_free data in parts: the rows kept "
            "depend on every row before them; use stragen.generate_urdf(collision_free=True)"
        )
    if _is_urdf(source):
        source = os.fspath(source)
        # The layout (and every parameter's check) from an empty part, here.
        _, layout = stragen.generate_urdf(source, n=n, seed=seed, start=0, stop=0, **options)
    else:
        _, layout = stragen.generate(source, n=n, seed=seed, start=0, stop=0, **options)
    part = dask.delayed(_rows, pure=True)
    chunks = [
        da.from_delayed(part(source, n, seed, a, b, options), shape=(b - a, len(layout)),
                        dtype=np.float64)
        for a, b in _spans(n, chunk_rows)
    ]
    return da.concatenate(chunks, axis=0), layout


def _csv_lines(block, layout) -> bytes:
    return _stragen._csv_lines(_aligned(block), layout)


def _layout_path(path: str) -> str:
    root, _ = os.path.splitext(path)
    return root + ".layout.json"


def write_csv(rows, layout: stragen.Layout, path, *, client=None, ahead: int | None = None) -> str:
    """Writes ``rows`` (a Dask array of ``layout``, or a numpy array) to ``path`` and the
    layout beside it (``samples.csv`` → ``samples.layout.json``), byte for byte as
    ``stragen generate`` writes them: each chunk's lines are made on a worker, written
    here in order, at most ``ahead`` chunks (default: two per worker thread) in memory at
    once. Both files are written to temporaries and renamed at the end: a failure leaves
    the old files (or none). Returns the layout file's path."""
    _dask()
    import dask
    import dask.array as da
    import distributed

    client = client or distributed.get_client()
    if not isinstance(rows, da.Array):
        rows = da.from_array(_aligned(rows), chunks=(100_000, -1))
    if rows.ndim != 2 or rows.shape[1] != len(layout):
        raise stragen.DataError(
            f"rows of shape {rows.shape} are not rows of the layout's {len(layout)} columns"
        )
    rows = rows.rechunk({1: -1})
    blocks = list(rows.to_delayed().ravel())
    lines = dask.delayed(_csv_lines, pure=True)
    if ahead is None:
        ahead = 2 * max(1, sum(client.nthreads().values()))
    path = os.fspath(path)
    layout_path = _layout_path(path)
    folder = os.path.dirname(os.path.abspath(path))
    temps = []
    try:
        with tempfile.NamedTemporaryFile("wb", dir=folder, prefix=".stragen-", suffix=".csv",
                                         delete=False) as out:
            temps.append(out.name)
            out.write(_stragen._csv_header(layout))
            pending = []
            for block in blocks:
                pending.append(client.compute(lines(block, layout)))
                if len(pending) >= ahead:
                    out.write(pending.pop(0).result())
            for f in pending:
                out.write(f.result())
            out.flush()
            os.fsync(out.fileno())
        with tempfile.NamedTemporaryFile("w", dir=folder, prefix=".stragen-", suffix=".json",
                                         delete=False, encoding="utf-8") as out:
            temps.append(out.name)
            out.write(layout.to_json())
            out.flush()
            os.fsync(out.fileno())
        os.replace(temps[0], path)
        os.replace(temps[1], layout_path)
        temps.clear()
    finally:
        for t in temps:
            try:
                os.remove(t)
            except FileNotFoundError:
                pass
    return layout_path


# --- validation --------------------------------------------------------------------------


def _validation_sums(m, block, lo, hi, rows) -> bytes:
    return _stragen._validation_sums(m, _aligned(block), lo, hi, rows)


def validate(client, m: stragen.Map, data, *, iterations: int | None = None,
             chunk_rows: int = 100_000) -> dict[str, Any]:
    """``m.validate(data, iterations=...)`` with ``data`` held in parts (a Dask array, or a
    numpy array cut into ``chunk_rows``): the same dict. The column bounds are reduced
    over the parts (exactly); the validation's Motor Babbling draws — one walk, made in
    order — from the η columns, here; each part matches and sums its draws on a worker.
    The largest errors are the local figures exactly; e and the means differ from them
    only by the order of summation (relative 10⁻¹² is ample)."""
    _dask()
    import dask
    import dask.array as da

    if not isinstance(data, da.Array):
        data = da.from_array(_aligned(data), chunks=(chunk_rows, -1))
    if data.ndim != 2 or data.shape[1] != len(m.layout):
        raise stragen.DataError(
            f"data of shape {data.shape} is not rows of the map's {len(m.layout)} columns"
        )
    data = data.rechunk({1: -1})
    first, end = _stragen._eta_columns(m)
    lo, hi, eta = dask.compute(data.min(axis=0), data.max(axis=0), data[:, first:end])
    draws = _stragen._validation_draws(m, _aligned(eta), list(lo), list(hi), iterations)
    shared = client.scatter(m, broadcast=True, hash=False)
    sums = dask.delayed(_validation_sums, pure=True)
    parts, at = [], 0
    for size, block in zip(data.chunks[0], data.to_delayed().ravel()):
        mine = draws[(draws >= at) & (draws < at + size)] - at
        if len(mine):
            parts.append(sums(shared, block, list(lo), list(hi), mine.tolist()))
        at += size
    return _stragen._validation_finish(m, list(client.gather(client.compute(parts))))


# --- sweeps ------------------------------------------------------------------------------


@dataclasses.dataclass
class SweepResult:
    """What :func:`sweep` found: ``table`` (a pandas DataFrame, one row per grid point, in
    grid order) and ``maps`` (the trained map of each row)."""

    table: Any
    maps: list

    def best(self, column: str = "e") -> stragen.Map:
        """The map of the row with the smallest ``column``."""
        return self.maps[int(self.table[column].to_numpy().argmin())]


def _points(grid) -> list[dict]:
    if isinstance(grid, Mapping):
        keys = list(grid)
        return [dict(zip(keys, values)) for values in itertools.product(*(grid[k] for k in keys))]
    return [dict(point) for point in grid]


def _sweep_point(data, layout, point: dict, validate_iterations, queries, plan_options) -> tuple:
    train_args = {k: v for k, v in point.items() if k not in _SWEEP_KEYS}
    row: dict[str, Any] = dict(point)
    t = time.perf_counter()
    m = stragen.train(data, layout, **train_args)
    row["train_s"] = time.perf_counter() - t
    if point.get("prune", False):
        t = time.perf_counter()
        m.prune(data)
        row["prune_s"] = time.perf_counter() - t
    _, components = m.components()
    row.update(nodes=len(m), edges=int(m.edges.shape[0]), components=components)
    t = time.perf_counter()
    v = m.validate(data, iterations=validate_iterations)
    row["validate_s"] = time.perf_counter() - t
    row["e"] = v["error"]
    for g in v["groups"]:
        row[f"e_{g['name']}"] = g["mean_error"]
    row["max_column_percent"] = v["max_column_percent"]
    row["known_fraction"] = m.known_rows(data)["fraction"]
    if queries:
        t = time.perf_counter()
        planned, lengths = 0, []
        for start, target in queries:
            try:
                trajectory = m.plan(start, target, **plan_options)
            except stragen.NoRouteError:
                continue
            planned += 1
            lengths.append(len(trajectory))
        row["plan_s"] = time.perf_counter() - t
        row["planned"] = planned
        row["plan_rows_mean"] = float(np.mean(lengths)) if lengths else float("nan")
    return row, m


def sweep(client, data, layout: stragen.Layout, grid, *, queries: Iterable = (),
          plan: Mapping[str, Any] | None = None, iterations: int | None = None) -> SweepResult:
    """Trains one map per grid point on the workers.

    ``grid`` is a dict of lists (every combination) or a list of dicts; each point's keys
    are ``stragen.train``'s arguments (``p``, ``zeta``, ``eta``, ``seed``,
    ``preserve_connectivity``, …) and ``prune`` (prune the map on ``data``: True/False).
    Each map is then validated on ``data`` (``iterations`` draws, default the map's I),
    its known fraction of ``data`` measured, and — given ``queries``, (start, target)
    pairs — planned with ``Map.plan(**plan)``. The data set is scattered once. Returns
    the table (the point's values; nodes, edges, components, e and e per group, the
    largest column error in %, the known fraction; planned, the mean rows of a plan; the
    seconds of each step on its worker) and every map — each identical to a local
    ``stragen.train`` with the same arguments."""
    _dask()
    import pandas as pd

    points = _points(grid)
    if not points:
        raise stragen.ParameterError("the grid has no point")
    data = _aligned(data)
    shared = client.scatter(data, broadcast=True, hash=False)
    queries = list(queries)
    futures = [
        client.submit(_sweep_point, shared, layout, point, iterations, queries, dict(plan or {}),
                      pure=False)
        for point in points
    ]
    done = _results_in_order(futures)
    return SweepResult(table=pd.DataFrame([row for row, _ in done]),
                       maps=[m for _, m in done])
