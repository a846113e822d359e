"""The map exports against networkx: the planners' costs and paths reproduced from the
exported files alone.

`cargo xtask oracles` writes into $STRAGEN_ORACLE_CASES/graphs, for two maps of the paper's
training sets (simulation 1 as trained, simulation 2 pruned with preserve_connectivity):
`<map>.json` (`stragen export --format json`, networkx's node-link shape), `<map>.graphml`
(`--format graphml`) and `<map>-plans.json`: seeded node pairs planned by the optimal
planner under each group and by diffusion. Here networkx
* reads both exports, which must agree to the bit;
* recomputes every edge's cost per group from the nodes' normalized vectors (Euclidean
  distance, summed as the Rust kernel sums: four lanes over blocks of four, then the tail)
  and finds it equal to the exported cost, to the bit;
* checks that the normalized vectors are the physical ones through the normalization;
* runs Dijkstra on `cost.<group>` (its length equal to the plan's cost to the bit, the
  plan's per-hop costs equal to the edges');
* diffuses the paper's energy (spec section 7) in exact rational arithmetic — integers
  scaled by D^t, D the lcm of every (degree + 1) — and walks it; the diffusion planner's
  node chain must be that walk, node for node, and no shorter than breadth-first search's.
"""

import json
import math
import os
import pathlib

import networkx as nx
import pytest

GRAPHS = pathlib.Path(os.environ.get("STRAGEN_ORACLE_CASES", "target/oracles")) / "graphs"
MAPS = sorted(p.stem for p in GRAPHS.glob("*.graphml"))


def rust_distance(a, b):
    """stragen_groups::distance, in its summation order."""
    acc = [0.0, 0.0, 0.0, 0.0]
    blocks = len(a) // 4 * 4
    for i in range(0, blocks, 4):
        for k in range(4):
            d = a[i + k] - b[i + k]
            acc[k] += d * d
    tail = 0.0
    for i in range(blocks, len(a)):
        d = a[i] - b[i]
        tail += d * d
    return math.sqrt((acc[0] + acc[1]) + (acc[2] + acc[3]) + tail)


def load(name):
    doc = json.loads((GRAPHS / f"{name}.json").read_text())
    return doc, nx.node_link_graph(doc, edges="edges")


def group_ranges(layout):
    ranges, start = {}, 0
    for group in layout["groups"]:
        width = sum(len(s["columns"]) for s in group["subgroups"])
        ranges[group["name"]] = range(start, start + width)
        start += width
    return ranges


def exact_diffusion_walk(g, start, target):
    """The spec's diffusion and climb, exactly: E(t, n) = f(t, n) * D**t."""
    deg = {n: g.degree(n) for n in g}
    d = math.lcm(*(k + 1 for k in deg.values()))
    nbrs = {n: sorted(g.neighbors(n)) for n in g}
    energy = {target: 1}
    t = 0
    while energy.get(start, 0) == 0:
        nxt = {}
        for n in set(energy) | {m for e in energy for m in nbrs[e]}:
            s = sum(energy.get(j, 0) for j in nbrs[n])
            if s:
                nxt[n] = d // (deg[n] + 1) * s
        t += 1
        nxt[target] = d**t
        energy = nxt
    path, seen = [start], {start}
    while path[-1] != target:
        here = path[-1]
        best = None
        for m in nbrs[here]:
            e = energy.get(m, 0)
            if m not in seen and e > energy[here] and (best is None or e > energy[best]):
                best = m
        assert best is not None, "exact energies always leave a higher neighbour"
        path.append(best)
        seen.add(best)
    return path


def test_the_cases_exist():
    assert MAPS == ["sim1-trained", "sim2-preserve"], MAPS


@pytest.mark.parametrize("name", MAPS)
def test_graphml_and_json_agree_to_the_bit(name):
    doc, g = load(name)
    h = nx.read_graphml(GRAPHS / f"{name}.graphml")
    columns = [c["name"] for c in doc["graph"]["columns"]]
    norm = doc["graph"]["normalization"]
    for j, c in enumerate(columns):
        assert h.graph[f"min.{c}"] == norm["min"][j]
        assert h.graph[f"range.{c}"] == norm["range"][j]
        assert h.graph[f"constant.{c}"] == norm["constant"][j]
    assert h.number_of_nodes() == g.number_of_nodes()
    assert h.number_of_edges() == g.number_of_edges()
    for n, data in g.nodes(data=True):
        other = h.nodes[f"n{n}"]
        assert other["firings"] == data["firings"]
        assert [other[c] for c in columns] == data["values"]
        assert [other[f"norm.{c}"] for c in columns] == data["normalized"]
    groups = [gr["name"] for gr in doc["graph"]["layout"]["groups"]]
    for a, b, data in g.edges(data=True):
        other = h.edges[f"n{a}", f"n{b}"]
        for group in groups:
            assert other[f"cost.{group}"] == data[f"cost.{group}"]


@pytest.mark.parametrize("name", MAPS)
def test_edge_costs_from_the_normalized_vectors(name):
    doc, g = load(name)
    ranges = group_ranges(doc["graph"]["layout"])
    norm = doc["graph"]["normalization"]
    for n, data in g.nodes(data=True):
        for j, (x, w) in enumerate(zip(data["values"], data["normalized"])):
            if norm["constant"][j]:
                assert w == 0.5
            else:
                assert abs((x - norm["min"][j]) / norm["range"][j] - w) <= 1e-12
    for a, b, data in g.edges(data=True):
        wa, wb = g.nodes[a]["normalized"], g.nodes[b]["normalized"]
        for group, r in ranges.items():
            want = rust_distance([wa[j] for j in r], [wb[j] for j in r])
            assert data[f"cost.{group}"] == want, (a, b, group)


@pytest.mark.parametrize("name", MAPS)
def test_plans_equal_networkx(name):
    _, g = load(name)
    plans = json.loads((GRAPHS / f"{name}-plans.json").read_text())
    assert len(plans) == 75
    ties = 0
    for plan in plans:
        s, t, key = plan["start"], plan["target"], "cost." + plan["criterion"]
        optimal = plan["optimal"]
        nodes = optimal["nodes"]
        assert (nodes[0], nodes[-1]) == (s, t)
        length, path = nx.single_source_dijkstra(g, s, t, weight=key)
        cost = optimal["details"]["optimal"]["cost"]
        assert cost == length, (s, t, key)
        # The plan's own edges, in order, sum to the same bits.
        total = 0.0
        groups = [c["group"] for c in optimal["costs"]]
        for (a, b), hop in zip(zip(nodes, nodes[1:]), optimal["hop_costs"]):
            assert g.has_edge(a, b)
            assert hop == [g.edges[a, b][f"cost.{gr}"] for gr in groups]
            total += g.edges[a, b][key]
        assert total == cost
        if path != nodes:
            ties += 1
        # Diffusion: the exact walk, along edges, never shorter than BFS.
        walk = plan["diffusion_nodes"]
        assert walk == exact_diffusion_walk(g, s, t), (s, t)
        assert all(g.has_edge(a, b) for a, b in zip(walk, walk[1:]))
        assert len(walk) - 1 >= nx.shortest_path_length(g, s, t)
    # Equal-cost alternatives are possible in principle, never common.
    assert ties <= len(plans) // 10
