"""Forward kinematics and tip Jacobians against closed forms written in NumPy."""

import math

import numpy as np
import pytest

import pyccr
from conftest import arc_rotation, arc_tip, chain, paper_sections, random_paper_q, rot_y, rot_z


def test_straight_robot_tip_is_on_the_axis():
    lengths = [0.3, 0.5, 0.7]
    for chart, q in [
        ("inextensible", np.zeros(6)),
        ("exponential", np.zeros(6)),
        ("exponential_extensible", np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.5, 0.0, 0.0, 0.7])),
    ]:
        robot = pyccr.Robot(lengths, chart=chart)
        np.testing.assert_allclose(robot.tip_position(q), [0.0, 0.0, 1.5], rtol=0, atol=1e-15)
        np.testing.assert_allclose(robot.forward(q).tip_rotation, np.eye(3), atol=1e-15)
    # The paper chart cannot be straight; 1e-8 from it, the tip is on the axis to O(kappa L^2).
    robot = pyccr.Robot(lengths)
    kappa = 1e-8
    q = np.array([[kappa, kappa * L, 0.3] for L in lengths]).ravel()
    np.testing.assert_allclose(robot.tip_position(q), [0.0, 0.0, 1.5], atol=kappa * 1.5**2)


def test_near_straight_is_reported():
    robot = pyccr.Robot([0.3, 0.5], chart="inextensible")
    assert robot.forward(np.zeros(4)).status == pyccr.Status.near_singular
    assert robot.forward([0.1, 0.0, 0.2, 1.0]).status == pyccr.Status.ok


