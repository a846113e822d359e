"""Shared fixtures: the `stragen` binary (STRAGEN_BIN, set by `cargo xtask python`), the
paper's simulation-1 set written by the CLI, and maps trained on it."""

import os
import pathlib
import subprocess

import pytest
import stragen

ROOT = pathlib.Path(__file__).resolve().parents[3]
BIN = os.environ.get("STRAGEN_BIN", str(ROOT / "target" / "release" / "stragen"))


def cli(*args, cwd):
    """Runs `stragen --quiet ARGS` in cwd; returns standard output, raises on failure."""
    done = subprocess.run([BIN, "--quiet", *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.fixture(scope="session")
def sim1(tmp_path_factory):
    """(folder, data array, layout): `stragen generate --mode sequential -n 1000`."""
    d = tmp_path_factory.mktemp("sim1")
    cli("generate", "--mode", "sequential", "-n", "1000", "-o", "sim1.csv", cwd=d)
    layout = stragen.Layout.from_json(d / "sim1.layout.json")
    return d, stragen.read_csv(d / "sim1.csv", layout), layout


@pytest.fixture(scope="session")
def pruned(sim1):
    """Simulation 1 trained (P = 1 %) and pruned with preserve_connectivity."""
    _, data, layout = sim1
    m = stragen.train(data, layout, p=0.01)
    m.prune(data, preserve_connectivity=True)
    return m
