"""Hostile inputs to pyccr (issue 13): objects made by __new__ without __init__, dicts
that contain themselves, unbounded size arguments, non-bool booleans, special files as
inputs and outputs, mixed CSV + sidecar pairs, and the paper preset's limits."""

from __future__ import annotations

import json
import math
import os
import stat
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import pyccr
from conftest import requires_scenarios
from pyccr import plot

Q9 = np.array([2.0, 0.3, 0.1, 1.5, 0.5, 1.0, 1.0, 0.4, -0.5])


def bound_classes():
    """Every class pyccr binds (pybind11 types) that holds C++ state, by name. Without
    scenario support (the PyPI-only build) Scenario is a stateless stub whose calls raise
    the missing-toml++ message, so it has nothing to check."""
    return sorted(name for name in dir(pyccr._pyccr)
                  if isinstance(getattr(pyccr._pyccr, name), type)
                  and type(getattr(pyccr._pyccr, name)).__name__ == "pybind11_type"
                  and (pyccr.HAS_SCENARIOS or name != "Scenario"))


def test_every_bound_class_is_covered():
    expected = {"Robot", "Solver", "ForwardResult", "IkResult", "Path", "PaperPath", "CirclePath", "LinePath",
                "WaypointPath", "SampledPath", "TipJacobians", "Disks", "CableLengths", "CableConfiguration",
                "RateResult", "StepResult"} | ({"Scenario"} if pyccr.HAS_SCENARIOS else set())
    assert expected <= set(bound_classes())


