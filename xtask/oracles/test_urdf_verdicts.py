"""urdf-model's verdict on each URDF of `cargo xtask oracles` (read, or refused) against
Pinocchio's (its URDF parser is urdfdom's): the same on every case but the few where the
spec decides otherwise, which are listed with the reason and asserted as they are (a
change on either side shows)."""

import json
import os
import pathlib

import pinocchio as pin
import pytest

CASES = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles")) / "verdicts"

# Cases we refuse and Pinocchio reads, on purpose.
DELIBERATE = {
    "collision_unknown_shape": "a collision shape cannot be left out: collision checks would lie",
    "two_axes": "a second <axis> is ambiguous (urdfdom takes one silently)",
    "zero_axis": "spec §12: a movable joint's axis is not zero",
    "reversed_limits": "spec §12: lower > upper is refused",
    "planar_joint": "fixed-base trees only: floating and planar joints are refused",
}


def verdicts():
    with open(CASES / "verdicts.json") as f:
        return json.load(f)


def pinocchio_reads(path):
    try:
        pin.buildModelFromUrdf(str(path))
        return True
    except Exception:  # urdfdom's refusals come as RuntimeError / ValueError
        return False


def test_there_are_cases():
    assert len(verdicts()) >= 20


@pytest.mark.parametrize("name", sorted(verdicts()) if (CASES / "verdicts.json").exists() else [])
def test_verdict_matches_pinocchio(name):
    ours = verdicts()[name]
    theirs = pinocchio_reads(CASES / f"{name}.urdf")
    if name in DELIBERATE:
        assert not ours["accepted"] and theirs, f"{name}: {DELIBERATE[name]} ({ours['problem']})"
    else:
        assert ours["accepted"] == theirs, f"{name}: ours {ours}, Pinocchio reads it: {theirs}"
    if not ours["accepted"]:
        # Every refusal names the file, and a line where there is one to name.
        assert f"{name}.urdf" in ours["problem"] and "line " in ours["problem"], ours["problem"]
