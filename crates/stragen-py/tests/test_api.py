"""The rest of the API: layouts, DataFrames, arrays out, files, pickling across processes,
URDF data."""

import multiprocessing
import pathlib
import pickle

import numpy as np
import pandas as pd
import pytest
import stragen
from conftest import cli

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_layout_from_a_dict(tmp_path):
    layout = stragen.Layout({"positions": {"tip": [("x", "m"), ("y", "m")]}, "angles": {"arm": ["q1", "q2"]}})
    assert layout.columns == ["x", "y", "q1", "q2"]
    assert layout.units == ["m", "m", "", ""]
    assert layout.groups == ["positions", "angles"] and len(layout) == 4
    assert layout.group_columns("angles") == ["q1", "q2"]
    (tmp_path / "l.json").write_text(layout.to_json())
    assert stragen.Layout.from_json(tmp_path / "l.json") == layout  # a round trip through JSON
    assert layout.group_columns(2) == layout.group_columns("2") == ["q1", "q2"]
    rows = np.array([[np.cos(t), np.sin(t), t, 2 * t] for t in np.linspace(0, 3, 400)])
    m = stragen.train(rows, layout, p=0.05)
    assert len(m) > 10 and m.nodes.shape == (len(m), 4)


def test_a_dataframe_trains_the_same_map_as_the_array(sim1):
    _, data, layout = sim1
    frame = pd.DataFrame(data, columns=layout.columns)
    shuffled = frame[list(reversed(layout.columns))]  # columns found by name
    assert stragen.train(shuffled, layout).to_bytes() == stragen.train(data, layout).to_bytes()


def test_a_recordings_extra_columns_are_left_out_on_request(sim1, tmp_path):
    folder, data, layout = sim1
    frame = pd.DataFrame(data, columns=layout.columns)
    frame.insert(0, "timestamp", np.arange(len(frame)) * 0.01)
    frame["gripper"] = np.where(np.arange(len(frame)) % 2 == 0, "open", "closed")
    with pytest.raises(stragen.DataError) as e:
        stragen.train(frame, layout)
    assert e.value.column == "timestamp" and 'extra="ignore"' in str(e.value)
    with pytest.warns(UserWarning, match="2 column\\(s\\) not in the layout left out: timestamp, gripper"):
        m = stragen.train(frame, layout, extra="ignore")
    assert m.to_bytes() == stragen.train(data, layout).to_bytes()
    # read_csv the same: the file's other columns, whatever they hold, left out.
    path = tmp_path / "rec.csv"
    frame.to_csv(path, index=False)
    with pytest.raises(stragen.DataError, match="not in the layout"):
        stragen.read_csv(path, layout)
    with pytest.warns(UserWarning, match="rec.csv: 2 column"):
        rows = stragen.read_csv(path, layout, extra="ignore")
    assert np.array_equal(rows, data)
    with pytest.raises(ValueError, match="extra must be"):
        stragen.read_csv(path, layout, extra="drop")


def test_a_map_keeps_learning_as_the_cli_continues_it(sim1, tmp_path):
    folder, data, layout = sim1
    m = stragen.train(data, layout, p=0.02)
    m.save(tmp_path / "m.stragen")
    more = data.copy()
    more[0, 0] += 0.5  # one row beyond the map's range
    np.savetxt(tmp_path / "more.csv", more, delimiter=",", header=",".join(layout.columns), comments="")
    # train_more is `stragen train --map`: the same map, bit for bit.
    cli("train", "--map", "m.stragen", "--data", "more.csv", "-o", "m2.stragen", cwd=tmp_path)
    copy = stragen.load(tmp_path / "m.stragen")
    with pytest.warns(UserWarning, match="1 of 1000 rows lie outside the range the map was trained on"):
        report = copy.train_more(more)
    assert report["rows_clamped"] == 1 and report["iterations"] == 3000
    assert report["nodes"] >= report["nodes_before"] == len(m)
    assert copy.to_bytes() == stragen.load(tmp_path / "m2.stragen").to_bytes()
    with pytest.raises(stragen.DataError, match="strict"):
        stragen.load(tmp_path / "m.stragen").train_more(more, strict=True)
    # learn: one step per row, in order; a row far from every node inserts one.
    before = len(m)
    far = data[:1].copy()
    far[0, :] = data.max(axis=0) + 1.0
    assert m.learn(far) == 1 and len(m) == before + 1
    assert m.learn(data[:5]) >= 0


