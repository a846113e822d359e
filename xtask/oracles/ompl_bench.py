"""OMPL on STRAGEN's planning problem (`cargo xtask ompl` writes the problem, reads this
script's answer): `python ompl_bench.py problem.json answer.json`.

The problem is a map's known set on the normalized joint angles (ζ = η = angles): a state is
valid when it lies within the threshold of the map's nearest node — the spec's known-state
test — and a motion is valid when its states at OMPL's checking resolution are (the problem
gives the resolution: half a threshold, as STRAGEN's segment test sampled before it was
exact). The distance is OMPL's on the unit box, the same normalized Euclidean metric.
PRM* draws its samples from the map's nodes (a node, then a point within the threshold of
it); RRTConnect samples the box uniformly (OMPL's Python bindings let a planner's valid-state
sampler be set, not its state sampler), in steps of one threshold. Each pair gets `budget` seconds per planner; the
answer has, per pair and planner: solved (exactly), the time to the first solution, the path
and its length as found and after `simplifySolution` (OMPL's shortcutting and smoothing), as
normalized angle vectors, so that `cargo xtask ompl` measures their motion outside the known
set with STRAGEN's exact test.
"""

import json
import sys
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou
from scipy.spatial import cKDTree


def main(problem_path, answer_path):
    problem = json.load(open(problem_path))
    nodes = np.array(problem["nodes"], dtype=np.float64)
    subgroups = [tuple(r) for r in problem["subgroups"]]
    thresholds = [float(t) for t in problem["thresholds"]]
    budget = float(problem["budget"])
    dim = nodes.shape[1]
    tree = cKDTree(nodes)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(int(problem["seed"]) + 1)

    space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)

    def as_array(state):
        return np.fromiter((state[i] for i in range(dim)), dtype=np.float64, count=dim)

    def known(x):
        # The best-matching node on all the angles, then each subgroup within its threshold.
        _, n = tree.query(x)
        w = nodes[n]
        return all(np.linalg.norm(x[a:b] - w[a:b]) <= t for (a, b), t in zip(subgroups, thresholds))

    checks = [0]

    def valid(state):
        checks[0] += 1
        return bool(known(as_array(state)))

    rng = np.random.default_rng(int(problem["seed"]))

    class NodeSampler(ob.ValidStateSampler):
        """A map node, then a point within the thresholds of it (uniform in each subgroup's ball)."""

        def __init__(self, si):
            super().__init__(si)
            self.setName("map nodes")

        def _near(self, centre, scale, state):
            point = centre.copy()
            for (a, b), t in zip(subgroups, thresholds):
                direction = rng.normal(size=b - a)
                direction /= np.linalg.norm(direction)
                point[a:b] += direction * scale * t * rng.random() ** (1.0 / (b - a))
            point = np.clip(point, 0.0, 1.0)
            for i in range(dim):
                state[i] = float(point[i])
            return valid(state)

        def sample(self, state):
            return self._near(nodes[rng.integers(len(nodes))], 1.0, state)

        def sampleNear(self, state, near, distance):
            return self._near(as_array(near), min(1.0, distance / min(thresholds)), state)

    def setup(planner_name):
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(float(problem["resolution"]))
        if planner_name == "PRMstar":
            si.setValidStateSamplerAllocator(lambda si: NodeSampler(si))
            ss.setPlanner(og.PRMstar(si))
        else:
            # Its default range (a fifth of the box's diagonal) is many times the known
            # set's width: steps of one threshold instead.
            planner = og.RRTConnect(si)
            planner.setRange(min(thresholds))
            ss.setPlanner(planner)
        return ss

    def path_of(ss):
        path = ss.getSolutionPath()
        return [as_array(path.getState(i)).tolist() for i in range(path.getStateCount())], path.length()

    answers = []
    for start, goal in problem["pairs"]:
        entry = {}
        for name in ("PRMstar", "RRTConnect"):
            ss = setup(name)
            s, g = space.allocState(), space.allocState()
            for i in range(dim):
                s[i] = float(start[i])
                g[i] = float(goal[i])
            ss.setStartAndGoalStates(s, g)
            checks[0] = 0
            t0 = time.perf_counter()
            solved = ss.solve(budget)
            seconds = time.perf_counter() - t0
            exact = bool(solved) and ss.haveExactSolutionPath()
            result = {"solved": exact, "seconds": seconds, "checks": checks[0]}
            if exact:
                result["path"], result["length"] = path_of(ss)
                t0 = time.perf_counter()
                ss.simplifySolution(budget)
                result["simplify_seconds"] = time.perf_counter() - t0
                result["simplified"], result["simplified_length"] = path_of(ss)
            entry[name] = result
        answers.append(entry)
    json.dump({"ompl": "2.0.1", "pairs": answers}, open(answer_path, "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
