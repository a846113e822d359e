"""`stragen import` on recordings written by software that is not ours.

rosbags (pure Python, not a ROS install) writes rosbag2 recordings of
sensor_msgs/msg/JointState in both storages, MCAP and SQLite3; the `mcap` package's own
writer adds a zstd-chunked MCAP file. The binary ($STRAGEN_BIN) imports each, and its CSV
must hold every message's positions (and efforts) by joint name, whatever the order the
joints come in; joints missing from a message keep their last value; a cut-off file is one
clear error naming the byte where it ends, and leaves no file behind. With the Panda's URDF,
the tips and torques must be Pinocchio's. ROS 1 bags (rosbags' writer, every compression)
must import to the CSV their conversion to rosbag2 by `rosbags-convert` imports to.
"""

import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pinocchio as pin
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("STRAGEN_BIN", str(ROOT / "target/release/stragen"))
PANDA = ROOT / "fixtures/robots/panda/panda.urdf"
TS = get_typestore(Stores.ROS2_HUMBLE)
JointState = TS.types["sensor_msgs/msg/JointState"]
Header = TS.types["std_msgs/msg/Header"]
Time = TS.types["builtin_interfaces/msg/Time"]
JOINTS = [f"panda_joint{k}" for k in range(1, 8)]


def message(t_ns, names, positions, efforts=None):
    return JointState(
        header=Header(stamp=Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000), frame_id=""),
        name=list(names),
        position=np.array(positions, dtype=np.float64),
        velocity=np.array([], dtype=np.float64),
        effort=np.array(efforts if efforts is not None else [], dtype=np.float64),
    )


def seeded_states(n, seed=0):
    rng = np.random.default_rng(seed)
    lower = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
    upper = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
    return lower + (upper - lower) * rng.random((n, 7)), rng.normal(size=(n, 7))


def write_bag(folder, storage, msgs, topic="/joint_states", other=True):
    with Writer(folder, version=8, storage_plugin=storage) as writer:
        conn = writer.add_connection(topic, JointState.__msgtype__, typestore=TS)
        if other:
            # Another topic, of another type: read past, never taken.
            odom = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=TS)
            writer.write(odom, 1, TS.serialize_cdr(TS.types["std_msgs/msg/String"](data="hi"), "std_msgs/msg/String"))
        for t, m in msgs:
            writer.write(conn, t, TS.serialize_cdr(m, JointState.__msgtype__))
    files = sorted(p for p in folder.iterdir() if p.suffix in (".mcap", ".db3"))
    assert len(files) == 1
    return files[0]


def run(*args):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=120)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=np.float64)


@pytest.mark.parametrize("storage", [StoragePlugin.MCAP, StoragePlugin.SQLITE3], ids=["mcap", "sqlite3"])
def test_every_message_by_joint_name_in_any_order(tmp_path, storage):
    q, effort = seeded_states(300)
    rng = np.random.default_rng(1)
    msgs = []
    for k in range(len(q)):
        order = rng.permutation(7)  # every message its own joint order
        t = 1_700_000_000_000_000_000 + k * 10_000_000
        msgs.append((t, message(t, [JOINTS[i] for i in order], q[k, order], effort[k, order])))
    bag = write_bag(tmp_path / "bag", storage, msgs)
    # The folder and its one file read the same.
    for source in (tmp_path / "bag", bag):
        out = tmp_path / f"{source.name}.csv"
        r = run("import", "--bag", source, "--topic", "/joint_states", "-o", out)
        assert r.returncode == 0, r.stderr
        header, rows = read_csv(out)
        # The columns in the order the joints first appear: the first message's.
        first = msgs[0][1].name
        assert header == first + [f"{j}.effort" for j in first]
        assert rows.shape == (300, 14)
        by_name = [JOINTS.index(j) for j in first]
        assert np.array_equal(rows[:, :7], q[:, by_name]) and np.array_equal(rows[:, 7:], effort[:, by_name])
        layout = json.loads((tmp_path / f"{source.name}.layout.json").read_text())
        assert [g["name"] for g in layout["groups"]] == ["angles", "efforts"]
    # --joints orders (and picks) the columns.
    r = run("import", "--bag", bag, "--joints", ",".join(JOINTS[:3]), "-o", tmp_path / "three.csv")
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(tmp_path / "three.csv")
    assert header == JOINTS[:3] + [f"{j}.effort" for j in JOINTS[:3]]
    assert np.array_equal(rows[:, :3], q[:, :3]) and np.array_equal(rows[:, 3:], effort[:, :3])