def test_arrays_out(pruned):
    nodes, edges = pruned.nodes, pruned.edges
    assert nodes.shape == (len(pruned), 55) and nodes.dtype == np.float64
    assert edges.shape[1] == 2 and edges.max() < len(pruned)
    labels, count = pruned.components()
    assert count == 1 and labels.shape == (len(pruned),)
    # Normalized: [0, 1] over the data, give or take the training noise (0.001).
    w = pruned.normalized_nodes
    assert ((w >= -0.01) & (w <= 1.01)).all()
    info = pruned.inspect()
    assert info["nodes"] == len(pruned) and info["pruned"]["mode"] == "preserve_connectivity"


def test_save_load_bytes(pruned, tmp_path):
    pruned.save(tmp_path / "m.stragen")
    assert stragen.load(tmp_path / "m.stragen").to_bytes() == pruned.to_bytes()
    assert stragen.Map.from_bytes(pruned.to_bytes()).to_bytes() == pruned.to_bytes()


def test_the_planner_and_its_roadmap_are_kept_between_calls(sim1):
    _, data, layout = sim1
    m = stragen.train(data, layout, p=0.01)
    m.prune(data, preserve_connectivity=True)
    assert m.roadmaps == []
    first = m.plan(data[0], data[-1], planner="roadmap", criterion="angles", k=6)
    assert m.roadmaps == [6]
    second = m.plan(data[0], data[-1], planner="roadmap", criterion="angles", k=6)
    m.plan_batch([(data[0], data[-1])] * 4, planner="roadmap", criterion="angles", k=6)
    assert m.roadmaps == [6], "the second call and the batch reuse the roadmap"
    assert list(first.nodes) == list(second.nodes)
    m.plan(data[0], data[-1], planner="roadmap", criterion="angles", k=3)
    assert m.roadmaps == [6, 3]
    m.prune(data)  # the map changes: its roadmaps go with it
    assert m.roadmaps == []


def _plan(args):
    m, a, b = args
    return list(m.plan(a, b, planner="optimal", criterion="angles").nodes)


def test_pickled_maps_plan_the_same_in_a_pool_of_two(pruned, sim1):
    _, data, _ = sim1
    assert pickle.loads(pickle.dumps(pruned)).to_bytes() == pruned.to_bytes()
    jobs = [(pruned, data[i], data[j]) for i, j in [(0, 999), (100, 900), (999, 0), (250, 750)]]
    local = [_plan(j) for j in jobs]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        assert pool.map(_plan, jobs) == local


def test_data_from_a_urdf():
    data, layout = stragen.generate_urdf(ROOT / "fixtures/robots/panda/panda.urdf", mode="babble", n=500, seed=3)
    assert data.shape == (500, len(layout)) and "panda_joint1" in layout.columns
    m = stragen.train(data, layout, p=0.05, zeta="angles", eta="angles")
    t = m.plan(data[0], data[-1], planner="roadmap", criterion="angles", shortcut=True)
    assert t.rows.shape[1] == len(layout)


def test_a_sub_chain_of_a_big_robot_from_its_full_urdf():
    pr2 = ROOT / "fixtures/robots/pr2/pr2.urdf"
    chain = ("torso_lift_link", "r_gripper_tool_frame")
    data, layout = stragen.generate_urdf(pr2, mode="babble", n=300, seed=2, chain=chain,
                                         hold={"torso_lift_joint": 0.2})
    arm = ["r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint",
           "r_elbow_flex_joint", "r_forearm_roll_joint", "r_wrist_flex_joint", "r_wrist_roll_joint"]
    assert layout.columns[3:10] == arm and data.shape == (300, 17)
    # The same rows by naming the joints (and the tip), as `generate --joints` does.
    named, _ = stragen.generate_urdf(pr2, tips=[chain[1]], mode="babble", n=300, seed=2, joints=arm,
                                     hold={"torso_lift_joint": 0.2})
    assert (named == data).all()
    # A plan on its map: rows of the robot with the torso where the data held it.
    m = stragen.train(data, layout, p=0.05, zeta="angles", eta="angles")
    t = m.plan(data[0], data[-1], planner="optimal", criterion="angles")
    assert np.allclose(t.rows[0], data[0], rtol=1e-9, atol=1e-12)
    for kwargs, parameter in [
        (dict(joints=["r_elbow"]), "joints"),
        (dict(joints=arm, hold={"r_elbow_flex_joint": 0.0}), "hold"),
        (dict(hold={"torso_lift_joint": 2.0}), "hold"),
        (dict(chain=("r_gripper_tool_frame", "torso_lift_link")), "chain"),
        (dict(chain=chain, joints=arm), "chain"),
    ]:
        with pytest.raises(stragen.ParameterError) as e:
            stragen.generate_urdf(pr2, n=10, **kwargs)
        assert e.value.parameter == parameter, (kwargs, str(e.value))


