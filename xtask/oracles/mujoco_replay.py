"""The exported hand in MuJoCo: load the URDF, play trajectories, report tips and collisions.

Usage: python mujoco_replay.py CASES.json REPORT.json

CASES.json (written by `cargo xtask pipeline` and `cargo xtask oracles`) holds the URDF's path
and trajectories, each with the independent URDF joints' positions per row (`joints`, `q`)
and the hand model's fingertips (`tips`, `tip_positions`). Here MuJoCo loads the URDF as it
is (its `<mujoco><compiler …/></mujoco>` element keeps the tip frames and bounds the massless
links' mass in MuJoCo only); every movable joint is set from the mimic relations read from
the XML (MuJoCo's own equality constraints for them are checked to agree); the fingertips are
MuJoCo's body positions after `mj_fwdPosition`, and the contacts MuJoCo finds are the
self-collisions, except between links joined through geometry-less links only (a phalanx and
the next one, the palm and a first phalanx: their rolling surfaces touch by design).

REPORT.json: the MuJoCo version, and per trajectory its rows, the largest fingertip deviation
(m), the rows with any self-collision, and each colliding pair with the rows it collides in,
the first of them and its deepest penetration (m).
"""

import json
import sys

import mujoco
import numpy as np
from urdf_xml import mimic_map


def load(urdf):
    """The MuJoCo model of a URDF; raises on any error."""
    return mujoco.MjModel.from_xml_path(str(urdf))


def joint_names(model):
    return [model.joint(i).name for i in range(model.njnt)]


def check_equalities(model, mimics):
    """MuJoCo's joint equalities (its reading of <mimic>) agree with the XML's relations."""
    checked = 0
    for e in range(model.neq):
        assert model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT, f"equality {e} is not a joint coupling"
        follower = model.joint(model.eq_obj1id[e]).name
        leader = model.joint(model.eq_obj2id[e]).name
        offset, multiplier = model.eq_data[e][0], model.eq_data[e][1]
        a1, m1, o1 = mimics[follower]
        a2, m2, o2 = mimics[leader]
        assert a1 == a2, f"{follower} and {leader} follow different joints"
        # follower = offset + multiplier * leader
        assert abs(m1 - multiplier * m2) < 1e-12 and abs(o1 - (offset + multiplier * o2)) < 1e-12
        checked += 1
    return checked


def set_pose(model, data, mimics, index, q):
    data.qpos[:] = 0.0
    for j in range(model.njnt):
        a, m, o = mimics[model.joint(j).name]
        data.qpos[model.jnt_qposadr[j]] = m * q[index[a]] + o


def solid_parent(model):
    """Each body's nearest ancestor that has geometry (itself excluded)."""
    has_geom = np.zeros(model.nbody, dtype=bool)
    has_geom[model.geom_bodyid] = True
    parent = {}
    for b in range(model.nbody):
        p = model.body_parentid[b]
        while p > 0 and not has_geom[p]:
            p = model.body_parentid[p]
        parent[b] = p
    return parent


def replay(model, mimics, case):
    data = mujoco.MjData(model)
    index = {name: k for k, name in enumerate(case["joints"])}
    tips = [model.body(name).id for name in case["tips"]]
    solid = solid_parent(model)
    deviation = 0.0
    pairs = {}
    colliding_rows = 0
    for r, (q, want) in enumerate(zip(case["q"], case["tip_positions"])):
        set_pose(model, data, mimics, index, q)
        mujoco.mj_fwdPosition(model, data)
        for b, p in zip(tips, want):
            deviation = max(deviation, float(np.abs(data.xpos[b] - np.array(p)).max()))
        # A pair may touch at several contacts in one row: its row counts once.
        in_row = set()
        for c in data.contact[: data.ncon]:
            b1, b2 = model.geom_bodyid[c.geom[0]], model.geom_bodyid[c.geom[1]]
            if solid[b1] == b2 or solid[b2] == b1 or c.dist >= 0:
                continue
            key = tuple(sorted((model.body(b1).name, model.body(b2).name)))
            entry = pairs.setdefault(key, {"bodies": list(key), "rows": 0, "first_row": r, "depth": 0.0})
            if key not in in_row:
                entry["rows"] += 1
                in_row.add(key)
            entry["depth"] = max(entry["depth"], -float(c.dist))
        colliding_rows += bool(in_row)
    return {
        "name": case["name"],
        "rows": len(case["q"]),
        "tip_deviation": deviation,
        "colliding_rows": colliding_rows,
        "collisions": sorted(pairs.values(), key=lambda e: (-e["rows"], e["bodies"])),
    }


def main(cases_path, report_path):
    doc = json.loads(open(cases_path).read())
    model = load(doc["urdf"])
    mimics = mimic_map(doc["urdf"])
    assert set(joint_names(model)) == set(mimics), "MuJoCo and the XML agree on the movable joints"
    report = {
        "mujoco": mujoco.__version__,
        "bodies": model.nbody,
        "joints": model.njnt,
        "equalities": check_equalities(model, mimics),
        "collision_geoms": int(np.count_nonzero(model.geom_contype)),
        "cases": [replay(model, mimics, case) for case in doc["cases"]],
    }
    with open(report_path, "w") as f:
        json.dump(report, f, indent=1)


if __name__ == "__main__":
    main(*sys.argv[1:3])
