"""The hand's ROS JointTrajectory files, read by PyYAML and played as a ROS controller does.

`cargo xtask oracles` writes, for the four simulation-1 trajectories of
$STRAGEN_ORACLE_CASES/mujoco/cases.json, `<name>-ros.yaml` and `<name>-ros.json`: the
trajectory timed on the URDF's 16 independent joints under the URDF's `<limit velocity>` and
the acceleration limit given in cases.json. Here:
* YAML (PyYAML) and JSON hold the same message; joint names are the URDF's joints that move
  and are no mimic; times increase strictly, the motion starts and ends at rest;
* every row of the trajectory is a point, at the positions the replay case has;
* between two points the message is played as joint_trajectory_controller does with
  positions and velocities (cubic Hermite), sampled 50 times per interval: no velocity and no
  acceleration beyond the limits, and the cubic is the constant-acceleration motion the
  points' accelerations describe (so positions, velocities and accelerations agree).
"""

import json
import os
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml
from urdf_xml import mimic_map

CASES = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles")) / "mujoco"


def doc():
    return json.loads((CASES / "cases.json").read_text())


def names():
    return [c["name"] for c in doc()["cases"]]


def velocity_limits(urdf):
    root = ET.parse(urdf).getroot()
    return {j.get("name"): float(j.find("limit").get("velocity")) for j in root.findall("joint") if j.find("limit") is not None}


def seconds(t):
    return t["sec"] + 1e-9 * t["nanosec"]


@pytest.mark.parametrize("name", names())
def test_ros_trajectory(name):
    d = doc()
    case = next(c for c in d["cases"] if c["name"] == name)
    msg = yaml.safe_load((CASES / f"{name}-ros.yaml").read_text())
    assert msg == json.loads((CASES / f"{name}-ros.json").read_text())
    mimics = mimic_map(d["urdf"])
    independent = sorted(n for n, (a, _, _) in mimics.items() if a == n)
    assert sorted(msg["joint_names"]) == independent == sorted(case["joints"])
    assert msg["joint_names"] == case["joints"]
    vmax = np.array([velocity_limits(d["urdf"])[n] for n in msg["joint_names"]])
    amax = d["acceleration_limit"]
    pts = msg["points"]
    t = np.array([seconds(p["time_from_start"]) for p in pts])
    p = np.array([pt["positions"] for pt in pts])
    v = np.array([pt["velocities"] for pt in pts])
    a = np.array([pt["accelerations"] for pt in pts])
    assert t[0] == 0 and np.all(np.diff(t) > 0)
    assert not v[0].any() and not v[-1].any()
    # Every row of the trajectory is a point (repeated rows share one).
    for row in case["q"]:
        assert np.abs(p - np.array(row)).max(axis=1).min() < 1e-12
    # Played as a ROS controller plays positions + velocities: cubic Hermite per interval.
    worst_v = worst_a = worst_model = 0.0
    s = np.linspace(0.0, 1.0, 51)[:, None]
    for k in range(len(pts) - 1):
        h = t[k + 1] - t[k]
        p0, p1, v0, v1 = p[k], p[k + 1], v[k], v[k + 1]
        # Velocity and acceleration of the cubic Hermite at s = (time - t_k) / h.
        dp = (6 * s**2 - 6 * s) * p0 + (3 * s**2 - 4 * s + 1) * h * v0 + (-6 * s**2 + 6 * s) * p1 + (3 * s**2 - 2 * s) * h * v1
        ddp = (12 * s - 6) * p0 + (6 * s - 4) * h * v0 + (-12 * s + 6) * p1 + (6 * s - 2) * h * v1
        vel, acc = dp / h, ddp / h**2
        worst_v = max(worst_v, (np.abs(vel) / vmax).max())
        worst_a = max(worst_a, np.abs(acc).max() / amax)
        # The cubic is the constant-acceleration motion of the point's acceleration
        # (nanosecond rounding of the times aside).
        worst_model = max(worst_model, np.abs(acc - a[k]).max() / amax)
    print(f"{name}: {len(pts)} points, {t[-1]:.3f} s; peak velocity {worst_v:.6f} of the limit, "
          f"acceleration {worst_a:.6f}; cubic vs points' accelerations {worst_model:.1e}")
    assert worst_v <= 1 + 1e-6
    assert worst_a <= 1 + 1e-3
    assert worst_model <= 1e-3