def test_long_calls_release_the_gil(sim1, pruned):
    # A Python thread keeps counting while training and batch planning run.
    import threading

    _, data, layout = sim1
    counter = {"n": 0, "stop": False}

    def count():
        while not counter["stop"]:
            counter["n"] += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        for call in (lambda: stragen.train(data, layout, p=0.005),
                     lambda: pruned.plan_batch([(data[0], data[-1])] * 200)):
            before = counter["n"]
            call()
            assert counter["n"] > before + 1000, "the thread ran during the call"
    finally:
        counter["stop"] = True
        thread.join()


def test_unknown_motion_strict_and_tolerance():
    """Two clusters on a line, five samples across the gap: the roadmap plan crosses it
    on the map's edges (data hops), says how far outside the known set it travels, is
    refused with strict=True, and is all known with ten thresholds of tolerance."""
    layout = stragen.Layout({"pos": {"a": [("x", "m")]}})
    rows = np.concatenate([np.linspace(0, 0.1, 300), 0.1 + 0.8 * np.arange(1, 6) / 6, np.linspace(0.9, 1.0, 300)])
    m = stragen.train(rows[:, None], layout, p=0.02)
    t = m.plan({"x": 0.05}, {"x": 0.95}, planner="roadmap", k=4)
    assert 0.5 < t.unknown["length"] < 0.8 and t.unknown["worst"] > 1
    assert "data" in t.hop_kinds and any("outside the states the map knows" in w for w in t.warnings)
    with pytest.raises(stragen.StragenError, match="no path of known segments"):
        m.plan({"x": 0.05}, {"x": 0.95}, planner="roadmap", k=4, strict=True)
    wide = m.plan({"x": 0.05}, {"x": 0.95}, planner="roadmap", k=4, tolerance=10, strict=True)
    assert wide.unknown["length"] == 0 and set(wide.hop_kinds) == {"known"}
    with pytest.raises(stragen.ParameterError, match="tolerance"):
        m.plan({"x": 0.05}, {"x": 0.95}, planner="roadmap", tolerance=0)
    assert m.plan({"x": 0.05}, {"x": 0.95}).unknown is None  # diffusion: not measured


def test_smoothing_modes():
    """An L of babbled-like samples: smooth=True (length) and "corners" shorten the
    roadmap plan inside the known set, keep its ends, and say what they did; "corners"
    never adds a corner; an unknown mode is a ParameterError-like StragenError."""
    layout = stragen.Layout({"pos": {"xy": [("x", "m"), ("y", "m")]}})
    s = np.linspace(0, 1, 2000)
    rows = np.concatenate([np.c_[s, np.zeros_like(s)], np.c_[np.ones_like(s), s]])
    m = stragen.train(rows, layout, p=0.05)
    a, b = {"x": 0.0, "y": 0.0}, {"x": 1.0, "y": 1.0}
    plain = m.plan(a, b, planner="roadmap", shortcut=True)
    assert plain.smoothing is None and "via" not in plain.row_kinds
    for smooth, mode in [(True, "length"), ("length", "length"), ("corners", "corners")]:
        t = m.plan(a, b, planner="roadmap", shortcut=True, smooth=smooth)
        assert t.smoothing["mode"] == mode
        assert t.smoothing["after"] < t.smoothing["before"]
        assert t.row_kinds.count("via") == t.smoothing["vias"]
        assert np.allclose(t.rows[0], plain.rows[0]) and np.allclose(t.rows[-1], plain.rows[-1])
        if mode == "corners":
            corners = t.row_kinds.count("via") + t.row_kinds.count("node")
            assert corners <= plain.row_kinds.count("node")
    with pytest.raises(stragen.StragenError, match="unknown smoothing mode `round`"):
        m.plan(a, b, planner="roadmap", smooth="round")
    with pytest.raises(TypeError, match="smooth"):
        m.plan(a, b, planner="roadmap", smooth=3)
