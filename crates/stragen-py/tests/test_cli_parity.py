"""The package and the `stragen` command give the same results: maps to the byte, plans
and completions to the bit."""

import json

import numpy as np
import stragen
from conftest import cli


def test_generate_equals_the_cli_csv(sim1):
    _, data, layout = sim1
    ours, our_layout = stragen.generate("sequential", n=1000)
    assert our_layout == layout
    assert ours.dtype == np.float64 and ours.flags["C_CONTIGUOUS"]
    assert np.array_equal(ours, data)


def test_train_gives_the_cli_map_bytes(sim1):
    d, data, layout = sim1
    for extra, kwargs in [
        ([], {}),
        (["--p", "0.02", "--zeta", "angles", "--eta", "angles", "--seed", "7", "--noise", "0.002"],
         dict(p=0.02, zeta="angles", eta="angles", seed=7, noise=0.002)),
    ]:
        cli("train", "--data", "sim1.csv", "--layout", "sim1.layout.json", "-o", "cli.stragen", *extra, cwd=d)
        kwargs.setdefault("p", 0.01)
        m = stragen.train(data, layout, **kwargs)
        assert m.to_bytes() == (d / "cli.stragen").read_bytes(), kwargs
        # Pruning too.
        cli("prune", "--map", "cli.stragen", "--data", "sim1.csv", "--preserve-connectivity", cwd=d)
        report = m.prune(data, preserve_connectivity=True)
        assert m.to_bytes() == (d / "cli.stragen").read_bytes()
        assert report == json.loads(cli("inspect", "--map", "cli.stragen", "--json", cwd=d))["pruned"]
        assert m.inspect() == json.loads(cli("inspect", "--map", "cli.stragen", "--json", cwd=d))


def test_plans_and_completions_equal_the_cli(sim1, pruned, tmp_path):
    d, data, layout = sim1
    pruned.save(tmp_path / "m.stragen")
    for planner, criterion in [("diffusion", None), ("optimal", "angles"), ("roadmap", "positions")]:
        extra = [] if criterion is None else ["--criterion", criterion]
        cli("plan", "--map", "m.stragen", "--from", "B.theta2=1.4,C.theta2=1.4", "--to", "B.theta2=0,C.theta2=0",
            "--planner", planner, *extra, "--json", "t.json", "-o", "t.csv", cwd=tmp_path)
        theirs = json.loads((tmp_path / "t.json").read_text())
        t = pruned.plan({"B.theta2": 1.4, "C.theta2": 1.4}, {"B.theta2": 0.0, "C.theta2": 0.0},
                        planner=planner, criterion=criterion)
        assert list(t.nodes) == theirs["nodes"]
        assert np.array_equal(t.rows, np.array(theirs["rows"]))
        assert t.costs == {c["group"]: c["normalized"] for c in theirs["costs"]}
        t.to_csv(tmp_path / "ours.csv")
        assert (tmp_path / "ours.csv").read_text() == (tmp_path / "t.csv").read_text()
    cli("complete", "--map", "m.stragen", "--query", "B.x=0.05,B.y=0.026,B.z=-0.05", "-o", "c.csv", cwd=tmp_path)
    header, values = (tmp_path / "c.csv").read_text().splitlines()
    ours = pruned.complete({"B.x": 0.05, "B.y": 0.026, "B.z": -0.05})
    assert list(ours) == header.split(",")
    assert list(ours.values()) == [float(v) for v in values.split(",")]


def test_a_full_row_query_and_plan_batch(pruned, sim1):
    _, data, _ = sim1
    t = pruned.plan(data[0], data[-1])
    # Full data rows give every joint: the trajectory begins and ends at them exactly,
    # each joined to its node; between, one row per node. Every row is the hand's model.
    kinds = t.row_kinds
    assert t.hops > 100 and kinds.count("node") == t.hops + 1 and t.rows.shape == (len(kinds), 55)
    assert kinds[0] == "start" and kinds[-1] == "target"
    assert np.array_equal(t.rows[0], data[0]) and np.array_equal(t.rows[-1], data[-1])
    assert t.robot == "the Kanguera hand" and len(t.computed_columns) == 55 - 16
    assert t.start["exact"] and t.start["known"]["known"]
    pairs = [(data[i], data[j]) for i, j in [(0, 999), (10, 500), (700, 20), (3, 4)]]
    batch = pruned.plan_batch(pairs, planner="optimal", criterion="torques")
    one = [pruned.plan(a, b, planner="optimal", criterion="torques") for a, b in pairs]
    assert [list(b.nodes) for b in batch] == [list(o.nodes) for o in one]


def test_motor_angles_equal_the_cli(sim1, pruned, tmp_path):
    d, data, _ = sim1
    pruned.save(tmp_path / "m.stragen")
    cli("plan", "--map", str(tmp_path / "m.stragen"), "--from", "B.theta2=1.4", "--to", "B.theta2=0",
        "--motors", str(tmp_path / "motors.csv"), cwd=d)
    t = pruned.plan({"B.theta2": 1.4}, {"B.theta2": 0.0})
    motors = t.motor_angles()
    assert motors.shape == (len(t), 16) and len(t.motor_columns) == 16
    lines = (tmp_path / "motors.csv").read_text().splitlines()
    assert lines[0].split(",") == ["step", *t.motor_columns]
    cli_rows = np.array([[float(x) for x in line.split(",")[1:]] for line in lines[1:]])
    assert np.array_equal(cli_rows, motors)
