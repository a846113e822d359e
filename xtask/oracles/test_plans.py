"""Plans a robot can execute, checked with Pinocchio (issue 28).

`cargo xtask oracles` writes into $STRAGEN_ORACLE_CASES/plans/ plans on maps of the URDF
fixtures (`xtask/src/oracles/plans.rs`): a trajectory CSV and its ROS JointTrajectory (JSON)
per plan, and `plans.json` listing them with their queries. Here, independently of us:
* Pinocchio recomputes every row's tip positions and gravity torques from the row's joint
  columns, which must be the row's own values (1e-12 m; 1e-9 of the largest torque);
* every row and every ROS point lies inside the joint limits read from the URDF's XML;
* a start (target) that gives every joint is the first (last) row exactly, and the ROS
  file's first point is the start at t = 0; a target naming one joint keeps the start's
  others.
"""

import csv
import json
import math
import os
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from urdf_xml import mimic_map

CASES = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles")) / "plans"
POSITION_TOL = 1e-12  # m
TORQUE_REL_TOL = 1e-9  # of the largest torque of the row
# The largest differences found, per robot, written by the last test for the figures.
MEASURED = {}


def cases():
    path = CASES / "plans.json"
    return json.loads(path.read_text()) if path.exists() else []


def limits_from_xml(urdf):
    """joint name -> (lower, upper) for revolute and prismatic joints, from the XML."""
    out = {}
    for joint in ET.parse(urdf).getroot().findall("joint"):
        limit = joint.find("limit")
        if joint.get("type") in ("revolute", "prismatic") and limit is not None:
            out[joint.get("name")] = (float(limit.get("lower", 0.0)), float(limit.get("upper", 0.0)))
    return out


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_the_plans_were_written():
    found = cases()
    robots = {pathlib.Path(c["urdf"]).stem for c in found}
    print(f"{len(found)} plans on {len(robots)} robots checked with Pinocchio {pin.__version__}")
    assert len(robots) >= 3 and len(found) >= 30
    # Every map found its robot from its record alone.
    assert all(c["robot"] for c in found)


@pytest.mark.parametrize("case", cases(), ids=lambda c: c["name"])
def test_every_row_is_a_state_inside_the_limits(case):
    urdf = case["urdf"]
    model = pin.buildModelFromUrdf(urdf)
    model.gravity.linear = np.array(case["gravity"])
    data = model.createData()
    mimics = mimic_map(urdf)
    limits = limits_from_xml(urdf)
    joints = {model.names[i]: model.joints[i] for i in range(1, model.njoints)}
    actuated = sorted({a for a, _, _ in mimics.values()})
    header, rows = read_csv(case["csv"])
    col = {name: k for k, name in enumerate(header)}
    assert set(actuated) <= set(col), "every actuated joint has a column"
    frames = {tip: model.getFrameId(tip, pin.FrameType.BODY) for tip in case["tips"]}
    robot = pathlib.Path(urdf).stem
    seen = MEASURED.setdefault(robot, {"plans": 0, "rows": 0, "tip_m": 0.0, "torque_rel": 0.0, "outside": 0})
    seen["plans"] += 1
    seen["rows"] += len(rows)
    for r, row in enumerate(rows):
        assert row[col["values"]] == "model", f"row {r}: {row[col['values']]}"
        q_act = {a: float(row[col[a]]) for a in actuated}
        for a, value in q_act.items():
            if a in limits:
                lo, hi = limits[a]
                assert lo <= value <= hi, f"row {r}: {a} = {value} outside [{lo}, {hi}]"
        q = pin.neutral(model)
        for name, joint in joints.items():
            a, m, o = mimics[name]
            value = m * q_act[a] + o
            if joint.nq == 2:  # continuous: cos, sin
                q[joint.idx_q], q[joint.idx_q + 1] = math.cos(value), math.sin(value)
            else:
                q[joint.idx_q] = value
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        for tip, fid in frames.items():
            p = data.oMf[fid].translation
            ours = np.array([float(row[col[f"{tip}.{axis}"]]) for axis in "xyz"])
            err = np.abs(p - ours).max()
            seen["tip_m"] = max(seen["tip_m"], float(err))
            assert err <= POSITION_TOL, f"row {r}: {tip} differs from Pinocchio by {err:.3e} m"
        g = np.atleast_1d(pin.computeGeneralizedGravity(model, data, q))
        tau = dict.fromkeys(actuated, 0.0)
        for name, joint in joints.items():
            a, m, _ = mimics[name]
            tau[a] += m * g[joint.idx_v]
        scale = max(max(abs(v) for v in tau.values()), 1e-12)
        for a in actuated:
            err = abs(tau[a] - float(row[col[f"{a}.tau"]]))
            seen["torque_rel"] = max(seen["torque_rel"], err / scale)
            assert err <= TORQUE_REL_TOL * scale, f"row {r}: {a}.tau differs by {err:.3e} (largest {scale:.3e})"
    ros = json.loads(pathlib.Path(case["ros"]).read_text())
    names = ros["joint_names"]
    for k, point in enumerate(ros["points"]):
        for name, value in zip(names, point["positions"]):
            if name in limits:
                lo, hi = limits[name]
                assert lo <= value <= hi, f"ROS point {k}: {name} = {value} outside [{lo}, {hi}]"


@pytest.mark.parametrize("case", cases(), ids=lambda c: c["name"])
def test_the_ends_are_the_queries(case):
    header, rows = read_csv(case["csv"])
    col = {name: k for k, name in enumerate(header)}
    ros = json.loads(pathlib.Path(case["ros"]).read_text())
    names = ros["joint_names"]
    first = ros["points"][0]
    assert first["time_from_start"] == {"sec": 0, "nanosec": 0}
    start = dict(zip(case["start"]["columns"], case["start"]["values"]))
    assert case["start_exact"], "a full data row fixes the start"
    assert rows[0][col["row"]] == "start"
    for name in names:
        assert float(rows[0][col[name]]) == start[name], f"first row's {name}"
    for name, value in zip(names, first["positions"]):
        assert value == start[name], f"ROS start {name}: {value} != {start[name]}"
    target = dict(zip(case["target"]["columns"], case["target"]["values"]))
    assert case["target_exact"], "a full row, or one joint with the rest kept, fixes the target"
    assert rows[-1][col["row"]] == "target"
    last = ros["points"][-1]
    for name, value in zip(names, last["positions"]):
        expected = target[name] if name in target else start[name]
        assert float(rows[-1][col[name]]) == expected, f"last row's {name}"
        assert value == expected, f"ROS last {name}: {value} != {expected}"
    if len(case["target"]["columns"]) == 1:
        assert sorted(case["kept"] + case["target"]["columns"]) == sorted(names)


def test_zz_the_figures_are_written():
    """Last in the file: the largest differences Pinocchio found, for docs/BENCHMARKS.md."""
    assert MEASURED, "the row tests ran"
    (CASES / "measured.json").write_text(json.dumps(MEASURED, indent=2))
