"""urdf-model against Pinocchio: link positions, Jacobians, gravity torques, centre of mass.

The cases are written by `cargo xtask oracles` into $STRAGEN_ORACLE_CASES: for each URDF
(the Kanguera fixture, the real robots under fixtures/robots/, seeded random trees), our
results at seeded configurations. Here Pinocchio loads the same URDF without mimics (every
movable joint its own coordinate); the mimics are resolved from the XML in this file, and
the chain rule maps Pinocchio's joint space onto the actuated coordinates:
q_joint = m * q_actuated + o, J_act[:, a] = sum m * J[:, joint], tau_act[a] = sum m * g[joint].
"""

import json
import math
import os
import pathlib

import numpy as np
import pinocchio as pin
import pytest
from urdf_xml import mimic_map

CASES = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles"))
POSITION_TOL = 1e-10  # m
JACOBIAN_TOL = 1e-10  # m/rad, dimensionless for prismatic columns
TORQUE_REL_TOL = 1e-9  # relative to the largest torque of the configuration


def case_files():
    files = sorted(CASES.glob("*.json"))
    return [f for f in files if f.name != "manifest.json"]


def test_every_case_was_written():
    manifest = json.loads((CASES / "manifest.json").read_text())
    trees = [f for f in case_files() if f.name.startswith("tree-")]
    robots = [f for f in case_files() if f.name.startswith("robot-")]
    print(f"{len(robots)} robots and {len(trees)} random trees compared with Pinocchio {pin.__version__}")
    assert len(trees) == manifest["random_trees"] >= 200
    assert len(robots) == manifest["robots"] >= 4  # Kanguera and three robots by others


@pytest.mark.parametrize("case", case_files(), ids=lambda p: p.stem)
def test_matches_pinocchio(case):
    doc = json.loads(case.read_text())
    urdf = doc["urdf"]
    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    mimics = mimic_map(urdf)
    actuated = doc["actuated"]
    index = {name: k for k, name in enumerate(actuated)}
    # Our actuated joints are exactly the movable joints that are no mimic.
    assert sorted(actuated) == sorted(n for n, (a, _, _) in mimics.items() if a == n)
    n = len(actuated)
    # Pinocchio joint (by name) -> (idx_q, idx_v, nq).
    joints = {model.names[i]: model.joints[i] for i in range(1, model.njoints)}
    assert set(joints) == set(mimics), "Pinocchio and the XML agree on the movable joints"
    frames = {name: model.getFrameId(name, pin.FrameType.BODY) for name in doc["links"]}
    for config in doc["configs"]:
        q_act = np.array(config["q"])
        q = pin.neutral(model)
        for name, joint in joints.items():
            a, m, o = mimics[name]
            value = m * q_act[index[a]] + o
            if joint.nq == 2:  # continuous: cos, sin
                q[joint.idx_q], q[joint.idx_q + 1] = math.cos(value), math.sin(value)
            else:
                q[joint.idx_q] = value
        model.gravity.linear = np.array(config["gravity"])
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q)
        g = np.atleast_1d(pin.computeGeneralizedGravity(model, data, q))
        tau = np.zeros(n)
        for name, joint in joints.items():
            a, m, _ = mimics[name]
            tau[index[a]] += m * g[joint.idx_v]
        for k, link in enumerate(doc["links"]):
            fid = frames[link]
            p = data.oMf[fid].translation
            err = np.abs(p - np.array(config["positions"][k])).max()
            assert err < POSITION_TOL, f"{link}: position differs by {err:.3e} m"
            # (eigenpy hands a 6 × 1 matrix back as a vector: reshape.)
            J = np.asarray(
                pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            ).reshape(6, model.nv)[:3]
            J_act = np.zeros((3, n))
            for name, joint in joints.items():
                a, m, _ = mimics[name]
                J_act[:, index[a]] += m * J[:, joint.idx_v]
            ours = np.array(config["jacobians"][k]).reshape(3, n)
            err = np.abs(J_act - ours).max() if n else 0.0
            assert err < JACOBIAN_TOL, f"{link}: Jacobian differs by {err:.3e}"
        scale = max(np.abs(tau).max(), 1e-12)
        err = np.abs(tau - np.array(config["torques"])).max()
        assert err <= TORQUE_REL_TOL * scale, f"gravity torques differ by {err:.3e} (largest {scale:.3e})"
        if config["com"] is not None:
            # Pinocchio's centre of mass leaves out the bodies fixed to the universe
            # (the root link and links welded to it): add them back.
            com = pin.centerOfMass(model, data, q)
            m0, c0 = model.inertias[0].mass, model.inertias[0].lever
            moving = data.mass[0]
            com = c0 if moving == 0 else (moving * com + m0 * c0) / (moving + m0)
            err = np.abs(com - np.array(config["com"])).max()
            assert err < POSITION_TOL, f"centre of mass differs by {err:.3e} m"


