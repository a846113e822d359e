"""Figures of the Python package against the Rust calls beside it, in one process and run.

Run with `cargo xtask python --bench`. Prints medians and ratios, asserts nothing:
* `train` on the paper's simulation 1 (L = 1000, P = 1 %): `stragen.train` as a user calls
  it against what a Rust caller runs on its own rows, `TrainingSet::new` then
  `stragen_map::train` (timed inside the extension, no Python in the timed region);
  interleaved, one of each at a time;
* `plan` per query on the pruned simulation-1 map: `Map.plan` (a full-row query each way)
  against the pure-Rust `Planner::plan` with a planner made once;
* `plan_batch` of 1000 queries on all cores against the same 1000 planned one by one;
* the roadmap planner on a babbled Panda map: the first `Map.plan` (which builds the
  roadmap) against the second (which reuses it, as every later call does);
* `stragen.dask` on a `LocalCluster` of two worker processes (one thread each,
  `RAYON_NUM_THREADS=1`) against the local call on both cores, in the same run:
  10⁵ short queries and 2000 long ones by `stragen.dask.plan_batch`, a 16-point sweep
  against the same points trained one after another here, and the fixed costs a user
  sizes chunks by (a task's round trip, the map's scatter and unpickling, a
  trajectory's pickling).
"""

import os
import pathlib
import statistics
import time

import stragen
from stragen import _stragen


