"""The hand's URDF in the tools around it: MuJoCo (kinematics, statics, trajectories), and a
clean load in Pinocchio (with and without mimics), urdfdom's check_urdf, pybullet, yourdfpy.

Cases from `cargo xtask oracles` in $STRAGEN_ORACLE_CASES: `robot-*-kanguera.json` (60 seeded
configurations: every link's position and the gravity torques, as urdf-model computes them,
which matches the hand model to 1e-12) and `mujoco/cases.json` (the simulation-1 closed fist
<-> open hand trajectories with the hand model's fingertips).
"""

import json
import logging
import os
import pathlib
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from mujoco_replay import check_equalities, joint_names, load, replay, set_pose
from urdf_xml import mimic_map

CASES = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles"))
URDF = pathlib.Path(__file__).resolve().parents[2] / "fixtures" / "kanguera.urdf"
TIP_TOL = 1e-9  # m, the bound
POSITION_TOL = 1e-12  # m, every link at the oracle configurations
TORQUE_TOL = 1e-9  # N·m, with MuJoCo's bound masses on the massless links


def kanguera_case():
    (case,) = sorted(CASES.glob("robot-*-kanguera.json"))
    return json.loads(case.read_text())


def test_mujoco_loads_it_without_error_or_warning(tmp_path):
    # In a fresh process and folder: MuJoCo prints warnings and writes MUJOCO_LOG.TXT.
    code = (
        "import mujoco, sys; m = mujoco.MjModel.from_xml_path(sys.argv[1]); "
        "d = mujoco.MjData(m); mujoco.mj_forward(m, d); "
        "assert all(w.number == 0 for w in d.warning), [w.number for w in d.warning]"
    )
    done = subprocess.run(
        [sys.executable, "-W", "error", "-c", code, str(URDF)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == "" and done.stderr == "", (done.stdout, done.stderr)
    assert list(tmp_path.iterdir()) == [], "MuJoCo wrote a log"


def test_mujoco_keeps_the_tips_masses_and_collision_geometry():
    model = load(URDF)
    names = [model.body(b).name for b in range(model.nbody)]
    for digit in "ABCDE":
        assert f"{digit}_tip" in names
    assert model.nbody == 1 + 41  # the world and every link
    # The bound applies only to the massless links.
    masses = {model.body(b).name: model.body_mass[b] for b in range(1, model.nbody)}
    assert masses["A_roll2"] == 1e-12 and masses["A_tip"] == 1e-12
    assert abs(masses["palm"] - 0.150747102) < 1e-9
    # One colliding primitive per body with a visual: the palm and 15 phalanges.
    colliding = [model.body(model.geom_bodyid[g]).name for g in range(model.ngeom) if model.geom_contype[g]]
    assert len(colliding) == 16 and "palm" in colliding
    # MuJoCo reads the 19 mimics as joint equalities, the same relations as the XML's.
    mimics = mimic_map(URDF)
    assert set(joint_names(model)) == set(mimics)
    assert check_equalities(model, mimics) == sum(1 for n, (a, _, _) in mimics.items() if a != n) == 19


def test_mujoco_kinematics_and_gravity_torques_equal_the_model():
    doc = kanguera_case()
    model = load(URDF)
    data = mujoco.MjData(model)
    mimics = mimic_map(URDF)
    index = {name: k for k, name in enumerate(doc["actuated"])}
    bodies = [model.body(name).id for name in doc["links"]]
    worst_p = worst_tau = 0.0
    for config in doc["configs"]:
        set_pose(model, data, mimics, index, config["q"])
        model.opt.gravity[:] = config["gravity"]
        mujoco.mj_fwdPosition(model, data)
        for b, want in zip(bodies, config["positions"]):
            worst_p = max(worst_p, np.abs(data.xpos[b] - np.array(want)).max())
        # Gravity torques: inverse dynamics at rest (qvel = qacc = 0), then the chain rule
        # onto the actuated coordinates.
        data.qvel[:] = 0.0
        bias = np.zeros(model.nv)
        mujoco.mj_rne(model, data, 0, bias)
        tau = np.zeros(len(index))
        for j in range(model.njnt):
            a, m, _ = mimics[model.joint(j).name]
            tau[index[a]] += m * bias[model.jnt_dofadr[j]]
        worst_tau = max(worst_tau, np.abs(tau - np.array(config["torques"])).max())
    print(f"MuJoCo {mujoco.__version__}: links within {worst_p:.2e} m, gravity torques within {worst_tau:.2e} N·m")
    assert worst_p < POSITION_TOL
    assert worst_tau < TORQUE_TOL


def test_simulation_1_trajectories_replay_in_mujoco():
    doc = json.loads((CASES / "mujoco" / "cases.json").read_text())
    model = load(doc["urdf"])
    mimics = mimic_map(doc["urdf"])
    assert len(doc["cases"]) == 4
    for case in doc["cases"]:
        report = replay(model, mimics, case)
        print(f"{case['name']}: {report['rows']} rows, fingertips within {report['tip_deviation']:.2e} m, "
              f"self-collisions {report['collisions']}")
        assert report["rows"] > 100
        assert report["tip_deviation"] < TIP_TOL


def test_pinocchio_loads_it_with_and_without_mimics():
    import pinocchio as pin

    plain = pin.buildModelFromUrdf(str(URDF))
    assert plain.nq == 35  # every revolute its own coordinate
    mimic = pin.buildModelFromUrdf(str(URDF), mimic=True)
    assert mimic.nv == 16  # the mimics resolved: the 16 actuated angles


def test_urdfdom_check_urdf_parses_it():
    check = pathlib.Path(sys.executable).parent / "check_urdf"
    done = subprocess.run([str(check), str(URDF)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "Successfully Parsed XML" in done.stdout
    assert "root Link: palm has 5 child(ren)" in done.stdout


def test_pybullet_loads_it():
    import pybullet

    client = pybullet.connect(pybullet.DIRECT)
    try:
        robot = pybullet.loadURDF(str(URDF), useFixedBase=True, physicsClientId=client)
        assert pybullet.getNumJoints(robot, physicsClientId=client) == 40
        names = {pybullet.getJointInfo(robot, j, physicsClientId=client)[12].decode() for j in range(40)}
        assert {f"{d}_tip" for d in "ABCDE"} <= names
    finally:
        pybullet.disconnect(client)


def test_yourdfpy_loads_and_validates_it(caplog):
    import yourdfpy

    with caplog.at_level(logging.WARNING):
        urdf = yourdfpy.URDF.load(str(URDF), load_meshes=False)
        assert urdf.validate()
    assert [r.message for r in caplog.records] == []
    assert len(urdf.robot.links) == 41
    assert len(urdf.actuated_joint_names) == 16
    assert sum(len(link.collisions) for link in urdf.robot.links) == 16
