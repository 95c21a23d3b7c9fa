"""Cable lengths, their Jacobian and products, the inverse map, against NumPy closed forms."""

import math

import numpy as np
import pytest

import pyccr
from conftest import random_paper_q


def test_eq19_section1_cables():
    """Eq. (19): with the arc at L0, cable k of section 1 shortens by r beta cos(theta - sigma)."""
    r = 0.01
    L = [0.3, 0.5, 0.7]
    robot = pyccr.Robot(L, cables=pyccr.paper_cables(3, r), shared_holes=True)
    sigma = np.array([0.0, 2 * math.pi / 3, -2 * math.pi / 3])
    for beta, theta in [(0.3, 0.2), (-0.8, 2.0), (1.2, -1.0)]:
        q = np.array([beta / L[0], beta, theta, 1e-3, 1e-3 * L[1], 0.0, 1e-3, 1e-3 * L[2], 0.0])
        out = robot.cable_lengths(q)
        expected = r * beta * np.cos(theta - sigma)
        np.testing.assert_allclose(out.delta[:3], expected, rtol=1e-12, atol=1e-16)
        np.testing.assert_allclose(out.delta_bend[:3], expected, rtol=1e-12, atol=1e-16)
        np.testing.assert_allclose(out.length[:3], L[0] - expected, rtol=1e-14)
        # Three cables at 120 degrees: their bending-only changes sum to zero.
        assert abs(out.delta_bend[:3].sum()) < 1e-16


def test_continuous_cables_against_numpy(rng):
    """Eqs. (20)-(23) generalised: a cable of section j changes by the sum over sections
    1..j of r beta_i cos(theta_i - sigma) (absolute angles) plus its arc-length change."""
    L = np.array([0.3, 0.5, 0.7])
    cables = pyccr.constant_disk_cables(3, 0.012)
    for angles in ["absolute", "relative"]:
        robot = pyccr.Robot(L, angles=angles, cables=cables)
        for _ in range(10):
            q = random_paper_q(rng, 3, L).reshape(3, 3)
            kappa, beta, theta = q.T
            th = np.cumsum(theta) if angles == "relative" else theta
            s = beta / kappa
            out = robot.cable_lengths(q.ravel())
            for j, (sec, r, sigma) in enumerate(cables):
                sec = int(sec)
                bend = np.sum(r * beta[:sec] * np.cos(th[:sec] - sigma))
                np.testing.assert_allclose(out.delta_bend[j], bend, rtol=1e-11, atol=1e-15)
                np.testing.assert_allclose(out.delta[j], L[:sec].sum() - s[:sec].sum() + bend, rtol=1e-11,
                                           atol=1e-15)


def test_discrete_model_approaches_continuous(rng):
    L = [0.3, 0.5]
    q = random_paper_q(rng, 2, L)
    cont = pyccr.Robot(L, cables=pyccr.varied_disk_cables([0.01, 0.008]))
    disc = pyccr.Robot(L, cables=pyccr.varied_disk_cables([0.01, 0.008]), cable_model="discrete", disk_gaps=2000)
    np.testing.assert_allclose(disc.cable_lengths(q).length, cont.cable_lengths(q).length, rtol=1e-6)
    coarse = pyccr.Robot(L, cables=pyccr.varied_disk_cables([0.01, 0.008]), cable_model="discrete", disk_gaps=3)
    assert np.all(coarse.cable_lengths(q).length < cont.cable_lengths(q).length)  # chords are shorter


@pytest.mark.parametrize("chart", ["paper", "inextensible", "exponential"])
def test_cable_jacobian_and_products(rng, chart):
    L = [0.3, 0.5, 0.7]
    robot = pyccr.Robot(L, chart=chart, angles="relative" if chart != "exponential" else "absolute",
                        cables=pyccr.constant_disk_cables(3, 0.01))
    q = random_paper_q(rng, 3, L) if chart == "paper" else rng.uniform(-1, 1, robot.dof)
    J = robot.cable_jacobian(q)
    assert J.shape == (9, robot.dof)
    h = 1e-6
    fd = np.empty_like(J)
    for c in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[c] = h
        fd[:, c] = (robot.cable_lengths(q + dq).length - robot.cable_lengths(q - dq).length) / (2 * h)
    np.testing.assert_allclose(J, fd, atol=1e-7 * max(1.0, np.abs(J).max()))
    d = robot.dof_per_section
    assert np.all(J[:3, d:] == 0.0)  # section-1 cables do not see sections 2, 3
    qdot = rng.normal(size=robot.dof)
    y = rng.normal(size=9)
    np.testing.assert_allclose(robot.cable_length_rates(q, qdot), J @ qdot, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(robot.cable_jacobian_transpose_times(q, y), J.T @ y, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("chart,angles", [("paper", "relative"), ("paper", "absolute"),
                                          ("exponential_extensible", "absolute")])
def test_configuration_from_cables_round_trip(rng, chart, angles):
    L = [0.3, 0.5, 0.7]
    robot = pyccr.Robot(L, chart=chart, angles=angles, cables=pyccr.varied_disk_cables([0.01, 0.009, 0.008]))
    if chart == "paper":
        q = random_paper_q(rng, 3, L)
    else:
        q = np.array([[rng.uniform(-1, 1), rng.uniform(-1, 1), l * rng.uniform(0.7, 1.3)] for l in L]).ravel()
    delta = robot.cable_lengths(q).delta
    inverse = robot.configuration_from_cables(delta)
    q2, arcs = inverse.q, inverse.arc_lengths
    assert inverse.status == pyccr.Status.ok
    np.testing.assert_allclose(robot.tip_position(q2), robot.tip_position(q), atol=1e-12)
    np.testing.assert_allclose(arcs, robot.forward(q).arc_lengths, rtol=1e-10)
    np.testing.assert_allclose(robot.cable_lengths(q2).delta, delta, atol=1e-13)


def test_motor_angles():
    delta = np.array([[0.001, -0.002], [0.0, 0.003]])
    np.testing.assert_allclose(pyccr.motor_angles(delta, 0.005), delta / 0.005)
    with pytest.raises(pyccr.CcrError, match="spool_radius"):
        pyccr.motor_angles(delta, 0.0)


def test_presets():
    c = pyccr.paper_cables(3, 0.01)
    assert c.shape == (9, 3)
    np.testing.assert_array_equal(c[:, 0], [1, 1, 1, 2, 2, 2, 3, 3, 3])
    np.testing.assert_allclose(c[:3, 2], [0.0, 2 * math.pi / 3, -2 * math.pi / 3])
    k = pyccr.constant_disk_cables(3, 0.01)
    angles = np.sort(np.mod(k[:, 2], 2 * math.pi))
    np.testing.assert_allclose(np.diff(angles), 2 * math.pi / 9, atol=1e-12)  # nine evenly spread holes
    v = pyccr.varied_disk_cables([0.01, 0.02])
    np.testing.assert_allclose(v[:, 1], [0.01] * 3 + [0.02] * 3)
    robot = pyccr.Robot([0.3, 0.5, 0.7], cables=k)
    np.testing.assert_allclose(robot.cable_rest_lengths, [0.3] * 3 + [0.8] * 3 + [1.5] * 3)
    assert robot.cable_numbers == [1, 2, 3] * 3
