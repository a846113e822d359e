"""`stragen.dask` on a real local cluster: two worker processes, one thread each
(`distributed.LocalCluster`), every result equal to the local call's, and a batch that
completes, equal, after a worker process is killed in the middle of it."""

import os
import pathlib
import signal
import threading
import time

import numpy as np
import pytest
import stragen
import stragen.dask as sd
from distributed import Client, LocalCluster

from conftest import ROOT, cli

PANDA = ROOT / "fixtures/robots/panda/panda.urdf"


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                           dashboard_address=None, env={"RAYON_NUM_THREADS": "1"})
    with cluster, Client(cluster) as c:
        yield c


def same_trajectories(ours, theirs):
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert np.array_equal(a.nodes, b.nodes)
        assert np.array_equal(a.rows, b.rows)
        assert a.costs == b.costs
        assert a == b


def pairs_of(data, count):
    n = len(data)
    return [(data[(37 * i) % n], data[(101 * i + n // 2) % n]) for i in range(count)]


def test_trajectories_and_layouts_pickle_exactly(pruned, sim1):
    import pickle

    _, data, layout = sim1
    t = pruned.plan(data[3], data[900], planner="optimal", criterion="angles")
    back = pickle.loads(pickle.dumps(t))
    assert back == t and np.array_equal(back.rows, t.rows) and back.costs == t.costs
    assert pickle.loads(pickle.dumps(layout)) == layout


@pytest.mark.parametrize("planner,criterion", [("diffusion", None), ("optimal", "angles"),
                                               ("roadmap", "angles")])
def test_plan_batch_equals_the_local_batch(client, pruned, sim1, planner, criterion):
    _, data, _ = sim1
    pairs = pairs_of(data, 300)
    local = pruned.plan_batch(pairs, planner=planner, criterion=criterion)
    ours = sd.plan_batch(client, pruned, pairs, chunk_size=70, planner=planner,
                         criterion=criterion)
    same_trajectories(ours, local)


def test_plan_batch_raises_the_first_pairs_error(client):
    data, layout = stragen.generate("parallel", n=2000)
    m = stragen.train(data, layout, p=0.003)
    m.prune(data)  # the paper's rule cuts this map into pieces
    labels, count = m.components()
    assert count > 1
    nodes = m.nodes
    a, b = nodes[np.argmax(labels == 0)], nodes[np.argmax(labels == 1)]
    pairs = pairs_of(data, 10) + [(a, b)] + pairs_of(data, 200)
    with pytest.raises(stragen.NoRouteError) as local:
        m.plan_batch(pairs)
    with pytest.raises(stragen.NoRouteError) as ours:
        sd.plan_batch(client, m, pairs, chunk_size=7)
    assert str(ours.value) == str(local.value)
    # The error's fields cross the process boundary with it.
    assert ours.value.start_component == local.value.start_component
    assert ours.value.target_component == local.value.target_component


def test_generate_is_the_local_data_set_bit_for_bit(client):
    rows, layout = sd.generate(client, "sequential", n=2500, seed=3, chunk_rows=700)
    local, local_layout = stragen.generate("sequential", n=2500, seed=3)
    assert layout == local_layout
    assert rows.chunks[0] == (700, 700, 700, 400)
    assert rows.compute().tobytes() == local.tobytes()
    rows, layout = sd.generate(client, PANDA, n=1500, seed=5, chunk_rows=400, mode="babble",
                               period=100)
    local, local_layout = stragen.generate_urdf(PANDA, n=1500, seed=5, mode="babble", period=100)
    assert layout == local_layout
    assert rows.compute().tobytes() == local.tobytes()


def test_collision_free_sets_are_not_made_in_parts(client):
    with pytest.raises(stragen.ParameterError, match="cannot make collision_free data in parts"):
        sd.generate(client, PANDA, n=100, collision_free=True)


def test_parts_of_a_data_set_are_its_rows():
    whole, _ = stragen.generate("parallel", n=900, seed=1)
    part, _ = stragen.generate("parallel", n=900, seed=1, start=250, stop=610)
    assert part.tobytes() == whole[250:610].tobytes()
    with pytest.raises(stragen.ParameterError, match="stop=901 is beyond"):
        stragen.generate("parallel", n=900, stop=901)
    with pytest.raises(stragen.ParameterError, match="start=5 is after stop=4"):
        stragen.generate("parallel", n=900, start=5, stop=4)


def test_write_csv_equals_the_cli_file_byte_for_byte(client, tmp_path):
    cli("generate", "--mode", "sequential", "-n", "2500", "--seed", "3", "-o", "cli.csv",
        cwd=tmp_path)
    rows, layout = sd.generate(client, "sequential", n=2500, seed=3, chunk_rows=600)
    written = sd.write_csv(rows, layout, tmp_path / "dask.csv", client=client, ahead=2)
    assert pathlib.Path(written) == tmp_path / "dask.layout.json"
    assert (tmp_path / "dask.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "dask.layout.json").read_bytes() == (tmp_path / "cli.layout.json").read_bytes()
    cli("generate", "--urdf", PANDA, "--mode", "babble", "-n", "1200", "--seed", "2", "-o", "arm.csv",
        cwd=tmp_path)
    rows, layout = sd.generate(client, PANDA, n=1200, seed=2, chunk_rows=500)
    sd.write_csv(rows, layout, tmp_path / "arm-dask.csv", client=client)
    assert (tmp_path / "arm-dask.csv").read_bytes() == (tmp_path / "arm.csv").read_bytes()


def test_a_failed_write_keeps_the_old_file(client, tmp_path):
    old = tmp_path / "d.csv"
    old.write_text("old\n")
    rows, layout = sd.generate(client, "sequential", n=600, chunk_rows=200)
    with pytest.raises(stragen.DataError, match="not rows of the layout"):
        sd.write_csv(rows[:, :3], layout, old, client=client)
    bad = rows.map_blocks(lambda b: b * np.nan, dtype=np.float64)
    with pytest.raises(stragen.DataError, match="not a finite number"):
        sd.write_csv(bad, layout, old, client=client)
    assert old.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.csv"]


def test_validate_in_parts_equals_the_local_figures(client, pruned, sim1):
    _, data, _ = sim1
    local = pruned.validate(data, iterations=4000)
    ours = sd.validate(client, pruned, data, iterations=4000, chunk_rows=333)
    assert ours["iterations"] == local["iterations"] == 4000
    assert ours["max_column_percent"] == local["max_column_percent"]
    assert ours["max_column"] == local["max_column"]
    assert ours["error"] == pytest.approx(local["error"], rel=1e-12)
    for a, b in zip(ours["columns"], local["columns"]):
        assert a["name"] == b["name"] and a["max_percent"] == b["max_percent"]
        assert a["mean_percent"] == pytest.approx(b["mean_percent"], rel=1e-12, abs=1e-300)
    for a, b in zip(ours["groups"], local["groups"]):
        assert a["mean_error"] == pytest.approx(b["mean_error"], rel=1e-12)
        assert a["max_column_percent"] == b["max_column_percent"]
    # Data made on the workers (its parts arrive over the network, possibly unaligned).
    rows, _ = sd.generate(client, "sequential", n=1000, chunk_rows=300)
    again = sd.validate(client, pruned, rows, iterations=4000)
    assert again["max_column_percent"] == local["max_column_percent"]
    assert again["error"] == pytest.approx(local["error"], rel=1e-12)


def test_sweep_maps_equal_local_trainings(client, sim1):
    _, data, layout = sim1
    grid = {"p": [0.01, 0.03], "seed": [0, 1], "prune": [True]}
    queries = pairs_of(data, 5)
    result = sd.sweep(client, data, layout, grid, queries=queries,
                      plan={"planner": "optimal", "criterion": "angles"}, iterations=2000)
    table = result.table
    assert list(table["p"]) == [0.01, 0.01, 0.03, 0.03]
    assert list(table["seed"]) == [0, 1, 0, 1]
    for (_, row), m in zip(table.iterrows(), result.maps):
        local = stragen.train(data, layout, p=row["p"], seed=int(row["seed"]))
        local.prune(data)
        assert m.to_bytes() == local.to_bytes()
        assert row["nodes"] == len(local)
        assert row["e"] == local.validate(data, iterations=2000)["error"]
        assert row["known_fraction"] == local.known_rows(data)["fraction"]
        assert row["planned"] == 5
    assert set(table.columns) >= {"nodes", "edges", "components", "e", "e_positions",
                                  "known_fraction", "train_s", "plan_rows_mean"}
    assert result.best("e") is result.maps[int(table["e"].to_numpy().argmin())]


def test_a_batch_survives_a_killed_worker(client, pruned, sim1):
    """A worker process is killed (SIGKILL) while the batch runs: Dask runs its tasks
    again elsewhere (they are pure) and the batch equals the local one."""
    _, data, _ = sim1
    pairs = pairs_of(data, 2000)
    local = pruned.plan_batch(pairs, planner="optimal", criterion="angles")
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    killed = threading.Event()

    def kill_when_busy():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if any(client.processing().values()):
                time.sleep(0.2)
                os.kill(victim, signal.SIGKILL)
                killed.set()
                return
            time.sleep(0.01)

    killer = threading.Thread(target=kill_when_busy)
    killer.start()
    ours = sd.plan_batch(client, pruned, pairs, chunk_size=100, planner="optimal",
                         criterion="angles")
    finished = killed.is_set()
    killer.join()
    assert finished, "the worker was killed while the batch ran"
    same_trajectories(ours, local)
    # The nanny brings a new worker process up; the cluster has two again.
    client.wait_for_workers(2, timeout=60)
    assert victim not in client.run(os.getpid).values()


def test_an_unaligned_array_is_read_as_any_other(sim1):
    """Arrays unpickled from a network buffer (as Dask's workers receive them) may be
    C-ordered but not aligned: they train, plan and validate as their aligned copy."""
    _, data, layout = sim1
    raw = bytearray(data.nbytes + 1)
    unaligned = np.frombuffer(raw, dtype=np.float64, offset=1, count=data.size).reshape(data.shape)
    unaligned[:] = data
    assert not unaligned.flags["ALIGNED"] and unaligned.flags["C_CONTIGUOUS"]
    a = stragen.train(unaligned, layout, p=0.01)
    assert a.to_bytes() == stragen.train(data, layout, p=0.01).to_bytes()
    assert a.validate(unaligned, iterations=500) == a.validate(data, iterations=500)
    # The validation's draws from unaligned η columns are those of the aligned ones.
    from stragen import _stragen

    first, end = _stragen._eta_columns(a)
    lo, hi = list(data.min(axis=0)), list(data.max(axis=0))
    eta = np.ascontiguousarray(data[:, first:end])
    raw = bytearray(eta.nbytes + 1)
    odd = np.frombuffer(raw, dtype=np.float64, offset=1, count=eta.size).reshape(eta.shape)
    odd[:] = eta
    assert not odd.flags["ALIGNED"]
    assert np.array_equal(_stragen._validation_draws(a, odd, lo, hi, 700),
                          _stragen._validation_draws(a, eta, lo, hi, 700))
