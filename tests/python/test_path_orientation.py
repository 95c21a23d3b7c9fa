"""A desired tool direction or rotation per path point (slerp), followed by the direction
and pose tasks: the interpolation against closed forms, runs that track a rotating
direction, the desired-orientation columns, and the bad inputs."""

import math

import numpy as np
import pytest

import pyccr
from conftest import ROOT, requires_scenarios


def tilted(angle, azimuth):
    return [math.sin(angle) * math.cos(azimuth), math.sin(angle) * math.sin(azimuth), math.cos(angle)]


def angle(a, b):
    return math.atan2(np.linalg.norm(np.cross(a, b)), float(np.dot(a, b)))


def quintic(s):
    return s ** 3 * (10 - 15 * s + 6 * s * s)


TIMES = [0.0, 1.5, 3.0, 4.5]
POINTS = [[0.0, 0.0, 0.57]] * 4
TILT = math.radians(25)
DIRECTIONS = [tilted(0, 0), tilted(TILT, 0), tilted(TILT, math.pi / 2), tilted(0, 0)]


def s_robot():
    """The robot of scenarios/direction_task.toml."""
    return pyccr.Robot([0.2, 0.2, 0.2], chart="exponential_extensible", cables=pyccr.constant_disk_cables(3, 0.008),
                       limits={"s_min": 0.1, "s_max": 0.3})


Q0 = [0.2, 0.0, 0.2, -0.2, 0.0, 0.2, 0.0, 0.0, 0.2]


def test_sampled_directions_turn_at_constant_speed():
    path = pyccr.SampledPath(TIMES, POINTS, directions=DIRECTIONS)
    np.testing.assert_allclose(path.directions, DIRECTIONS, rtol=0, atol=1e-15)
    assert path.rotations is None
    w1 = angle(DIRECTIONS[1], DIRECTIONS[2])
    for t in [1.5, 1.8, 2.5, 2.99]:
        d, rate, _, _ = path.orientation(t)
        assert angle(DIRECTIONS[1], d) == pytest.approx(w1 * (t - 1.5) / 1.5, abs=1e-14)
        assert np.linalg.norm(rate) == pytest.approx(w1 / 1.5, rel=1e-12)
    # The points exactly, at rest outside the times.
    d, rate, _, _ = path.orientation(3.0)
    assert list(d) == DIRECTIONS[2]
    d, rate, _, _ = path.orientation(10.0)
    assert list(d) == DIRECTIONS[3] and not rate.any()
    assert pyccr.SampledPath(TIMES, POINTS).orientation(1.0) is None


def test_waypoint_rotations_use_the_quintic_timing():
    rotations = [[1, 0, 0, 0], [math.cos(0.4), 0, math.sin(0.4), 0], [math.cos(0.4), math.sin(0.4), 0, 0],
                 [1, 0, 0, 0]]
    path = pyccr.WaypointPath(TIMES, POINTS, rotations=rotations)
    np.testing.assert_allclose(path.rotations, rotations, atol=1e-15)
    for t in [0.3, 0.75, 1.2]:
        _, _, R, w = path.orientation(t)
        # Rotation about y by 0.8 rad in all, travelled with the quintic shape.
        theta = 0.8 * quintic(t / 1.5)
        np.testing.assert_allclose(R, [[math.cos(theta), 0, math.sin(theta)], [0, 1, 0],
                                       [-math.sin(theta), 0, math.cos(theta)]], atol=1e-14)
        assert w[0] == pytest.approx(0, abs=1e-15) and w[2] == pytest.approx(0, abs=1e-15)


def test_direction_task_tracks_a_rotating_direction():
    robot = s_robot()
    path = pyccr.SampledPath(TIMES, POINTS, directions=DIRECTIONS)
    solver = pyccr.Solver(robot, task="direction", gain=10.0, limit_gain=0.5)
    run = solver.run(path, Q0, 0.0, 4.5, record_every=50, start_on_path=True)
    # The lag without the direction's rate fed forward would be |dz/dt| / Kp = 0.03 rad.
    assert run["eo_rad"].max() < 2e-4
    assert np.abs([run["ex_m"], run["ey_m"], run["ez_m"]]).max() < 1e-4
    for k in range(len(run["t_s"])):
        expected = path.orientation(run["t_s"][k])[0]
        np.testing.assert_allclose([run["dx_des"][k], run["dy_des"][k], run["dz_des"][k]], expected, atol=1e-15)


