"""python -m pyccr.plot writes the paper's figures, the 3D robot view and the animation
from a small run's files, with and without the compiled extension."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pyccr
from conftest import ROOT, requires_scenarios

pytest.importorskip("matplotlib")
from pyccr import plot  # noqa: E402

FIGURES = ["fig06_desired_path.png", "fig07_desired_velocity.png", "fig08_curvatures.png",
           "fig09_bending_angles.png", "fig10_orientation_angles.png", "fig11_path_error.png",
           "fig12_cables_section1.png", "fig13_cables_section2.png", "fig14_cables_section3.png",
           "arc_lengths.png", "robot_3d.png"]


def run_plot(csv, out, *extra, env=None):
    env = dict(os.environ if env is None else env)
    env.pop("DISPLAY", None)
    env.pop("MPLBACKEND", None)
    res = subprocess.run([sys.executable, "-m", "pyccr.plot", str(csv), "--out", str(out), "--instants", "3", *extra],
                         capture_output=True, text=True, env=env, timeout=600)
    assert res.returncode == 0, res.stderr
    return [Path(line) for line in res.stdout.split()]


def check_pngs(written, out, also=()):
    assert sorted(p.name for p in written) == sorted(FIGURES + list(also))
    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000, name


def test_plot_from_a_python_run(tmp_path, paper_robot, q_paper):
    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.5)
    csv, sidecar, frames = plot.save_run(tmp_path / "run.csv", run, paper_robot, frame_count=4)
    assert frames == tmp_path / "run_frames.json" and len(plot.read_frames(frames)["t"]) == 4
    back = plot.read_run(csv)
    assert list(back) == list(run)
    for key in run:
        np.testing.assert_array_equal(back[key], run[key])
    robot = plot.robot_from_sidecar(plot.read_sidecar(csv))
    np.testing.assert_array_equal(robot.cables, paper_robot.cables)
    assert (robot.chart, robot.angles) == (paper_robot.chart, paper_robot.angles)
    q = plot.configurations(back, robot)
    np.testing.assert_allclose(robot.tip_positions(q)[:, 0], run["x_m"], atol=1e-15)
    out = tmp_path / "figures"
    check_pngs(run_plot(csv, out), out)


@requires_scenarios
def test_plot_from_ccr_io_files(tmp_path):
    sc = pyccr.paper_scenario(["solver.duration=0.5"])
    pyccr.run_scenario_to_files(sc, str(tmp_path / "paper.csv"), frames_path=str(plot.frames_path(tmp_path / "paper.csv")),
                                frame_count=3)
    robot = plot.robot_from_sidecar(plot.read_sidecar(tmp_path / "paper.csv"))
    np.testing.assert_array_equal(robot.lengths, sc.robot.lengths)
    np.testing.assert_array_equal(robot.cables, sc.robot.cables)
    out = tmp_path / "figures"
    check_pngs(run_plot(tmp_path / "paper.csv", out), out)


def test_plot_without_sidecar_or_frames_skips_the_robot(tmp_path, paper_robot, q_paper):
    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.2)
    for lost in (".json", "_frames.json"):
        csv, sidecar, frames = plot.save_run(tmp_path / "run.csv", run, paper_robot)
        (sidecar if lost == ".json" else frames).unlink()
        written = plot.plot_run(csv, tmp_path / "f")
        assert "robot_3d.png" not in [p.name for p in written] and len(written) == len(FIGURES) - 1


def hidden_extension_env(tmp_path):
    """PYTHONPATH with a copy of the checkout's pure-Python package only: no _pyccr."""
    package = tmp_path / "checkout" / "pyccr"
    shutil.copytree(ROOT / "python" / "pyccr", package, ignore=shutil.ignore_patterns("_pyccr*.so", "_pyccr*.pyd",
                                                                                       "__pycache__"))
    assert not list(package.glob("_pyccr*.so"))
    return dict(os.environ, PYTHONPATH=str(package.parent))


def test_plot_needs_no_extension(tmp_path, paper_robot, q_paper):
    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.5)
    csv, _, _ = plot.save_run(tmp_path / "run.csv", run, paper_robot, frame_count=5)
    env = hidden_extension_env(tmp_path)
    probe = ("import sys, pyccr.plot, pyccr\n"
             "assert 'pyccr._pyccr' not in sys.modules, 'the extension was loaded'\n"
             "assert pyccr.plot.__file__.startswith(sys.argv[1]), pyccr.plot.__file__\n"
             "try:\n    pyccr.Robot\nexcept ImportError as e:\n    print(e)\n")
    res = subprocess.run([sys.executable, "-c", probe, env["PYTHONPATH"]], capture_output=True, text=True, env=env,
                         timeout=600)
    assert res.returncode == 0, res.stderr
    assert "needs the compiled extension pyccr._pyccr" in res.stdout
    out = tmp_path / "figures"
    written = run_plot(csv, out, "--animate", env=env)
    check_pngs(written, out, also=["robot.gif"])
    gif = (out / "robot.gif").read_bytes()
    assert gif[:6] == b"GIF89a" and len(gif) > 5000


def test_animate_without_frames_fails(tmp_path, paper_robot, q_paper):
    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.2)
    csv, _, frames = plot.save_run(tmp_path / "run.csv", run, paper_robot)
    frames.unlink()
    res = subprocess.run([sys.executable, "-m", "pyccr.plot", str(csv), "--out", str(tmp_path / "f"), "--animate"],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 1 and "robot.gif skipped" in res.stderr


def test_plot_replaces_only_regular_files(tmp_path, paper_robot, q_paper):
    """A figure's name taken by a FIFO, or --out a file: exit 1 with one message, nothing
    written into them; an old figure (a regular file) is replaced whole."""
    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.3)
    csv, _, _ = plot.save_run(tmp_path / "run.csv", run, paper_robot, frame_count=3)
    taken = tmp_path / "taken"
    taken.write_text("mine\n")
    res = subprocess.run([sys.executable, "-m", "pyccr.plot", str(csv), "--out", str(taken)], capture_output=True,
                         text=True, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))
    assert res.returncode == 1 and "--out" in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert taken.read_text() == "mine\n"
    out = tmp_path / "figures"
    out.mkdir()
    os.mkfifo(out / "fig08_curvatures.png")
    res = subprocess.run([sys.executable, "-m", "pyccr.plot", str(csv), "--out", str(out)], capture_output=True,
                         text=True, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))
    assert res.returncode == 1 and "fig08_curvatures.png" in res.stderr and "not a regular file" in res.stderr
    os.unlink(out / "fig08_curvatures.png")
    (out / "fig08_curvatures.png").write_bytes(b"old")
    check_pngs(run_plot(csv, out), out)
    assert not [p for p in out.iterdir() if p.name.startswith(".ccr-")]
