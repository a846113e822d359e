"""Collision verdicts and collision-free plans checked with pybullet (issue 33).

`cargo xtask oracles` writes into $STRAGEN_ORACLE_CASES/collisions/ one file per URDF
fixture with meshes (`xtask/src/oracles/collisions.rs`): the pairs of links that
`robot-collision` checks (every pair its allowed-collision matrix does not allow), and
for 1 000 seeded configurations every pair's distance and every contact's depth.
pybullet loads the same URDF with the same meshes (as convex hulls, its default for
meshes) and measures each pair with getClosestPoints. Where pybullet's signed distance
is farther than TOL from contact, both must give the same verdict; the confusion
matrix and the largest differences are printed and written to measured.json.

The same folder holds plans-<robot>.json: plans on a map of each robot made with
collisions on, and the same queries planned without. pybullet replays every plan 20×
finer than its rows (joint positions interpolated linearly between rows): a plan called
collision-free has no contact deeper than the margin (plus Bullet's rounding) anywhere,
and some of the plans made without collisions do collide.
"""

import json
import os
import pathlib
import xml.etree.ElementTree as ET

import pybullet as p
import pytest

CASES = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles")) / "collisions"
# Bullet rounds every convex hull by its collision margin (1 mm here): its distances are
# shorter than the hulls' own, by up to twice the margin for a pair (measured: 0.3 to
# 2.0 mm). Verdicts are compared where pybullet is farther than TOL from contact, and
# every distance and depth must differ from ours by the rounding alone.
BULLET_MARGIN = 1e-3  # m
TOL = 2 * BULLET_MARGIN
SLACK = 1e-4  # m: GJK's and EPA's own accuracy, both engines
# Beyond this pybullet reports no closest points; our distances are compared below it.
REACH = 0.05


def cases():
    found = sorted(CASES.glob("*.json")) if CASES.exists() else []
    return [c for c in found if not c.stem.endswith("-measured") and not c.stem.startswith("plans-")]


def plan_cases():
    return sorted(CASES.glob("plans-*.json")) if CASES.exists() else []


def load(case, client):
    """The URDF without its <visual>s (their meshes are not committed), package:// mesh
    names made absolute, loaded with a fixed base."""
    tree = ET.parse(case["urdf"])
    for link in tree.getroot().findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    for mesh in tree.getroot().iter("mesh"):
        mesh.set("filename", mesh.get("filename").replace(
            "package://", str(pathlib.Path(case["packages"])) + "/"))
    local = CASES / (case["robot"] + "-collision.urdf")
    tree.write(local)
    body = p.loadURDF(str(local), useFixedBase=True, physicsClientId=client)
    links = {p.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
    joints = {}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, j, physicsClientId=client)
        links[info[12].decode()] = j
        joints[info[1].decode()] = j
    return body, links, joints


def test_the_cases_were_written():
    assert {c.stem for c in cases()} >= {"panda", "ur5"}


