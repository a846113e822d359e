"""Every exception type from a real bad input; bad arrays get clear errors."""

import os
import pathlib
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest
import stragen

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_parameter_errors_name_the_parameter(sim1):
    _, data, layout = sim1
    for kwargs, parameter in [
        (dict(p=2.0), "p"),
        (dict(p=0.0), "p"),
        (dict(epsilon_b=1.5), "epsilon_b"),
        (dict(alpha_f=0.0), "alpha_f"),
        (dict(q=0), "q"),
        (dict(noise=-1.0), "noise"),
        (dict(iterations=0), "iterations"),
        (dict(zeta="elbows"), "zeta"),
        (dict(eta=9), "eta"),
    ]:
        with pytest.raises(stragen.ParameterError) as e:
            stragen.train(data, layout, **kwargs)
        assert e.value.parameter == parameter, (kwargs, str(e.value))
        assert isinstance(e.value, stragen.StragenError)


def test_generate_errors_name_the_parameter():
    for args, kwargs, parameter in [
        (("sequential",), dict(n=0), "n"),
        (("parallel",), dict(n=1), "n"),
        (("workspace",), dict(n=10, grip_force=-1.0), "grip_force"),
    ]:
        with pytest.raises(stragen.ParameterError) as e:
            stragen.generate(*args, **kwargs)
        assert e.value.parameter == parameter, (args, kwargs, str(e.value))
    panda = str(ROOT / "fixtures/robots/panda/panda.urdf")
    for kwargs, parameter in [(dict(n=0), "n"), (dict(tips=["nope"]), "tips"), (dict(mode="sweep", n=1), "n")]:
        with pytest.raises(stragen.ParameterError) as e:
            stragen.generate_urdf(panda, **kwargs)
        assert e.value.parameter == parameter, (kwargs, str(e.value))


def test_generate_urdf_never_gives_a_non_finite_value(tmp_path):
    # Finite numbers whose poses overflow (issue 30, class 6): refused, like the CLI.
    fixed = '<joint name="{j}" type="fixed"><origin xyz="1e308 0 0"/><parent link="{p}"/><child link="{c}"/></joint>'
    urdf = tmp_path / "far.urdf"
    urdf.write_text(
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/><link name="d"/>'
        + fixed.format(j="f", p="a", c="b")
        + fixed.format(j="g", p="b", c="c")
        + '<joint name="j" type="continuous"><parent link="a"/><child link="d"/><axis xyz="0 0 1"/></joint>'
        + "</robot>"
    )
    with pytest.raises(ValueError, match="is not a finite number"):
        stragen.generate_urdf(str(urdf), n=5)


def test_planner_parameters(pruned):
    for kwargs, parameter in [(dict(planner="astar"), "planner"), (dict(criterion="elbows", planner="optimal"), "criterion"),
                              (dict(k=3), "k"), (dict(planner="optimal", k=24), "k"),
                              (dict(criterion="angles"), "criterion"), (dict(planner="roadmap", k=0), "k")]:
        with pytest.raises(stragen.ParameterError) as e:
            pruned.plan({"B.theta2": 1.4}, {"B.theta2": 0.0}, **kwargs)
        assert e.value.parameter == parameter


def test_bad_arrays_get_clear_errors(sim1):
    _, data, layout = sim1
    cases = [
        (data[:, :10], "data has 10 columns, the layout has 55"),
        (data.astype(np.float32), "dtype float32"),
        (data[0], "2-D float64"),
        (np.asfortranarray(data), "not C-contiguous"),
        (data[::2], "not C-contiguous"),
        ("data.csv", "2-D float64"),
    ]
    for bad, message in cases:
        with pytest.raises(stragen.DataError, match=message):
            stragen.train(bad, layout)
    nan = data.copy()
    nan[7, 20] = np.nan
    with pytest.raises(stragen.DataError) as e:
        stragen.train(nan, layout)
    assert (e.value.row, e.value.column, e.value.path) == (7, layout.columns[20], None)
    frame = pd.DataFrame(data, columns=layout.columns).drop(columns=["B.x"])
    with pytest.raises(stragen.DataError) as e:
        stragen.train(frame, layout)
    assert e.value.column == "B.x"


def test_data_errors_in_files_name_path_line_and_column(sim1, tmp_path):
    d, _, layout = sim1
    lines = (d / "sim1.csv").read_text().splitlines()
    fields = lines[3].split(",")
    fields[5] = "abc"
    lines[3] = ",".join(fields)
    (tmp_path / "bad.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(stragen.DataError) as e:
        stragen.read_csv(tmp_path / "bad.csv", layout)
    assert (e.value.path, e.value.line, e.value.column) == (str(tmp_path / "bad.csv"), 4, layout.columns[5])
    (tmp_path / "bad.json").write_text('{"groups": []}')
    with pytest.raises(stragen.DataError) as e:
        stragen.Layout.from_json(tmp_path / "bad.json")
    assert e.value.path == str(tmp_path / "bad.json")
    with pytest.raises(stragen.DataError, match="unknown column"):
        stragen.train(sim1[1], layout).plan({"B.nope": 1.0}, {"B.theta2": 0.0})


def test_no_route_names_both_components():
    data, layout = stragen.generate("parallel", n=2000)
    m = stragen.train(data, layout, p=0.003)
    m.prune(data)  # the paper's rule cuts this map into pieces
    _, count = m.components()
    assert count > 1
    with pytest.raises(stragen.NoRouteError) as e:
        m.plan(data[0], data[-1])
    err = e.value
    assert err.start_component != err.target_component
    assert f"component {err.start_component}" in str(err)


def test_map_file_errors(tmp_path):
    (tmp_path / "junk.stragen").write_bytes(b"not a map at all")
    with pytest.raises(stragen.MapFileError) as e:
        stragen.load(tmp_path / "junk.stragen")
    assert e.value.path == str(tmp_path / "junk.stragen")  # every map file error names it
    with pytest.raises(stragen.MapFileError) as e:
        stragen.load(tmp_path / "missing.stragen")
    assert e.value.path == str(tmp_path / "missing.stragen")
    with pytest.raises(stragen.MapFileError):
        stragen.Map.from_bytes(b"STRAGEN\x1a" + b"\x00" * 40)


def test_ctrl_c_interrupts_a_long_training(tmp_path):
    # A child trains on a large set; SIGINT arrives during training (between batches),
    # and KeyboardInterrupt comes out promptly, with no map.
    script = textwrap.dedent(
        """
        import signal, sys, time, stragen
        # Python's own Ctrl-C handler, as in a terminal (a process started in the
        # background of a script inherits SIGINT ignored).
        signal.signal(signal.SIGINT, signal.default_int_handler)
        data, layout = stragen.generate("workspace", n=200_000)
        print("training", flush=True)
        t0 = time.perf_counter()
        try:
            stragen.train(data, layout, p=0.01)
        except KeyboardInterrupt:
            print(f"interrupted after {time.perf_counter() - t0:.2f} s", flush=True)
            sys.exit(3)
        print("finished", flush=True)
        """
    )
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "training"
    import time

    time.sleep(0.5)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 3, out
    assert out.startswith("interrupted after"), out
