"""docs/python.md and the README's Python example run as written."""

import os
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[3]


def blocks(path):
    return re.findall(r"```python\n(.*?)```", (ROOT / path).read_text(), flags=re.S)


def run_blocks(path, tmp_path):
    found = blocks(path)
    assert found, f"{path} has no Python block"
    here = os.getcwd()
    os.chdir(ROOT)
    try:
        scope = {}
        for code in found:
            # Files the examples write go to the test's folder, not the clone.
            for name in ['"sim1.stragen"', '"angles.png"', '"sim1-5000.csv"']:
                code = code.replace(name, repr(str(tmp_path / name.strip('"'))))
            exec(compile(code, path, "exec"), scope)
    finally:
        os.chdir(here)
    return scope


def test_the_walkthrough_runs(tmp_path, capsys):
    scope = run_blocks("docs/python.md", tmp_path)
    out = capsys.readouterr().out
    assert "Map(418 nodes, 469 edges, 55 columns)" in out
    assert "0.012654" in out
    assert "p - activity percentage P must be in (0, 1), got 2" in out
    assert "7 B.theta2" in out
    assert scope["fast"].planner == "optimal (angles)"
    assert "264 1181 4" in out and "0.015" in out  # the recorded Panda, bag to plan
    assert "True True" in out and "1.7 % shorter on the angles" in out  # and smoothed
    assert "corners 0.8 %" in out


def test_the_readme_example_runs(tmp_path):
    scope = run_blocks("README.md", tmp_path)
    assert scope["same"].to_bytes() == scope["m"].to_bytes()
    assert len(scope["plans"]) == 2
    # The cluster example: the paper's map among the sweep's, and the plans of its best.
    table = scope["result"].table
    assert (table["nodes"][0], round(table["e"][0], 6)) == (418, 0.012654)
    assert scope["on_cluster"] == scope["best"].plan_batch([(scope["data"][0], scope["data"][-1])] * 4)