@pytest.mark.parametrize("path", cases(), ids=lambda c: c.stem)
def test_pybullet_agrees_on_every_pair_beyond_the_tolerance(path):
    case = json.loads(path.read_text())
    client = p.connect(p.DIRECT)
    try:
        body, links, joints = load(case, client)
        pairs = [(links[a], links[b]) for a, b in case["pairs"]]
        confusion = {"both": 0, "ours_only": 0, "theirs_only": 0, "neither": 0}
        near = 0
        disagreements = []
        # theirs − ours, for separated pairs, and our depth − theirs for overlapping.
        distance_differences = []
        depth_differences = []
        for k, config in enumerate(case["configs"]):
            for name, value in config["joints"].items():
                p.resetJointState(body, joints[name], value, physicsClientId=client)
            depth = {(c["a"], c["b"]): c["depth"] for c in config["contacts"]}
            for (a, b), (la, lb), ours in zip(case["pairs"], pairs, config["distances"]):
                points = p.getClosestPoints(
                    body, body, REACH, linkIndexA=la, linkIndexB=lb, physicsClientId=client
                )
                theirs = min((q[8] for q in points), default=REACH + 1.0)
                ours_hit = ours <= 0.0
                theirs_hit = theirs < 0.0
                if abs(theirs) <= TOL:
                    near += 1
                else:
                    key = ("both" if theirs_hit else "ours_only") if ours_hit else (
                        "theirs_only" if theirs_hit else "neither")
                    confusion[key] += 1
                    if ours_hit != theirs_hit:
                        disagreements.append((k, a, b, ours, theirs))
                if not ours_hit and theirs < REACH:
                    distance_differences.append(theirs - ours)
                if ours_hit and theirs_hit:
                    depth_differences.append(depth[(a, b)] - (-theirs))
        summary = {
            "configurations": len(case["configs"]),
            "pairs": len(pairs),
            "allowed": case["allowed"],
            "confusion": confusion,
            "within_tolerance": near,
            "distance_difference_m": [min(distance_differences), max(distance_differences)],
            "depth_difference_m": [min(depth_differences), max(depth_differences)],
        }
        print(case["robot"], json.dumps(summary))
        (CASES / (case["robot"] + "-measured.json")).write_text(json.dumps(summary))
        assert not disagreements, disagreements[:10]
        # Distances: pybullet's shorter by Bullet's rounding of both hulls, no more.
        assert -TOL - SLACK <= min(distance_differences), summary
        assert max(distance_differences) <= SLACK, summary
        # Depths: pybullet's deeper by the same rounding, no more.
        assert -TOL - SLACK <= min(depth_differences), summary
        assert max(depth_differences) <= SLACK, summary
        # The configurations are not all free nor all colliding: the check means something.
        assert confusion["both"] > 0 and confusion["neither"] > 0
    finally:
        p.disconnect(client)


FINER = 20


def deepest_contact(body, pairs, rows, joints, client):
    """The most negative distance of any checked pair over the rows, sampled FINER× finer
    than the rows; with the sample where it is."""
    worst = (REACH, None)
    for k in range(len(rows)):
        steps = 1 if k == len(rows) - 1 else FINER
        for s in range(steps):
            t = s / FINER
            q = rows[k] if steps == 1 else [a + t * (b - a) for a, b in zip(rows[k], rows[k + 1])]
            for j, v in zip(joints, q):
                p.resetJointState(body, j, v, physicsClientId=client)
            for la, lb in pairs:
                for point in p.getClosestPoints(
                    body, body, 0.0, linkIndexA=la, linkIndexB=lb, physicsClientId=client
                ):
                    if point[8] < worst[0]:
                        worst = (point[8], (k, t))
    return worst


@pytest.mark.parametrize("path", plan_cases(), ids=lambda c: c.stem)
def test_plans_called_collision_free_have_no_contact_deeper_than_the_margin(path):
    case = json.loads(path.read_text())
    client = p.connect(p.DIRECT)
    try:
        body, links, joints = load(case, client)
        pairs = [(links[a], links[b]) for a, b in case["pairs"]]
        order = [joints[name] for name in case["joints"]]
        floor = -(case["margin"] + TOL + SLACK)
        free = [c for c in case["plans"] if c["collision_free"] is not None]
        deepest_free = 0.0
        colliding_without = 0
        for c in case["plans"]:
            if c["collision_free"] is not None:
                d, at = deepest_contact(body, pairs, c["collision_free"], order, client)
                assert d >= floor, (c["label"], d, at)
                deepest_free = min(deepest_free, d)
            if c["without_collisions"] is not None:
                d, _ = deepest_contact(body, pairs, c["without_collisions"], order, client)
                colliding_without += d < -TOL
        summary = {
            "plans": len(case["plans"]),
            "collision_free": len(free),
            "deepest_contact_replayed_m": deepest_free,
            "without_collisions_colliding": colliding_without,
            "blocked": case["blocked"],
        }
        print(case["robot"], json.dumps(summary))
        (CASES / (case["robot"] + "-plans-measured.json")).write_text(json.dumps(summary))
        # The UR5's joints turn ±2π: its map joins nodes by segments of radians, many
        # through the arm (see the summary), and only some queries have a collision-free
        # route (the roadmap's). The others' maps must have routes for most.
        if case["robot"] == "ur5":
            assert len(free) >= 3, summary
        else:
            assert len(free) >= len(case["plans"]) // 2, summary
        assert colliding_without > 0, summary
    finally:
        p.disconnect(client)