@pytest.mark.parametrize("theta", [0.0, 0.7, -2.5])
@pytest.mark.parametrize("beta", [1e-8, 0.3, math.pi / 2, 2.9])
def test_single_arc_closed_form(beta, theta):
    L = 0.4
    s = 0.37
    robot = pyccr.Robot([L])
    q = [beta / s, beta, theta]
    f = robot.forward(q)
    g = 2 * math.sin(beta / 2) ** 2 / beta  # (1 - cos b) / b, without its cancellation near b = 0
    expected = s * np.array([g * math.cos(theta), g * math.sin(theta), math.sin(beta) / beta])
    np.testing.assert_allclose(f.tip_position, expected, rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(f.tip_rotation, arc_rotation(beta, theta), atol=1e-14)
    np.testing.assert_allclose(f.arc_lengths, [s], rtol=1e-15)
    # The inextensible chart at the same bend, arc length L.
    inext = pyccr.Robot([L], chart="inextensible")
    np.testing.assert_allclose(inext.tip_position([beta, theta]), arc_tip(L, beta, theta), rtol=1e-13, atol=1e-16)


def test_quarter_circle():
    L = 0.5
    robot = pyccr.Robot([L], chart="inextensible")
    r = L / (math.pi / 2)
    np.testing.assert_allclose(robot.tip_position([math.pi / 2, 0.0]), [r, 0.0, r], rtol=1e-14)


@pytest.mark.parametrize("angles", ["absolute", "relative"])
def test_chain_against_numpy(rng, angles):
    lengths = [0.3, 0.5, 0.7]
    robot = pyccr.Robot(lengths, angles=angles)
    for _ in range(20):
        q = random_paper_q(rng, 3, lengths)
        p, R = chain(paper_sections(q, angles))
        f = robot.forward(q)
        np.testing.assert_allclose(f.tip_position, p, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(f.tip_rotation, R, atol=1e-13)
        # Section end frames.
        p1, R1 = chain(paper_sections(q, angles)[:1])
        np.testing.assert_allclose(f.section_positions[0], p1, atol=1e-14)
        np.testing.assert_allclose(f.section_rotations[0], R1, atol=1e-14)


def test_relative_and_absolute_angles_describe_the_same_robot(rng):
    lengths = [0.3, 0.5, 0.7]
    rel = pyccr.Robot(lengths, angles="relative")
    ab = pyccr.Robot(lengths, angles="absolute")
    q = random_paper_q(rng, 3, lengths).reshape(3, 3)
    q_abs = q.copy()
    q_abs[:, 2] = np.cumsum(q[:, 2])
    np.testing.assert_allclose(rel.tip_position(q.ravel()), ab.tip_position(q_abs.ravel()), rtol=1e-13)


def test_base_and_tool_transforms(rng):
    Rb = arc_rotation(0.4, 1.1)
    pb = np.array([0.1, -0.2, 0.3])
    tool = np.array([0.0, 0.01, 0.05])
    plain = pyccr.Robot([0.3, 0.5])
    moved = pyccr.Robot([0.3, 0.5], base_rotation=Rb, base_position=pb, tool_offset=tool)
    q = random_paper_q(rng, 2, [0.3, 0.5])
    f = plain.forward(q)
    expected = pb + Rb @ (f.tip_position + f.tip_rotation @ tool)
    np.testing.assert_allclose(moved.tip_position(q), expected, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("chart", ["paper", "inextensible", "exponential", "exponential_extensible"])
def test_jacobians_against_finite_differences(rng, chart):
    lengths = [0.3, 0.5, 0.7]
    robot = pyccr.Robot(lengths, chart=chart)
    if chart == "paper":
        q = random_paper_q(rng, 3, lengths)
    elif chart == "exponential_extensible":
        q = np.array([[rng.uniform(-1, 1), rng.uniform(-1, 1), L * rng.uniform(0.8, 1.2)] for L in lengths]).ravel()
    else:
        q = rng.uniform(-1.0, 1.0, robot.dof)
    jacobians = robot.tip_jacobians(q)
    Jx, Jw = jacobians.J_x_q, jacobians.J_w_q
    np.testing.assert_array_equal(robot.tip_jacobian(q), Jx)
    h = 1e-6
    fd_x = np.empty_like(Jx)
    fd_w = np.empty_like(Jw)
    R0 = robot.forward(q).tip_rotation
    for c in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[c] = h
        fd_x[:, c] = (robot.tip_position(q + dq) - robot.tip_position(q - dq)) / (2 * h)
        dR = (robot.forward(q + dq).tip_rotation - robot.forward(q - dq).tip_rotation) / (2 * h)
        W = dR @ R0.T  # [w]x in the world frame
        fd_w[:, c] = [W[2, 1], W[0, 2], W[1, 0]]
    scale = max(1.0, np.abs(Jx).max())
    np.testing.assert_allclose(Jx, fd_x, atol=1e-7 * scale)
    np.testing.assert_allclose(Jw, fd_w, atol=1e-7 * max(1.0, np.abs(Jw).max()))


def test_backbone_frames(q_paper, paper_robot):
    frames = paper_robot.backbone(q_paper, per_section=8)
    assert frames.shape == (1 + 3 * 8, 4, 4)
    np.testing.assert_allclose(frames[0], np.eye(4))
    f = paper_robot.forward(q_paper)
    for i in range(3):
        end = frames[(i + 1) * 8]
        np.testing.assert_allclose(end[:3, 3], f.section_positions[i], atol=1e-14)
        np.testing.assert_allclose(end[:3, :3], f.section_rotations[i], atol=1e-14)
    np.testing.assert_allclose(frames[:, 3, :], np.tile([0.0, 0.0, 0.0, 1.0], (25, 1)))
    rows = pyccr.frames_as_rows(frames)
    assert rows.shape == (25, 16)
    # Column-major flattening of each 4x4.
    np.testing.assert_array_equal(rows, frames.transpose(0, 2, 1).reshape(25, 16))


def test_paper_frames_are_turned_torsion_free_frames(q_paper, paper_robot):
    paper = paper_robot.paper_frames(q_paper)
    f = paper_robot.forward(q_paper)
    theta_abs = np.cumsum(q_paper.reshape(3, 3)[:, 2])  # the paper robot uses relative angles
    for i in range(3):
        np.testing.assert_allclose(paper[i, :3, :3], f.section_rotations[i] @ rot_z(theta_abs[i]), atol=1e-14)
        np.testing.assert_allclose(paper[i, :3, 3], f.section_positions[i], atol=1e-15)
    # Eqs. (8)-(11): the chain of Rz(theta_i) Ry(beta_i) with relative angles, no untwist.
    R = np.eye(3)
    for i, (_, b, th) in enumerate(q_paper.reshape(3, 3)):
        R = R @ rot_z(th) @ rot_y(b)
        np.testing.assert_allclose(paper[i, :3, :3], R, atol=1e-13)


def test_shapes_and_dtypes(q_paper, paper_robot):
    f = paper_robot.forward(q_paper)
    assert f.tip_position.shape == (3,) and f.tip_position.dtype == np.float64
    assert f.tip_rotation.shape == (3, 3)
    assert f.section_rotations.shape == (3, 3, 3)
    assert f.section_positions.shape == (3, 3)
    assert f.arc_lengths.shape == (3,)
    assert isinstance(f.status, pyccr.Status)
    assert paper_robot.tip_jacobian(q_paper).shape == (3, 9)
    assert paper_robot.tip_jacobian(q_paper).dtype == np.float64
    assert paper_robot.paper_frames(q_paper).shape == (3, 4, 4)
    assert "tip_position" in repr(f)