def test_pose_task_tracks_a_rotating_frame():
    robot = s_robot()
    rotations = []
    for d in DIRECTIONS:  # the shortest rotation taking z to d, as a quaternion
        half = angle([0, 0, 1], d) / 2
        axis = np.cross([0, 0, 1], d)
        axis = axis / np.linalg.norm(axis) if np.linalg.norm(axis) > 0 else np.zeros(3)
        rotations.append([math.cos(half), *(math.sin(half) * axis)])
    path = pyccr.SampledPath(TIMES, POINTS, rotations=rotations)
    run = pyccr.Solver(robot, task="pose", gain=10.0, limit_gain=0.5).run(path, Q0, 0.0, 4.5, record_every=50,
                                                                           start_on_path=True)
    assert run["eo_rad"].max() < 2e-4
    q = np.stack([run[c] for c in ("qw_des", "qx_des", "qy_des", "qz_des")], axis=1)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1, atol=1e-14)
    assert np.all(q[:, 0] >= 0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"directions": DIRECTIONS[:3]}, r"directions: expected shape \(K=4, 3\), got \(3, 3\)"),
        ({"directions": [[0, 0, 1], [0, 0, 2], [0, 0, 1], [0, 0, 1]]},
         r"directions\[1\] must have norm 1 \(within 0.001; it is then normalised\), got norm 2.0"),
        ({"directions": [[0, 0, 1], [0, 0, -1], [0, 0, 1], [0, 0, 1]]},
         r"path \(samples\): directions 1 and 2 are 180.000000 degrees apart; neighbours must be at most 179"),
        ({"directions": DIRECTIONS, "rotations": [[1, 0, 0, 0]] * 4}, r"give directions or rotations, not both"),
        ({"rotations": [[1, 0, 0]] * 4}, r"rotations: expected shape \(K=4, 4\)"),
        ({"rotations": [[1, 0, 0, float("nan")]] * 4}, r"rotations\[0\]\[3\] is NaN"),
    ],
)
def test_bad_orientations(kwargs, message):
    with pytest.raises(pyccr.CcrError, match=message):
        pyccr.SampledPath(TIMES, POINTS, **kwargs)


def test_a_task_that_cannot_follow_the_track_is_refused():
    robot = s_robot()
    directions = pyccr.SampledPath(TIMES, POINTS, directions=DIRECTIONS)
    with pytest.raises(pyccr.CcrError, match="path: it carries directions, which the position task does not follow"):
        pyccr.Solver(robot).run(directions, Q0, 0.0, 0.1)
    with pytest.raises(pyccr.CcrError, match="the pose task needs rotations"):
        pyccr.Solver(robot, task="pose").step(0.0, Q0, directions)


@requires_scenarios
def test_direction_path_scenario():
    sc = pyccr.load_scenario(str(ROOT / "scenarios" / "direction_path.toml"))
    assert sc.columns[sc.columns.index("status") + 1:sc.columns.index("status") + 5] == [
        "eo_rad", "dx_des", "dy_des", "dz_des"]
    trajectory, summary = pyccr.run_scenario(sc)
    assert trajectory["eo_rad"].max() < 1e-3
    assert summary["tracking_error_max"] < 1e-3
    path = sc.path
    assert isinstance(path, pyccr.WaypointPath) and path.directions.shape == (5, 3)
    for k in range(0, len(trajectory["t_s"]), 7):
        np.testing.assert_allclose([trajectory[c][k] for c in ("dx_des", "dy_des", "dz_des")],
                                   path.orientation(trajectory["t_s"][k])[0], atol=1e-15)
    with pytest.raises(pyccr.CcrError, match="path.directions: needs an orientation task"):
        pyccr.load_scenario(str(ROOT / "scenarios" / "direction_path.toml"), ["solver.task=position"])