@pytest.mark.parametrize("name", bound_classes())
def test_uninitialised_objects_raise_instead_of_crashing(name):
    """Class.__new__(Class) then every method and property, repr included: CcrError (or
    TypeError for a wrong call), never a crash. Run in a child interpreter, so that a
    segfault fails this test instead of ending the test run."""
    code = textwrap.dedent(f"""
        import inspect, pyccr
        cls = getattr(pyccr._pyccr, {name!r})
        obj = cls.__new__(cls)
        tried = 0
        for attr, value in inspect.getmembers(cls):
            if attr.startswith("__") and attr not in ("__repr__", "__str__", "__eq__", "__hash__"):
                continue
            tried += 1
            try:
                getattr(obj, attr)() if callable(getattr(cls, attr)) else getattr(obj, attr)
            except (pyccr.CcrError, TypeError) as e:
                if isinstance(e, pyccr.CcrError):
                    assert "was never initialised" in str(e), (attr, str(e))
            else:
                if attr not in ("__hash__", "__eq__"):
                    raise AssertionError(attr + " did not raise")
        print("tried", tried)
    """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, f"{name}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    if name != "Scenario" or pyccr.HAS_SCENARIOS:
        assert "tried" in p.stdout


def test_uninitialised_robot_as_an_argument():
    robot = pyccr.Robot.__new__(pyccr.Robot)
    with pytest.raises(pyccr.CcrError, match="this pyccr.Robot was never initialised"):
        repr(robot)
    with pytest.raises(pyccr.CcrError, match="never initialised"):
        pyccr.Solver(robot)


@requires_scenarios
def test_a_dict_that_contains_itself():
    d = {"robot": {"lengths": [0.3]}}
    d["robot"]["again"] = d
    with pytest.raises(pyccr.CcrError, match="nested deeper than 64 levels"):
        pyccr.load_scenario(d)
    lst = []
    lst.append(lst)
    with pytest.raises(pyccr.CcrError, match="does it contain itself"):
        pyccr.load_scenario({"robot": {"lengths": lst}})


@pytest.mark.parametrize("call, message", [
    (lambda r: r.backbone(Q9, per_section=10**9), "per_section: must be an integer in 1..100000, got 1000000000"),
    (lambda r: r.backbone(Q9, per_section=2**70), "per_section: must be an integer in 1..100000"),
    (lambda r: r.backbone(Q9, per_section=0), "per_section: must be an integer in 1..100000, got 0"),
    (lambda r: r.backbone(Q9, per_section=2.5), "per_section: must be an integer in 1..100000, got 2.5"),
    (lambda r: r.backbone(Q9, per_section=True), "per_section: must be an integer"),
    (lambda r: pyccr.paper_cables(10**9, 0.01), "sections: must be an integer in 1..10000"),
    (lambda r: pyccr.constant_disk_cables(-1, 0.01), "sections: must be an integer in 1..10000, got -1"),
    (lambda r: pyccr.Robot([0.3], cable_model="discrete", disk_gaps=10**7),
     "disk_gaps: must be an integer in 1..1000000, got 10000000"),
])
def test_size_arguments_are_bounded(paper_robot, call, message):
    with pytest.raises(pyccr.CcrError) as info:
        call(paper_robot)
    assert message in str(info.value)


@pytest.mark.parametrize("value", [math.nan, 1.0, 0, "yes", None, np.float64("nan")])
@pytest.mark.parametrize("name", ["shared_holes", "dynamic"])
def test_booleans_must_be_bools(name, value):
    with pytest.raises(pyccr.CcrError, match=f"{name}: expected True or False"):
        pyccr.Robot([0.3], **{name: value})


def test_run_start_on_path_must_be_a_bool(paper_robot, q_paper):
    with pytest.raises(pyccr.CcrError, match="start_on_path: expected True or False, got nan"):
        pyccr.Solver(paper_robot).run(pyccr.PaperPath(), q_paper, 0.0, 0.01, start_on_path=math.nan)


def test_booleans_accept_bools():
    assert pyccr.Robot([0.3], shared_holes=np.bool_(True)).shared_holes
    assert pyccr.Robot([0.3], dynamic=True).is_dynamic
    with pytest.raises(pyccr.CcrError, match="dynamic: expected True or False, got nan"):
        pyccr.paper_robot(math.nan)


@requires_scenarios
@pytest.mark.parametrize("special", ["fifo", "/dev/zero", "/dev/urandom", "dir"])
def test_load_scenario_reads_only_regular_files(tmp_path, special):
    if special == "fifo":
        path = tmp_path / "s.toml"
        os.mkfifo(path)
        rule = "is a FIFO (named pipe), not a scenario file"
    elif special == "dir":
        path, rule = tmp_path, "is a directory, not a scenario file"
    else:
        path, rule = special, "is a character device, not a scenario file"
    with pytest.raises(pyccr.CcrError) as info:
        pyccr.load_scenario(str(path))
    assert str(info.value) == f"{path}: {rule} (a scenario file must be a regular file)"


@requires_scenarios
def test_load_scenario_size_cap(tmp_path):
    big = tmp_path / "big.toml"
    with open(big, "wb") as f:
        f.truncate(16 * 2**20 + 1)
    with pytest.raises(pyccr.CcrError, match="a scenario file may hold at most 16777216 bytes"):
        pyccr.load_scenario(big)


@requires_scenarios
def test_outputs_refuse_inputs_and_special_files(tmp_path):
    scenario = tmp_path / "s.toml"
    scenario.write_text(pyccr.paper_scenario_toml().replace("duration = 6.283185307179586", "duration = 0.02"))
    before = scenario.read_bytes()
    sc = pyccr.load_scenario(scenario)
    with pytest.raises(pyccr.CcrError, match="an input of the run"):
        pyccr.run_scenario_to_files(sc, str(scenario))
    with pytest.raises(pyccr.CcrError, match="an input of the run"):
        pyccr.run_scenario_to_files(sc, str(tmp_path / "out.csv"), str(scenario))
    assert scenario.read_bytes() == before
    os.mkfifo(tmp_path / "fifo.csv")
    with pytest.raises(pyccr.CcrError, match="it is a FIFO"):
        pyccr.run_scenario_to_files(sc, str(tmp_path / "fifo.csv"))
    with pytest.raises(pyccr.CcrError, match="it is a character device"):
        pyccr.run_scenario_to_files(sc, "/dev/null", "")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.csv", "s.toml"]


def test_save_run_refuses_special_files(tmp_path, paper_robot, q_paper):
    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.05)
    os.mkfifo(tmp_path / "fifo.csv")
    with pytest.raises(pyccr.CcrError, match="not a regular file"):
        plot.save_run(tmp_path / "fifo.csv", run, paper_robot)
    assert stat.S_ISFIFO(os.lstat(tmp_path / "fifo.csv").st_mode)
    csv, side, _frames = plot.save_run(tmp_path / "run.csv", run, paper_robot)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.csv", "run.csv", "run.json", "run_frames.json"]
    assert json.loads(side.read_text())["csv_sha256"] == __import__("hashlib").sha256(csv.read_bytes()).hexdigest()