def test_missing_joints_keep_their_last_value_and_early_messages_are_left_out(tmp_path):
    q, _ = seeded_states(50, seed=2)
    msgs = []
    for k in range(50):
        t = (k + 1) * 1_000_000
        # Message 0 lacks joint 7; from message 10 on, every third one lacks joints 1 and 2.
        keep = [i for i in range(7) if not (k == 0 and i == 6) and not (k >= 10 and k % 3 == 0 and i < 2)]
        msgs.append((t, message(t, [JOINTS[i] for i in keep], q[k, keep])))
    bag = write_bag(tmp_path / "bag", StoragePlugin.MCAP, msgs)
    out = tmp_path / "m.csv"
    r = run("import", "--bag", bag, "-o", out)
    assert r.returncode == 0, r.stderr
    assert "the first 1 messages left out" in r.stderr
    header, rows = read_csv(out)
    assert header == JOINTS and rows.shape == (49, 7)
    expected = q[1:].copy()
    for k in range(10, 50):
        if k % 3 == 0:
            expected[k - 1, :2] = expected[k - 2, :2]
    assert np.array_equal(rows, expected)
    # Resampled at 2 kHz: rows 0.5 ms apart, each the straight line between messages.
    r = run("import", "--bag", bag, "--rate", "2000", "-o", tmp_path / "r.csv")
    assert r.returncode == 0, r.stderr
    _, resampled = read_csv(tmp_path / "r.csv")
    assert resampled.shape == (97, 7)
    assert np.array_equal(resampled[::2], expected)
    assert np.allclose(resampled[1::2], 0.5 * (expected[:-1] + expected[1:]), rtol=0, atol=1e-15)


def test_a_zstd_chunked_mcap_of_the_mcap_writer(tmp_path):
    """The mcap package's own writer, zstd chunks (the default), the ROS 2 profile."""
    from mcap.writer import CompressionType
    from mcap.writer import Writer as McapWriter

    q, _ = seeded_states(120, seed=3)
    path = tmp_path / "z.mcap"
    with open(path, "wb") as f:
        w = McapWriter(f, compression=CompressionType.ZSTD, chunk_size=2048)
        w.start(profile="ros2", library="mcap-python")
        schema = w.register_schema(name=JointState.__msgtype__, encoding="ros2msg",
                                   data=b"std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort")
        channel = w.register_channel(topic="/arm/joint_states", message_encoding="cdr", schema_id=schema)
        for k in range(len(q)):
            t = 5_000_000_000 + k * 1_000_000
            data = TS.serialize_cdr(message(t, JOINTS, q[k]), JointState.__msgtype__)
            w.add_message(channel_id=channel, log_time=t, publish_time=t, data=bytes(data))
        w.finish()
    out = tmp_path / "z.csv"
    r = run("import", "--bag", path, "--topic", "/arm/joint_states", "-o", out)
    assert r.returncode == 0, r.stderr
    _, rows = read_csv(out)
    assert np.array_equal(rows, q)
    # Another topic name: refused, naming the topics there are.
    r = run("import", "--bag", path, "--topic", "/joint_states", "-o", tmp_path / "no.csv")
    assert r.returncode == 1 and "no topic /joint_states; the recording has: /arm/joint_states (sensor_msgs/msg/JointState)" in r.stderr
    assert not (tmp_path / "no.csv").exists()


