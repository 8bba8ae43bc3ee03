"""The Python module against the command line: the same numbers, bit for bit."""
import glob
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import tpsmooth

CLI = os.environ.get("TPSMOOTH_CLI", "tpsmooth")
SOURCE = os.environ.get("TPSMOOTH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CASES = sorted(glob.glob(os.path.join(SOURCE, "examples", "cases", "*.json")))
PROGRAMS = sorted(glob.glob(os.path.join(SOURCE, "examples", "programs", "*.ngc")))


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.mark.parametrize("case", CASES, ids=os.path.basename)
@pytest.mark.parametrize("method", ["paper", "optimal"])
def test_smooth_gives_the_commands_control_points(case, method, tmp_path):
    out = tmp_path / "out.json"
    report = json.loads(cli("smooth", case, "-o", str(out), "-R", "0.25", "--method", method, "--json"))
    mine = tpsmooth.smooth(tpsmooth.read(case).passes[0].path, 0.25, method=method)
    theirs = tpsmooth.read(str(out)).passes[0].path
    assert np.array_equal(mine.path.control_points, theirs.control_points)
    assert np.array_equal(mine.path.knots, theirs.knots)
    assert mine.iterations == report["iterations"]
    assert mine.deviation_certified == report["deviation_certified"]
    assert mine.deviation_certified <= 0.25


@pytest.mark.parametrize("program", PROGRAMS, ids=os.path.basename)
def test_smooth_file_writes_what_the_command_writes(program, tmp_path):
    report = json.loads(cli("smooth", program, "-o", str(tmp_path / "cli.ngc"), "-R", "0.05", "--json"))
    times = tpsmooth.smooth_file(program, str(tmp_path / "py.ngc"), 0.05)
    assert (tmp_path / "py.ngc").read_bytes() == (tmp_path / "cli.ngc").read_bytes()
    assert times["before"] == report["program_time"]["before"]
    assert times["after"] == report["program_time"]["after"]
    assert times["motion_lines_after"] == report["program_time"]["motion_lines_after"]


def test_analyze_and_plan_give_the_commands_figures(tmp_path):
    case = CASES[0]
    theirs = json.loads(cli("smooth", case, "-o", str(tmp_path / "out.json"), "-R", "0.25", "--json"))["before"]
    path = tpsmooth.read(case).passes[0].path
    mine = tpsmooth.analyze(path)
    for key in ("length", "curvature_avg", "curvature_max", "time", "feedrate_avg", "vlim_min"):
        assert mine[key] == theirs[key], key
    analyzed = json.loads(cli("analyze", case, "--json"))
    analyzed = analyzed["passes"][0] if "passes" in analyzed else analyzed
    assert mine["time"] == pytest.approx(analyzed["time"], rel=1e-12)
    p = tpsmooth.plan(path, dt=0.01)
    assert p["time"] == mine["time"]
    assert p["t"][-1] == pytest.approx(p["time"])
    assert p["s"][-1] == pytest.approx(mine["length"], rel=1e-9)
    assert np.all(p["v"] <= 400.0 * (1 + 1e-9))
    assert len(p["vlim_s"]) == len(p["vlim"])


def test_curvature_of_a_line_and_a_parabola():
    # A straight line has none; the parabola y = x^2 (a quadratic Bezier) has 2 at its apex.
    line = tpsmooth.Spline(1, [0, 0, 1, 1], [[0, 0], [3, 4]])
    assert np.all(tpsmooth.curvature(line, np.linspace(0, 1, 5)) == 0.0)
    parabola = tpsmooth.Spline(2, [0, 0, 0, 1, 1, 1], [[-1, 1], [0, -1], [1, 1]])
    assert tpsmooth.curvature(parabola, [0.5])[0] == pytest.approx(2.0, rel=1e-12)


def test_numpy_round_trip():
    knots = np.array([0, 0, 0, 0, 1, 2, 2, 2, 2], dtype=float)
    points = np.array([[0, 0], [1, 2], [2, -1], [3, 1], [4, 0]], dtype=float)
    s = tpsmooth.Spline(3, knots, points)
    assert s.dimension == 2
    assert np.array_equal(s.knots, knots)
    assert np.array_equal(s.control_points[:, :2], points)
    assert np.array_equal(s.control_points[:, 2], np.zeros(5))
    assert s(0.0) == (0.0, 0.0, 0.0)
    assert s(2.0) == (4.0, 0.0, 0.0)
    s3 = tpsmooth.Spline(1, [0, 0, 1, 1], [[0, 0, 0], [1, 1, 1]])
    assert s3.dimension == 3
    assert s3(0.5) == (0.5, 0.5, 0.5)


def test_write_then_read_is_exact(tmp_path):
    path = tpsmooth.read(CASES[1]).passes[0].path
    tpsmooth.write(str(tmp_path / "back.json"), [path])
    back = tpsmooth.read(str(tmp_path / "back.json")).passes[0].path
    assert np.array_equal(back.control_points, path.control_points)
    assert np.array_equal(back.knots, path.knots)


def test_errors_carry_their_place(tmp_path):
    bad = tmp_path / "bad.ngc"
    bad.write_text("G21 G90\nG1 X1 F600\nG1 X2 Y#<_nope>\n")
    with pytest.raises(tpsmooth.ParseError, match=r"^" + str(bad) + r":3:\d+: "):
        tpsmooth.read(str(bad))
    with pytest.raises(tpsmooth.IoError):
        tpsmooth.read(str(tmp_path / "missing.ngc"))
    path = tpsmooth.read(CASES[0]).passes[0].path
    with pytest.raises(tpsmooth.InvalidArgument):
        tpsmooth.smooth(path, -1.0)
    with pytest.raises(tpsmooth.InvalidArgument):
        tpsmooth.smooth(path, 0.1, method="fast")
    with pytest.raises(tpsmooth.InvalidArgument):
        tpsmooth.Spline(3, [0, 1], np.zeros((4, 4)))
    assert issubclass(tpsmooth.ParseError, tpsmooth.Error)
    assert issubclass(tpsmooth.Error, ValueError)


def test_threads_smooth_at_once_and_agree():
    paths = [tpsmooth.read(c).passes[0].path for c in CASES]
    serial = [tpsmooth.smooth(p, 0.25).path.control_points for p in paths]
    results = [None] * len(paths)

    def work(i):
        results[i] = tpsmooth.smooth(paths[i], 0.25).path.control_points

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(paths))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(results, serial):
        assert np.array_equal(a, b)
