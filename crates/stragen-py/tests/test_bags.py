"""`stragen.read_bag`: a ROS 2 recording as (rows, layout, times), the same as `stragen import`.

The recordings the CLI reads are written by outside software in `cargo xtask oracles`
(xtask/oracles/test_ros_bags.py); here a small SQLite3 rosbag2 file is written with Python's
own sqlite3 and CDR by hand, and the binding must give what the binary writes.
"""

import sqlite3
import struct

import numpy as np
import pytest
import stragen
from conftest import cli
from test_api import ROOT

JOINTS = [f"panda_joint{k}" for k in range(1, 8)]


def cdr_string(s, out):
    data = s.encode() + b"\0"
    align(out, 4)
    out += struct.pack("<I", len(data)) + data


def align(out, n):
    out += b"\0" * (-len(out) % n)


def cdr_joint_state(t_ns, names, position, effort):
    body = bytearray()
    body += struct.pack("<iI", t_ns // 1_000_000_000, t_ns % 1_000_000_000)
    cdr_string("", body)
    align(body, 4)
    body += struct.pack("<I", len(names))
    for n in names:
        cdr_string(n, body)
    for values in (position, [], effort):
        align(body, 4)
        body += struct.pack("<I", len(values))
        if len(values):
            align(body, 8)
            body += struct.pack(f"<{len(values)}d", *values)
    return b"\x00\x01\x00\x00" + bytes(body)


def write_db3(path, messages):
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
               "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)")
    db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
               "timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    db.execute("INSERT INTO topics VALUES (1, '/joint_states', 'sensor_msgs/msg/JointState', 'cdr', '')")
    for t, names, q, e in messages:
        db.execute("INSERT INTO messages(topic_id, timestamp, data) VALUES (1, ?, ?)",
                   (t, cdr_joint_state(t, names, q, e)))
    db.commit()
    db.close()


@pytest.fixture
def recording(tmp_path):
    rng = np.random.default_rng(0)
    q = rng.uniform(-1.5, 1.5, size=(80, 7))
    q[:, 3] = -np.abs(q[:, 3]) - 0.1  # the Panda's elbow limits
    q[:, 5] = np.abs(q[:, 5])
    effort = rng.normal(size=(80, 7))
    messages = [((k + 1) * 2_000_000, JOINTS, q[k], effort[k]) for k in range(80)]
    path = tmp_path / "run.db3"
    write_db3(path, messages)
    return path, q, effort


def test_read_bag_gives_what_stragen_import_writes(recording, tmp_path):
    path, q, effort = recording
    rows, layout, times = stragen.read_bag(path)
    assert layout.columns == JOINTS + [f"{j}.effort" for j in JOINTS]
    assert np.array_equal(rows[:, :7], q) and np.array_equal(rows[:, 7:], effort)
    assert times.dtype == np.int64 and list(times[:2]) == [2_000_000, 4_000_000]
    cli("import", "--bag", path, "-o", tmp_path / "run.csv", cwd=tmp_path)
    data = np.loadtxt(tmp_path / "run.csv", delimiter=",", skiprows=1)
    assert np.array_equal(rows, data)
    # On the Panda (the finger held): its tips and torques, as the binary computes them.
    urdf = ROOT / "fixtures/robots/panda/panda.urdf"
    rows, layout, _ = stragen.read_bag(path, urdf=urdf, tips=["panda_hand"], hold={"panda_finger_joint1": 0.02})
    cli("import", "--bag", path, "--urdf", urdf, "--tip", "panda_hand", "--hold", "panda_finger_joint1=0.02",
        "-o", tmp_path / "p.csv", cwd=tmp_path)
    data = np.loadtxt(tmp_path / "p.csv", delimiter=",", skiprows=1)
    assert np.array_equal(rows, data)
    assert layout.columns[:3] == ["panda_hand.x", "panda_hand.y", "panda_hand.z"]
    m = stragen.train(rows, layout, p=0.2, zeta="angles", eta="angles")
    assert len(m) > 0
    # At 1 kHz: twice the rows less one, on straight lines between the messages.
    resampled, _, times = stragen.read_bag(path, rate=1000.0)
    assert resampled.shape == (159, 14) and np.array_equal(resampled[::2], stragen.read_bag(path)[0])


def test_read_bag_refusals_name_the_parameter_or_the_file(recording, tmp_path):
    path, _, _ = recording
    for kwargs, parameter in [
        (dict(rate=0.0), "rate"),
        (dict(tips=["panda_hand"]), "urdf"),
        (dict(urdf=ROOT / "fixtures/robots/panda/panda.urdf", joints=["nope"]), "joints"),
    ]:
        with pytest.raises(stragen.ParameterError) as e:
            stragen.read_bag(path, **kwargs)
        assert e.value.parameter == parameter, (kwargs, str(e.value))
    with pytest.raises(stragen.DataError) as e:
        stragen.read_bag(path, "/other")
    assert "no topic /other; the recording has: /joint_states (sensor_msgs/msg/JointState)" in str(e.value)
    assert e.value.path == str(path)
    cut = tmp_path / "cut.db3"
    cut.write_bytes(path.read_bytes()[:5000])
    with pytest.raises(stragen.DataError, match="the file ends at byte 5000"):
        stragen.read_bag(cut)


@pytest.mark.parametrize("compression", ["none", "bz2", "lz4", "unclosed"])
def test_a_ros1_bag_of_rosbags(compression):
    """fixtures/bags (rosbags' writer): message k holds a, b, c at (k, -k, 0.5), efforts
    (0.1, 0.2, 0.3); the first message names them c, a, b, so the columns come in that order."""
    bag = ROOT / "fixtures" / "bags" / f"joint_states-{compression}.bag"
    rows, layout, times = stragen.read_bag(bag, "/joint_states")
    assert layout.columns == ["c", "a", "b", "c.effort", "a.effort", "b.effort"]
    k = np.arange(40, dtype=np.float64)
    expected = np.column_stack([np.full(40, 0.5), k, -k, np.full(40, 0.3), np.full(40, 0.1), np.full(40, 0.2)])
    assert np.array_equal(rows, expected)
    assert np.array_equal(times, 1_000_000_000 + np.arange(40))