def test_readers_check_the_pair(tmp_path, paper_robot, q_paper):
    solver = pyccr.Solver(paper_robot, dt=1e-2)
    a = solver.run(pyccr.PaperPath(), q_paper, 0.0, 0.05)
    b = solver.run(pyccr.PaperPath(), q_paper, 0.0, 0.08)
    plot.save_run(tmp_path / "a.csv", a, paper_robot)
    plot.save_run(tmp_path / "b.csv", b, paper_robot)
    assert list(plot.read_run(tmp_path / "a.csv")) == list(a)
    # The CSV of one run beside the sidecar of the other: every reader says so.
    (tmp_path / "a.csv").write_bytes((tmp_path / "b.csv").read_bytes())
    for read in (plot.read_run, plot.read_sidecar):
        with pytest.raises(pyccr.CcrError, match="a.json does not describe .*a.csv: the sidecar records the CSV's SHA-256"):
            read(tmp_path / "a.csv")
    with pytest.raises(pyccr.CcrError, match="does not describe"):
        plot.plot_run(tmp_path / "a.csv", tmp_path / "figures")
    # A sidecar without a checksum (older files) is read as before.
    side = json.loads((tmp_path / "a.json").read_text())
    del side["csv_sha256"]
    (tmp_path / "a.json").write_text(json.dumps(side))
    assert plot.read_sidecar(tmp_path / "a.csv")["csv"] == "a.csv"


@requires_scenarios
def test_readers_check_ccr_io_pairs(tmp_path):
    short = pyccr.paper_scenario(["solver.duration=0.05"])
    longer = pyccr.paper_scenario(["solver.duration=0.08"])
    pyccr.run_scenario_to_files(short, str(tmp_path / "run.csv"))
    assert plot.read_sidecar(tmp_path / "run.csv")["csv_sha256"]
    pyccr.run_scenario_to_files(longer, str(tmp_path / "other.csv"))
    os.replace(tmp_path / "other.csv", tmp_path / "run.csv")
    with pytest.raises(pyccr.CcrError, match="does not describe"):
        plot.read_run(tmp_path / "run.csv")


def test_paper_robot_carries_the_paper_limits(paper_robot):
    limits = paper_robot.limits
    np.testing.assert_allclose(limits["s_min"], 0.2 * paper_robot.lengths)
    np.testing.assert_allclose(limits["s_max"], 3.0 * paper_robot.lengths)
    result = pyccr.Solver(paper_robot).solve_to([10.0, 10.0, 10.0], Q9)
    assert result.status == pyccr.Status.unreachable
    s = paper_robot.forward(result.q).arc_lengths
    assert np.all(s <= 3.0 * paper_robot.lengths * (1 + 1e-9))


@requires_scenarios
def test_paper_robot_matches_paper_toml(paper_robot):
    robot = pyccr.paper_scenario().robot
    for key in ("s_min", "s_max", "beta_max", "kappa_max"):
        np.testing.assert_array_equal(robot.limits[key], paper_robot.limits[key])
    assert robot.cable_travel == paper_robot.cable_travel


def test_inverse_map_reports_a_common_pull_it_cannot_follow():
    robot = pyccr.Robot([0.3], chart="inextensible", cables=pyccr.constant_disk_cables(1, 0.01))
    delta = robot.cable_lengths([0.5, 0.2]).delta
    assert robot.configuration_from_cables(delta).status == pyccr.Status.ok
    inverse = robot.configuration_from_cables(delta + 0.012)  # 4 % of L0
    assert inverse.status == pyccr.Status.unreachable
    assert inverse.arc_lengths[0] == pytest.approx(0.3 - 0.012)
    np.testing.assert_allclose(inverse.q, [0.5, 0.2], atol=1e-12)


def test_write_frames_refuses_special_files(tmp_path, paper_robot, q_paper):
    """Robot.write_frames writes under the output rules: a FIFO (which a plain write would
    block on) or a device is refused, a regular file is replaced whole."""
    Q = np.asarray([q_paper, q_paper])
    os.mkfifo(tmp_path / "fifo.json")
    with pytest.raises(pyccr.CcrError, match="FIFO"):
        paper_robot.write_frames(str(tmp_path / "fifo.json"), Q, [0.0, 1.0])
    assert stat.S_ISFIFO(os.lstat(tmp_path / "fifo.json").st_mode)
    target = tmp_path / "frames.json"
    target.write_text("old")
    paper_robot.write_frames(str(target), Q, [0.0, 1.0])
    assert json.loads(target.read_text())["seg_end"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.json", "frames.json"]
