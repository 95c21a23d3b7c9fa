"""A Python API without surprises (issue 14): the angle convention in sight, one style of
result object for single calls (the old tuple and dict forms deprecated, still working),
Status printing its name, Solver.run's q and qdot, Robot.replace, robot.cables with int
sections, and the duplicate-hole message numbered from 1."""

from __future__ import annotations

import enum

import numpy as np
import pytest

import pyccr


def inextensible_robot():
    return pyccr.Robot([0.3, 0.5], chart="inextensible", angles="relative",
                       cables=pyccr.constant_disk_cables(2, 0.01))


# ---------------------------------------------------------------------------
# The angle convention in sight


def test_robot_repr_always_shows_the_angle_convention(paper_robot):
    assert "angles='relative'" in repr(paper_robot)
    assert "angles='absolute'" in repr(pyccr.Robot(paper_robot.lengths))
    assert "angles='absolute'" in repr(pyccr.Robot([0.3], chart="exponential"))
    assert "shared_holes" in repr(paper_robot)
    disc = pyccr.Robot([0.3], cables=[(1, 0.01, 0.0)], cable_model="discrete", disk_gaps=4, disk_thickness=0.002)
    assert "discrete, disk_gaps=4, disk_thickness=0.002" in repr(disc)


def test_the_same_q_in_both_conventions_is_another_shape(paper_robot, q_paper):
    """The surprise of issue 14: Robot(lengths) is absolute, paper_robot() relative."""
    absolute = pyccr.Robot(paper_robot.lengths)
    gap = np.linalg.norm(absolute.tip_position(q_paper) - paper_robot.tip_position(q_paper))
    assert gap > 0.05
    assert absolute.forward(q_paper).angles == "absolute" and paper_robot.forward(q_paper).angles == "relative"


def single_call_results(robot, q):
    """Every single call's result at q (robot with three cables per section)."""
    solver = pyccr.Solver(robot, dt=1e-3)
    path = pyccr.CirclePath(center=robot.tip_position(q), radius=0.01)
    delta = robot.cable_lengths(q).delta
    return {
        "forward": robot.forward(q),
        "tip_jacobians": robot.tip_jacobians(q),
        "disks": robot.disks(q),
        "cable_lengths": robot.cable_lengths(q),
        "configuration_from_cables": robot.configuration_from_cables(delta),
        "rate": solver.rate(0.0, q, path),
        "step": solver.step(0.0, q, path),
        "solve_to": solver.solve_to(robot.tip_position(q), q),
        "run": solver.run(path, q, 0.0, 0.01, start_on_path=False),
    }


@pytest.mark.parametrize("make, q", [(pyccr.paper_robot, np.array([2.0, 0.3, 0.1, 1.5, 0.5, 1.0, 1.0, 0.4, -0.5])),
                                     (inextensible_robot, np.array([0.4, 0.3, 0.5, -1.0]))])
def test_every_result_object_carries_the_convention(make, q):
    robot = make()
    for name, result in single_call_results(robot, q).items():
        assert (result.chart, result.angles) == (robot.chart, robot.angles), name
        assert f"angles='{robot.angles}'" in repr(result), name
        if name != "run":
            assert isinstance(result.status, pyccr.Status), name


def test_torsion_free_frames_are_documented_where_they_are_read():
    for field in (pyccr.ForwardResult.tip_rotation, pyccr.ForwardResult.section_rotations):
        doc = field.__doc__
        assert "torsion-free" in doc and "relative angles" in doc and "paper_frames" in doc
    assert "torsion-free frames even with relative angles" in pyccr.Robot.forward.__doc__.replace("\n", " ")


def test_torsion_free_frames_with_relative_angles(paper_robot, q_paper):
    """section_rotations are the torsion-free frames: the paper's frames are them turned by
    the absolute angle Theta_i about their tangent (so they differ with relative angles)."""
    f = paper_robot.forward(q_paper)
    paper = paper_robot.paper_frames(q_paper)
    theta_abs = np.cumsum(q_paper.reshape(3, 3)[:, 2])
    for i in range(3):
        c, s = np.cos(theta_abs[i]), np.sin(theta_abs[i])
        Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        np.testing.assert_allclose(paper[i, :3, :3], f.section_rotations[i] @ Rz, atol=1e-14)
        assert np.abs(paper[i, :3, :3] - f.section_rotations[i]).max() > 1e-3