def sub_chain_files():
    return sorted((CASES / "subchains").glob("*.json"))


def test_sub_chains_were_written():
    assert len(sub_chain_files()) >= 2


@pytest.mark.parametrize("case", sub_chain_files(), ids=lambda p: p.stem)
def test_sub_chain_matches_pinocchios_reduced_model(case):
    """A data set of a sub-chain (some joints vary, the rest held) against Pinocchio's
    own way of holding joints: buildReducedModel, every joint that does not vary locked
    at the held value (a mimic at multiplier * its leader's + offset). Tips and the
    varying joints' gravity torques, row by row."""
    doc = json.loads(case.read_text())
    urdf = doc["urdf"]
    full = pin.buildModelFromUrdf(urdf)
    mimics = mimic_map(urdf)
    held = dict(doc["held"])
    varying = doc["varying"]
    assert not set(varying) & set(held)
    # Every movable joint varies, is held, or follows one of those.
    for name, (leader, _, _) in mimics.items():
        assert leader in held or leader in varying, name
        assert leader == name or leader in held, f"{name} follows the varying {leader}"
    q_ref = pin.neutral(full)
    lock = []
    for i in range(1, full.njoints):
        name = full.names[i]
        leader, m, o = mimics[name]
        if name in varying:
            continue
        value = m * held[leader] + o
        joint = full.joints[i]
        if joint.nq == 2:
            q_ref[joint.idx_q], q_ref[joint.idx_q + 1] = math.cos(value), math.sin(value)
        else:
            q_ref[joint.idx_q] = value
        lock.append(i)
    model = pin.buildReducedModel(full, lock, q_ref)
    model.gravity.linear = np.array(doc["gravity"])
    data = model.createData()
    assert sorted(model.names[1:]) == sorted(varying)
    columns = doc["columns"]
    first_angle = columns.index(varying[0])
    worst_tip, worst_tau = 0.0, 0.0
    for row in doc["rows"]:
        q = pin.neutral(model)
        for k, name in enumerate(varying):
            joint = model.joints[model.getJointId(name)]
            value = row[first_angle + k]
            if joint.nq == 2:
                q[joint.idx_q], q[joint.idx_q + 1] = math.cos(value), math.sin(value)
            else:
                q[joint.idx_q] = value
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        for t, tip in enumerate(doc["tips"]):
            p = data.oMf[model.getFrameId(tip, pin.FrameType.BODY)].translation
            err = np.abs(p - np.array(row[3 * t: 3 * t + 3])).max()
            worst_tip = max(worst_tip, err)
            assert err < POSITION_TOL, f"{tip}: position differs by {err:.3e} m"
        g = np.atleast_1d(pin.computeGeneralizedGravity(model, data, q))
        ours = np.array([row[columns.index(f"{name}.tau")] for name in varying])
        theirs = np.array([g[model.joints[model.getJointId(name)].idx_v] for name in varying])
        scale = max(np.abs(theirs).max(), 1e-12)
        err = np.abs(ours - theirs).max()
        worst_tau = max(worst_tau, err / scale)
        assert err <= TORQUE_REL_TOL * scale, f"gravity torques differ by {err:.3e} (largest {scale:.3e})"
    print(f"{case.stem}: {len(varying)} joints vary, {len(held)} held; {len(doc['rows'])} rows "
          f"within {worst_tip:.1e} m and {worst_tau:.1e} of the largest torque of Pinocchio's reduced model")