def median_seconds(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main():
    data, layout = stragen.generate("sequential", n=1000)
    stragen.train(data, layout, p=0.01)  # warm up
    # Interleaved, one of each at a time, so that both see the same machine.
    rust_times, py_times = [], []
    for _ in range(41):
        rust_times += _stragen._rust_train_seconds(data, layout, 0.01, 1)
        py_times.append(median_seconds(lambda: stragen.train(data, layout, p=0.01), 1))
    rust_train, py_train = statistics.median(rust_times), statistics.median(py_times)
    print(f"train, simulation 1: Python {py_train * 1e3:.3f} ms, Rust {rust_train * 1e3:.3f} ms "
          f"(median of 41): {py_train / rust_train:.3f}×")

    m = stragen.train(data, layout, p=0.01)
    m.prune(data, preserve_connectivity=True)
    pairs = [(data[(37 * i) % 1000], data[(101 * i + 500) % 1000]) for i in range(1000)]
    for planner, criterion in [("diffusion", None), ("optimal", "positions")]:
        rust = statistics.median(_stragen._rust_plan_seconds(m, pairs[:200], planner, criterion))
        ours = []
        for a, b in pairs[:200]:
            t = time.perf_counter()
            m.plan(a, b, planner=planner, criterion=criterion)
            ours.append(time.perf_counter() - t)
        py = statistics.median(ours)
        print(f"plan per query ({planner}): Python {py * 1e6:.1f} µs, Rust {rust * 1e6:.1f} µs "
              f"(median of 200): {py / rust:.3f}×")

    one = median_seconds(lambda: [m.plan(a, b) for a, b in pairs], 5)
    batch = median_seconds(lambda: m.plan_batch(pairs), 5)
    print(f"1000 queries (diffusion): one by one {one * 1e3:.1f} ms, plan_batch {batch * 1e3:.1f} ms "
          f"on {os.cpu_count()} cores (median of 5): {one / batch:.2f}× faster")

    panda = pathlib.Path(__file__).resolve().parents[2] / "fixtures/robots/panda/panda.urdf"
    # `cargo xtask roadmap`'s map: 40 000 babbled rows (a swing every 300), P = 3 %.
    rows, arm = stragen.generate_urdf(panda, mode="babble", n=40000, seed=0, period=300)
    m = stragen.train(rows, arm, p=0.03, zeta="angles", eta="angles")
    times = []
    for _ in range(3):
        t = time.perf_counter()
        m.plan(rows[0], rows[-1], planner="roadmap", criterion="angles")
        times.append(time.perf_counter() - t)
    print(f"roadmap planner on a babbled Panda map of {len(m)} nodes: first Map.plan "
          f"{times[0] * 1e3:.1f} ms (builds the roadmap), then {times[1] * 1e3:.2f} and "
          f"{times[2] * 1e3:.2f} ms (reused; kept roadmaps {m.roadmaps}): "
          f"{times[0] / times[2]:.0f}×")


def dask_figures():
    import pickle

    from distributed import Client, LocalCluster

    import stragen.dask as sd

    data, layout = stragen.generate("sequential", n=1000)
    m = stragen.train(data, layout, p=0.01)
    m.prune(data, preserve_connectivity=True)
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                           dashboard_address=None, env={"RAYON_NUM_THREADS": "1"},
                           silence_logs=40)
    with cluster, Client(cluster) as client:
        # Fixed costs.
        blob = m.to_bytes()
        unpickle = median_seconds(lambda: stragen.Map.from_bytes(blob), 21)
        scatter = median_seconds(lambda: client.scatter(m, broadcast=True, hash=False), 5)
        shared = client.scatter(m, broadcast=True, hash=False)
        trip = median_seconds(lambda: client.submit(len, shared, pure=False).result(), 51)
        t = m.plan(data[37], data[600], planner="optimal", criterion="angles")
        dump = median_seconds(lambda: pickle.dumps(t), 51)
        size = len(pickle.dumps(t))
        load = median_seconds(lambda: pickle.loads(pickle.dumps(t)), 51) - dump
        print(f"dask fixed costs: a task's round trip {trip * 1e3:.2f} ms; the map "
              f"({len(blob) / 1e3:.0f} kB) scattered to both workers {scatter * 1e3:.1f} ms, "
              f"unpickled {unpickle * 1e3:.2f} ms; a trajectory of {len(t)} rows × "
              f"{len(layout)} columns pickles to {size / 1e3:.0f} kB in {dump * 1e3:.2f} ms, "
              f"unpickles in {load * 1e3:.2f} ms (medians)")
        # Many short queries (rows a few apart: a few hops each), then long ones (a chain
        # map's plan visits most of its nodes).
        n = len(data)
        short = [(data[(7 * i) % n], data[(7 * i + 3) % n]) for i in range(100_000)]
        long = [(data[(37 * i) % n], data[(101 * i + n // 2) % n]) for i in range(2000)]
        for name, pairs, chunk in [("short", short, 5000), ("long", long, 100)]:
            sd.plan_batch(client, m, pairs[:2 * chunk], chunk_size=chunk)  # warm up
            local, cluster_times = [], []
            for _ in range(3):  # interleaved
                t0 = time.perf_counter()
                ours = m.plan_batch(pairs)
                local.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                theirs = sd.plan_batch(client, m, pairs, chunk_size=chunk)
                cluster_times.append(time.perf_counter() - t0)
            rows = sum(len(x) for x in ours) / len(ours)
            assert all(a == b for a, b in zip(ours, theirs))
            lo, cl = statistics.median(local), statistics.median(cluster_times)
            print(f"dask plan_batch, {len(pairs)} {name} queries ({rows:.0f} rows a plan, chunks "
                  f"of {chunk}): local plan_batch on {os.cpu_count()} cores {lo:.2f} s, 2 workers "
                  f"{cl:.2f} s (median of 3): {cl / lo:.2f}×")
        # A 16-point sweep against the same points one after another here.
        grid = {"p": [0.01, 0.02, 0.03, 0.05], "seed": [0, 1, 2, 3], "prune": [True]}
        points = sd._points(grid)
        t0 = time.perf_counter()
        for point in points:
            sd._sweep_point(data, layout, point, None, [], {})
        here = time.perf_counter() - t0
        t0 = time.perf_counter()
        sd.sweep(client, data, layout, grid)
        there = time.perf_counter() - t0
        print(f"dask sweep of {len(points)} points (train, prune, validate, known fraction; "
              f"L = 1000): a local loop {here:.2f} s, 2 workers {there:.2f} s: "
              f"{here / there:.2f}× faster")


if __name__ == "__main__":
    main()
    dask_figures()