# ---------------------------------------------------------------------------
# Status prints its name


def test_status_is_an_int_enum_that_prints_its_name(capsys):
    assert issubclass(pyccr.Status, enum.IntEnum)
    assert str(pyccr.Status.ok) == "ok" and f"{pyccr.Status.near_singular}" == "near_singular"
    print(pyccr.Status.limit_active)
    assert capsys.readouterr().out == "limit_active\n"
    assert f"{pyccr.Status.unreachable:d}" == "3" and int(pyccr.Status.invalid_input) == 4
    assert pyccr.Status(5) is pyccr.Status.cap_reached and pyccr.Status.ok == 0
    assert f"{pyccr.Status.ok:>6}" == "    ok"


def test_batch_statuses_are_int8_codes_and_documented(paper_robot, q_paper):
    out = paper_robot.cable_lengths_batch([q_paper])
    assert out["status"].dtype == np.int8
    assert pyccr.Status(int(out["status"][0])) == paper_robot.cable_lengths(q_paper).status
    for doc in (pyccr.Robot.cable_lengths_batch.__doc__, pyccr.Solver.run.__doc__):
        assert "0 ok, 1 limit_active, 2 near_singular, 3 unreachable, 4 invalid_input, 5 cap_reached" in \
            doc.replace("\n", " ")


# ---------------------------------------------------------------------------
# The old tuple and dict forms: deprecated, still working


def test_old_forms_still_work_with_a_deprecation_warning(paper_robot, q_paper):
    r = single_call_results(paper_robot, q_paper)
    with pytest.deprecated_call():
        length = paper_robot.cable_lengths(q_paper)["length"]
    np.testing.assert_array_equal(length, r["cable_lengths"].length)
    assert "delta" in r["cable_lengths"] and r["cable_lengths"].keys() == ["length", "delta", "delta_bend", "status"]
    with pytest.raises(KeyError):
        with pytest.deprecated_call():
            r["cable_lengths"]["q"]
    with pytest.deprecated_call():
        q, arcs, status = r["configuration_from_cables"]
    assert (q is r["configuration_from_cables"].q and arcs is r["configuration_from_cables"].arc_lengths
            and status == r["configuration_from_cables"].status)
    with pytest.deprecated_call():
        assert r["configuration_from_cables"][2] == status and r["configuration_from_cables"][-3] is q
    with pytest.deprecated_call():
        Jx, Jw = r["tip_jacobians"]
    assert Jx is r["tip_jacobians"].J_x_q and Jw is r["tip_jacobians"].J_w_q
    with pytest.deprecated_call():
        qdot, status = r["rate"]
    assert qdot is r["rate"].qdot
    with pytest.deprecated_call():
        q1, status = r["step"]
    assert q1 is r["step"].q
    with pytest.deprecated_call():
        q, ik = r["solve_to"]
    assert q is r["solve_to"].q and ik.iterations == r["solve_to"].iterations
    with pytest.raises(IndexError):
        with pytest.deprecated_call():
            r["step"][2]


# ---------------------------------------------------------------------------
# Solver.run: the mapping, q and qdot


@pytest.mark.parametrize("chart, angles", [("paper", "relative"), ("inextensible", "absolute"),
                                           ("exponential", "absolute")])