@pytest.mark.parametrize("storage", [StoragePlugin.MCAP, StoragePlugin.SQLITE3], ids=["mcap", "sqlite3"])
def test_a_cut_off_recording_is_one_clear_error_and_no_file(tmp_path, storage):
    q, _ = seeded_states(400, seed=4)
    msgs = [(k * 1_000_000 + 1, message(k * 1_000_000 + 1, JOINTS, q[k])) for k in range(400)]
    bag = write_bag(tmp_path / "bag", storage, msgs)
    data = bag.read_bytes()
    for cut in (len(data) // 2, len(data) - 3):
        cut_file = tmp_path / f"cut-{cut}{bag.suffix}"
        cut_file.write_bytes(data[:cut])
        out = tmp_path / "cut.csv"
        (tmp_path / "keep.csv").write_text("before\n")
        for target in (out, tmp_path / "keep.csv"):
            r = run("import", "--bag", cut_file, "-o", target)
            assert r.returncode == 1, (cut, r.stdout, r.stderr)
            lines = r.stderr.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("stragen: error: "), r.stderr
            assert cut_file.name in lines[0] and f"byte {cut}" in lines[0], lines[0]
        assert not out.exists()
        assert (tmp_path / "keep.csv").read_text() == "before\n"
        assert not list(tmp_path.glob(".stragen-tmp-*"))


def test_with_the_urdf_tips_and_torques_are_pinocchios(tmp_path):
    q, effort = seeded_states(60, seed=5)
    fingers = ["panda_finger_joint1"]
    msgs = []
    for k in range(60):
        t = (k + 1) * 1_000_000
        msgs.append((t, message(t, JOINTS + fingers, list(q[k]) + [0.01], list(effort[k]) + [0.0])))
    bag = write_bag(tmp_path / "bag", StoragePlugin.SQLITE3, msgs)
    out = tmp_path / "p.csv"
    r = run("import", "--bag", bag, "--urdf", PANDA, "--tip", "panda_hand", "-o", out)
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(out)
    assert header[:3] == ["panda_hand.x", "panda_hand.y", "panda_hand.z"]
    assert header[3:11] == JOINTS + fingers
    assert header[-8:] == [f"{j}.effort" for j in JOINTS + fingers]
    layout = json.loads((tmp_path / "p.layout.json").read_text())
    assert layout["robot"]["kind"] == "urdf" and layout["robot"]["settings"]["measured_efforts"] is True
    model = pin.buildModelFromUrdf(str(PANDA))
    model.gravity.linear = np.array([0.0, 0.0, -9.80665])  # ours; Pinocchio's default is 9.81
    data = model.createData()
    hand = model.getFrameId("panda_hand", pin.FrameType.BODY)
    for k, row in enumerate(rows):
        qp = pin.neutral(model)
        for name, value in zip(JOINTS + fingers, row[3:11]):
            qp[model.joints[model.getJointId(name)].idx_q] = value
        # The mimic finger follows joint 1 (multiplier 1).
        qp[model.joints[model.getJointId("panda_finger_joint2")].idx_q] = row[10]
        pin.forwardKinematics(model, data, qp)
        pin.updateFramePlacements(model, data)
        assert np.abs(data.oMf[hand].translation - row[:3]).max() < 1e-12
        g = pin.computeGeneralizedGravity(model, data, qp)
        tau = [g[model.joints[model.getJointId(n)].idx_v] for n in JOINTS]
        tau_finger = g[model.joints[model.getJointId("panda_finger_joint1")].idx_v] + g[model.joints[model.getJointId("panda_finger_joint2")].idx_v]
        ours = row[11:19]
        assert np.abs(np.array(tau + [tau_finger]) - ours).max() <= 1e-9 * max(1.0, np.abs(tau).max())
        assert np.array_equal(row[19:], list(effort[k]) + [0.0])
    # The map trained on it plans with the robot: the layout records it.
    r = run("train", "--data", out, "--layout", tmp_path / "p.layout.json", "-o", tmp_path / "p.stragen",
            "--p", "0.2", "--zeta", "angles", "--eta", "angles")
    assert r.returncode == 0, r.stderr
    # Without the finger in the recording, the URDF's joint is named.
    msgs = [(t, message(t, JOINTS, q[k])) for k, (t, _) in enumerate(msgs)]
    bag = write_bag(tmp_path / "bag2", StoragePlugin.MCAP, msgs)
    r = run("import", "--bag", bag, "--urdf", PANDA, "-o", tmp_path / "f.csv")
    assert r.returncode == 1 and "the robot's joints panda_finger_joint1 are not in the recording" in r.stderr
    r = run("import", "--bag", bag, "--urdf", PANDA, "--hold", "panda_finger_joint1=0.02", "-o", tmp_path / "f.csv")
    assert r.returncode == 0, r.stderr


def write_ros1_bag(path, compression, msgs):
    """A ROS 1 bag by rosbags' writer; small chunks, so there are many."""
    from rosbags.rosbag1 import Writer as Ros1Writer

    w = Ros1Writer(path)
    w.chunk_threshold = 4096
    if compression is not None:
        w.set_compression(getattr(Ros1Writer.CompressionFormat, compression))
    with w:
        conn = w.add_connection("/joint_states", TS1.types["sensor_msgs/msg/JointState"].__msgtype__, typestore=TS1)
        chat = w.add_connection("/chatter", "std_msgs/msg/String", typestore=TS1)
        for k, (t, m) in enumerate(msgs):
            w.write(conn, t, TS1.serialize_ros1(m, "sensor_msgs/msg/JointState"))
            if k % 7 == 0:
                w.write(chat, t, TS1.serialize_ros1(TS1.types["std_msgs/msg/String"](data="hi"), "std_msgs/msg/String"))
    return path


TS1 = get_typestore(Stores.ROS1_NOETIC)


def ros1_message(t_ns, k, names, positions, efforts):
    js = TS1.types["sensor_msgs/msg/JointState"]
    return js(header=TS1.types["std_msgs/msg/Header"](seq=k, stamp=TS1.types["builtin_interfaces/msg/Time"](sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000), frame_id="base"),
              name=list(names), position=np.array(positions, dtype=np.float64), velocity=np.array([], dtype=np.float64),
              effort=np.array(efforts, dtype=np.float64))


@pytest.mark.parametrize("compression", [None, "BZ2", "LZ4"], ids=["none", "bz2", "lz4"])
def test_a_ros1_bag_reads_as_its_conversion_by_rosbags(tmp_path, compression):
    """A ROS 1 bag (rosbags' writer, each compression ROS 1 has) imports to the very CSV
    its conversion to rosbag2 by rosbags-convert does, and holds every message by name."""
    import sys

    q, effort = seeded_states(400, seed=6)
    rng = np.random.default_rng(7)
    msgs = []
    for k in range(len(q)):
        order = rng.permutation(7)
        t = 2_000_000_000 + k * 1_000_000
        msgs.append((t, ros1_message(t, k, [JOINTS[i] for i in order], q[k][order], effort[k][order])))
    bag = write_ros1_bag(tmp_path / "old.bag", compression, msgs)
    r = run("import", "--bag", bag, "-o", tmp_path / "direct.csv")
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(tmp_path / "direct.csv")
    first = list(msgs[0][1].name)  # the columns in the order the joints first appear
    assert header == first + [f"{j}.effort" for j in first]
    by_name = [JOINTS.index(j) for j in first]
    assert np.array_equal(rows[:, :7], q[:, by_name]) and np.array_equal(rows[:, 7:], effort[:, by_name])
    subprocess.run([sys.executable, "-m", "rosbags.convert", "--src", str(bag), "--dst", str(tmp_path / "new")], check=True)
    r = run("import", "--bag", tmp_path / "new", "-o", tmp_path / "converted.csv")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "direct.csv").read_bytes() == (tmp_path / "converted.csv").read_bytes()
    # With the robot: the same tips and torques either way.
    for src, out in ((bag, "d.csv"), (tmp_path / "new", "c.csv")):
        r = run("import", "--bag", src, "--urdf", PANDA, "--tip", "panda_hand", "--hold", "panda_finger_joint1=0.02", "-o", tmp_path / out)
        assert r.returncode == 0, r.stderr
    assert (tmp_path / "d.csv").read_bytes() == (tmp_path / "c.csv").read_bytes()


def test_a_cut_off_ros1_bag_is_one_clear_error_and_no_file(tmp_path):
    q, effort = seeded_states(300, seed=8)
    msgs = [(1_000_000 * (k + 1), ros1_message(1_000_000 * (k + 1), k, JOINTS, q[k], effort[k])) for k in range(300)]
    bag = write_ros1_bag(tmp_path / "run.bag", "LZ4", msgs)
    data = bag.read_bytes()
    for cut in (len(data) // 2, len(data) - 3):
        cut_file = tmp_path / f"cut-{cut}.bag"
        cut_file.write_bytes(data[:cut])
        r = run("import", "--bag", cut_file, "-o", tmp_path / "cut.csv")
        assert r.returncode == 1, (cut, r.stdout, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("stragen: error: "), r.stderr
        assert cut_file.name in lines[0] and f"the file has {cut} bytes" in lines[0], lines[0]
        assert not (tmp_path / "cut.csv").exists()
        assert not list(tmp_path.glob(".stragen-tmp-*"))