def test_run_has_q_and_qdot(chart, angles):
    L = np.array([0.3, 0.5])
    robot = pyccr.Robot(L, chart=chart, angles=angles, cables=pyccr.constant_disk_cables(2, 0.01))
    q0 = {"paper": [2.0, 0.6, 0.3, 1.0, 0.5, 0.4], "inextensible": [0.6, 0.3, 0.5, 0.4],
          "exponential": [0.5, 0.3, 0.4, -0.2]}[chart]
    solver = pyccr.Solver(robot, dt=1e-3)
    run = solver.run(pyccr.CirclePath(center=robot.tip_position(q0), radius=0.02), q0, 0.0, 0.2,
                     start_on_path=False)
    rows = len(run["t_s"])
    assert isinstance(run, dict) and list(run)[0] == "t_s" and "q" not in run  # the CSV's columns only
    assert run.q.shape == (rows, robot.dof) and run.qdot.shape == (rows, robot.dof)
    np.testing.assert_array_equal(run.t, run["t_s"])
    # q is the configuration of the columns, written in the robot's chart.
    for i in range(1, 3):
        d = robot.dof_per_section
        beta, theta = run[f"beta{i}_rad"], run[f"theta{i}_rad"]
        if chart == "paper":
            expected = np.stack([run[f"kappa{i}_1pm"], beta, theta], 1)
        elif chart == "inextensible":
            expected = np.stack([beta, theta], 1)
        else:
            expected = np.stack([beta * np.cos(theta), beta * np.sin(theta)], 1)
        np.testing.assert_allclose(run.q[:, (i - 1) * d:i * d], expected, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(robot.tip_positions(run.q), np.stack([run["x_m"], run["y_m"], run["z_m"]], 1),
                               atol=1e-14)
    # qdot is dq/dt: central differences of q over the rows (dt = 1 ms) agree to O(dt^2).
    dq = (run.q[2:] - run.q[:-2]) / (run["t_s"][2:] - run["t_s"][:-2])[:, None]
    np.testing.assert_allclose(run.qdot[1:-1], dq, rtol=1e-3, atol=1e-4 * np.abs(run.qdot).max())
    assert "RunResult(rows=" in repr(run)


def test_run_result_pickles(paper_robot, q_paper):
    import pickle

    run = pyccr.Solver(paper_robot, dt=1e-2).run(pyccr.PaperPath(), q_paper, 0.0, 0.05)
    back = pickle.loads(pickle.dumps(run))
    np.testing.assert_array_equal(back.q, run.q)
    assert back.angles == "relative" and list(back) == list(run)


# ---------------------------------------------------------------------------
# Robot.replace and robot.cables


def test_replace_changes_the_given_fields_and_keeps_the_rest(paper_robot, q_paper):
    disc = paper_robot.replace(cable_model="discrete", disk_gaps=10)
    assert disc.cable_model == "discrete" and disc.disk_gaps == 10
    assert paper_robot.cable_model == "continuous"  # immutable
    assert disc.shared_holes and disc.angles == "relative" and disc.chart == "paper"
    assert disc.cables == paper_robot.cables
    for key in ("s_min", "s_max", "beta_max", "kappa_max"):
        np.testing.assert_array_equal(disc.limits[key], paper_robot.limits[key])
    np.testing.assert_array_equal(disc.lengths, paper_robot.lengths)
    assert disc.cable_lengths(q_paper).length[0] < paper_robot.cable_lengths(q_paper).length[0]  # chords
    mounted = pyccr.Robot([0.3, 0.2, 0.1], base_position=[0.1, 0.2, 0.3], cables=[(1, 0.01, 0.0)])
    moved = mounted.replace(chart="inextensible", base_rotation=None)
    np.testing.assert_array_equal(moved.base_position, [0.1, 0.2, 0.3])
    assert moved.replace(dynamic=True).is_dynamic and not moved.is_dynamic
    assert moved.replace(dynamic=True).replace(disk_gaps=3).is_dynamic
    with pytest.raises(pyccr.CcrError, match="unknown field 'disk_gap'"):
        paper_robot.replace(disk_gap=3)
    with pytest.raises(pyccr.CcrError, match="one entry per section"):
        paper_robot.replace(lengths=[0.3, 0.5], cables=pyccr.paper_cables(2, 0.01))  # 3 sections' limits
    assert paper_robot.replace(lengths=[0.3, 0.5], limits=None, cables=pyccr.paper_cables(2, 0.01)).n == 2


def test_rebuilding_without_shared_holes_names_the_cables_from_1(paper_robot):
    with pytest.raises(pyccr.CcrError, match=r"cable 1 and cable 4 \(numbered from 1\) share a hole"):
        pyccr.Robot(paper_robot.lengths, cables=paper_robot.cables)


def test_cables_have_int_sections(paper_robot):
    cables = paper_robot.cables
    assert len(cables) == 9
    assert all(type(c.section) is int for c in cables)
    assert [c.section for c in cables] == [1, 1, 1, 2, 2, 2, 3, 3, 3]
    assert isinstance(cables[1], pyccr.Cable) and cables[1][:2] == (1, 0.01)
    assert cables[1].angle == pytest.approx(2 * np.pi / 3, rel=1e-15)
    np.testing.assert_array_equal(np.asarray(cables), pyccr.paper_cables(3, 0.01))
    section, radius, angle = cables[4]
    assert (section, radius, angle) == (2, 0.01, cables[4].angle)
    assert pyccr.Robot(paper_robot.lengths, cables=cables, shared_holes=True).cables == cables
