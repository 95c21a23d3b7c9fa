"""pyccr's statics (docs/statics.md): Robot(mechanics=...), Robot.statics, Robot.tensions and
their batch versions, checked against what does not share their derivation: the closed
form without load (the moment of the tensions over EI), the exact arc under a pure tip
moment, the stationarity of the total potential (central differences of an energy written
here), the global balance of forces, and the round trip tensions -> shape -> tensions."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyccr
from conftest import ROOT

E, NU, RO = 54e9, 0.3, 0.7e-3
EI = E * math.pi / 4 * RO**4
GJ = E / (2 * (1 + NU)) * math.pi / 2 * RO**4
ANGLES = np.radians([90.0, -30.0, 210.0])
R = 0.01


def benchmark(**mechanics) -> pyccr.Robot:
    """tdcr-modeling's benchmark robot (issue 25) in the exponential chart."""
    cables = [(j, R, a) for j in (1, 2) for a in ANGLES]
    spec = {"youngs_modulus": E, "poisson_ratio": NU, "outer_radius": RO}
    spec.update(mechanics)
    return pyccr.Robot([0.2, 0.2], chart="exponential", cables=cables, shared_holes=True, mechanics=spec)


def holes():
    """(k, 3) hole offsets r_k in the disk frame, in robot.cables' order."""
    return np.array([[R * math.cos(a), R * math.sin(a), 0.0] for _ in (1, 2) for a in ANGLES])


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def section_pose(u, length):
    """exp(length (v, u)) with v = e3 (inextensible, no shear): R and p, by Rodrigues."""
    w = np.asarray(u, dtype=float) * length
    v = np.array([0.0, 0.0, length])
    th = np.linalg.norm(w)
    W = hat(w)
    if th < 1e-9:
        return np.eye(3) + W + W @ W / 2, v + W @ v / 2 + W @ W @ v / 6
    rot = np.eye(3) + math.sin(th) / th * W + (1 - math.cos(th)) / th**2 * W @ W
    V = np.eye(3) + (1 - math.cos(th)) / th**2 * W + (th - math.sin(th)) / th**3 * W @ W
    return rot, V @ v


def tip_of(x, pieces):
    """The tip of the chain of 2 pieces arcs of constant strain x[3 j: 3 j + 3], each 0.2 / pieces long."""
    Rg, p = np.eye(3), np.zeros(3)
    for j in range(2 * pieces):
        Rj, pj = section_pose(x[3 * j:3 * j + 3], 0.2 / pieces)
        p = p + Rg @ pj
        Rg = Rg @ Rj
    return p


def potential(x, tau, force, pieces):
    """U + sum tau_k l_k - f . p_tip over the robot's pieces (each section `pieces` arcs of
    constant strain, of length 0.2 / pieces): elastic energy, the cables' work (hole paths
    of tangent e3 + u x r, continuous routing) and a force fixed in space at the tip."""
    h = 0.2 / pieces
    U = sum(h / 2 * (EI * (x[3 * j] ** 2 + x[3 * j + 1] ** 2) + GJ * x[3 * j + 2] ** 2) for j in range(2 * pieces))
    r = holes()
    lengths = np.zeros(6)
    for k in range(6):
        for j in range(pieces if k < 3 else 2 * pieces):  # cables 1-3 end on section 1, 4-6 run on through section 2
            u = x[3 * j:3 * j + 3]
            lengths[k] += h * np.linalg.norm(np.array([0, 0, 1.0]) + np.cross(u, r[k]))
    return U + tau @ lengths - np.asarray(force) @ tip_of(x, pieces)


def test_no_load_is_the_closed_form():
    for pieces in (1, 2, 3):
        robot = benchmark(pieces=pieces)
        tau = np.array([1.0, 0.2, 0.0, 0.5, 0.0, 0.3])
        res = robot.statics(tau)
        assert res.status == pyccr.StaticsStatus.converged
        assert len(res.strains) == 3 * 2 * pieces
        r = holes()
        for i in range(2):
            through = range(6) if i == 0 else range(3, 6)
            mx = sum(tau[k] * r[k, 1] for k in through)
            my = sum(tau[k] * r[k, 0] for k in through)
            for j in range(pieces):  # every piece of the section the same constant curvature
                at = 3 * (i * pieces + j)
                np.testing.assert_allclose(res.strains[at:at + 3], [-mx / EI, my / EI, 0.0], atol=1e-9)
        # The tip: forward kinematics of the shape's configuration, and the chain written here.
        np.testing.assert_allclose(res.tip_position, robot.tip_position(res.q), atol=1e-12)
        np.testing.assert_allclose(res.tip_position, tip_of(res.strains, pieces), atol=1e-12)


def test_a_pure_tip_moment_bends_the_robot_into_one_exact_arc():
    # No tension, a moment M about the base x axis: the internal moment is M everywhere, so
    # the curvature is M / EI along the whole robot (order 0 is exact): the arc of angle
    # phi = M L / EI in the y-z plane, turning e3 towards -y.
    robot = benchmark()
    M = 0.01
    res = robot.statics(np.zeros(6), wrench=[0, 0, 0, M, 0, 0])
    assert res.status == pyccr.StaticsStatus.converged
    kappa, L = M / EI, 0.4
    phi = kappa * L
    np.testing.assert_allclose(res.tip_position, [0, -(1 - math.cos(phi)) / kappa, math.sin(phi) / kappa], atol=1e-10)


def test_the_answer_makes_the_total_potential_stationary():
    # Central differences of the potential written above, at the answer: every derivative
    # is zero to the differences' error, against the size of its terms.
    for pieces in (1, 2):
        robot = benchmark(pieces=pieces)
        assert robot.mechanics["pieces"] == pieces
        tau = np.array([2.0, 0.0, 0.5, 0.0, 1.5, 0.0])
        force = np.array([0.04, -0.03, -0.05])
        res = robot.statics(tau, wrench=np.r_[force, 0, 0, 0])
        assert res.status == pyccr.StaticsStatus.converged
        x = np.asarray(res.strains)
        size = 3 * 2 * pieces
        assert x.shape == (size,)
        h = 1e-5
        scale = (EI * np.abs(x).max() * 0.2 + 1e-3) / pieces
        for j in range(size):
            e = np.zeros(size)
            e[j] = h
            d = (potential(x + e, tau, force, pieces) - potential(x - e, tau, force, pieces)) / (2 * h)
            assert abs(d) < 1e-6 * scale, (pieces, j, d, scale)
        # And the straight robot is not stationary under that load (the check can fail).
        e0 = np.eye(size)[0] * h
        d0 = (potential(e0, tau, force, pieces) - potential(-e0, tau, force, pieces)) / (2 * h)
        assert abs(d0) > 1e-3 * scale


def test_the_base_wrench_balances_the_loads_the_weight_and_the_cables():
    # Disks of 2 g (no backbone mass): the weight is 2 sections x 10 disks x 2 g x g. The
    # backbone's force on the base is the tip force and the weight less the cables' pull
    # where they leave the base (tension along each hole's tangent there).
    robot = benchmark(disk_mass=0.002)
    g = np.array([0.0, -9.81, 0.0])
    tau = np.array([0.5, 1.0, 0.0, 0.0, 0.8, 0.2])
    force, moment = np.array([0.02, 0.0, -0.03]), np.array([0.0, 0.004, 0.0])
    res = robot.statics(tau, wrench=np.r_[force, moment], gravity=g)
    assert res.status == pyccr.StaticsStatus.converged
    u0 = np.asarray(res.strains[:3])
    pull = np.zeros(3)
    for k, r in enumerate(holes()):
        t = np.array([0, 0, 1.0]) + np.cross(u0, r)
        pull += tau[k] * t / np.linalg.norm(t)
    weight = 20 * 0.002 * g
    np.testing.assert_allclose(res.base_wrench[:3], force + weight - pull, atol=1e-12)
    # Without weight, the moment about the base origin as well.
    res = robot.statics(tau, wrench=np.r_[force, moment], gravity=[0, 0, 0])
    u0 = np.asarray(res.strains[:3])
    m = moment + np.cross(res.tip_position, force)
    for k, r in enumerate(holes()):
        t = np.array([0, 0, 1.0]) + np.cross(u0, r)
        m -= np.cross(r, tau[k] * t / np.linalg.norm(t))
    np.testing.assert_allclose(res.base_wrench[3:], m, atol=1e-12)


def test_round_trip_tensions_shape_tensions():
    # Continuous routing: equal tensions on a section's three evenly spaced cables bend
    # nothing, so the tensions of smallest norm >= 0 that hold the shape are the given ones
    # less each section's smallest; they hold the same shape.
    robot = benchmark()
    tau = np.array([1.5, 0.7, 0.9, 2.0, 1.2, 1.6])
    shape = robot.statics(tau)
    held = robot.tensions(shape.q)
    assert held.status == pyccr.TensionStatus.ok
    expected = np.r_[tau[:3] - tau[:3].min(), tau[3:] - tau[3:].min()]
    np.testing.assert_allclose(held.tensions, expected, atol=1e-9)
    again = robot.statics(held.tensions)
    np.testing.assert_allclose(again.tip_position, shape.tip_position, atol=1e-12)


def test_tensions_under_a_wrench_hold_the_loaded_shape():
    # In the plane of the 90 deg cables (y-z): a tip force along y bends without twist, so
    # with one piece per section the loaded shape is a configuration of the chart (with more
    # its pieces differ: no constant-curvature configuration); its tensions under the same
    # force hold the robot there.
    robot = benchmark(pieces=1)
    wrench = [0, 0.03, 0, 0, 0, 0]
    shape = robot.statics([1.0, 0, 0, 0.6, 0, 0], wrench=wrench)
    assert shape.status == pyccr.StaticsStatus.converged and shape.q_status == pyccr.Status.ok
    held = robot.tensions(shape.q, wrench=wrench)
    assert held.status == pyccr.TensionStatus.ok
    again = robot.statics(held.tensions, wrench=wrench)
    np.testing.assert_allclose(again.tip_position, shape.tip_position, atol=1e-9)


def test_cables_only_pull_an_infeasible_shape_names_its_cable():
    # Bending towards the 90 deg holes takes 1 N on section 1's 90 deg cable; with tau_max =
    # 0.1 N for every cable that shape cannot be held.
    free = benchmark()
    shape = free.statics([1.0, 0, 0, 0, 0, 0])
    capped = benchmark(tau_max=0.1)
    held = capped.tensions(shape.q)
    assert held.status == pyccr.TensionStatus.infeasible
    assert held.binding_cable in (0, 3) and held.at_upper  # a 90 deg cable at its tau_max
    assert np.all(held.tensions <= 0.1 + 1e-15) and np.all(held.tensions >= 0)


def test_the_batches_are_the_single_calls():
    robot = benchmark(disk_mass=0.001)
    rng = np.random.default_rng(25)
    T = rng.uniform(0, 3, (12, 6))
    W = np.c_[rng.uniform(-0.03, 0.03, (12, 3)), np.zeros((12, 3))]
    G = np.tile([0.0, -9.81, 0.0], (12, 1))
    batch = robot.statics_batch(T, wrenches=W, gravity=G, warm_start=False)
    for k in range(12):
        one = robot.statics(T[k], wrench=W[k], gravity=G[k])
        assert batch.status[k] == int(one.status)
        np.testing.assert_array_equal(batch.strains[k], one.strains)
        np.testing.assert_array_equal(batch.tip_position[k], one.tip_position)
        np.testing.assert_array_equal(batch.base_wrench[k], one.base_wrench)
    # Warm-started along the rows: the same equilibria (to the solver's tolerance).
    warm = robot.statics_batch(T, wrenches=W, gravity=[0.0, -9.81, 0.0])
    np.testing.assert_allclose(warm.tip_position, batch.tip_position, atol=1e-9)
    Q = np.array([robot.statics(t).q for t in T])
    tb = robot.tensions_batch(Q)
    for k in range(12):
        one = robot.tensions(Q[k])
        assert tb.status[k] == int(one.status)
        np.testing.assert_array_equal(tb.tensions[k], one.tensions)


def test_mechanics_round_trip_and_bad_input():
    robot = benchmark(tau_min=[0.1] * 6, tau_max=5.0, disk_mass=0.001)
    m = robot.mechanics
    np.testing.assert_array_equal(m["youngs_modulus"], [E, E])
    np.testing.assert_array_equal(m["tau_min"], [0.1] * 6)
    np.testing.assert_array_equal(m["tau_max"], [5.0] * 6)
    assert pyccr.Robot([0.2]).mechanics is None
    with pytest.raises(pyccr.CcrError, match="the robot has no mechanics"):
        pyccr.Robot([0.2, 0.2], chart="exponential").statics([])
    with pytest.raises(pyccr.CcrError, match=r"mechanics.sections\[1\].outer_radius"):
        benchmark(outer_radius=[-1.0, RO])
    with pytest.raises(pyccr.CcrError, match="must be in \\(-1, 0.5\\]"):
        benchmark(poisson_ratio=0.7)
    with pytest.raises(pyccr.CcrError, match="unknown key 'youngs'"):
        benchmark(youngs=1.0)
    with pytest.raises(pyccr.CcrError, match=r"mechanics.tensions\[2\].tau_max"):
        benchmark(tau_min=1.0, tau_max=[2, 0.5, 2, 2, 2, 2])
    with pytest.raises(pyccr.CcrError, match="continuous routing only"):
        pyccr.Robot([0.2], chart="exponential", cables=[(1, R, 0.0)], cable_model="discrete",
                    mechanics={"bending_stiffness": 1e-2, "torsional_stiffness": 1e-2})
    with pytest.raises(pyccr.CcrError, match="tau"):
        robot.statics([1.0, 2.0])
    with pytest.raises(pyccr.CcrError, match="wrench"):
        robot.statics(np.zeros(6), wrench=[0, 0, np.nan, 0, 0, 0])
    assert robot.statics([-1.0, 0, 0, 0, 0, 0]).status == pyccr.StaticsStatus.invalid_input


def test_a_statics_scenario_runs_with_its_tension_and_loaded_tip_columns():
    if not pyccr.HAS_SCENARIOS:
        pytest.skip("pyccr built without scenario support")
    sc = pyccr.load_scenario(str(ROOT / "scenarios" / "statics_tdcr.toml"), ["solver.duration=0.1"])
    run, _ = pyccr.run_scenario(sc)
    assert list(run) == sc.columns
    for name in ("tau1_1_N", "tau2_3_N", "xl_m", "yl_m", "zl_m", "statics_status"):
        assert name in run
    assert np.all(run["statics_status"] == 0)
    # The weight (along -y) pulls the loaded tip below the kinematic one.
    assert np.all(run["yl_m"] < run["y_m"])


def test_the_figures_draw_the_tensions_and_the_loaded_robot(tmp_path):
    if not pyccr.HAS_SCENARIOS:
        pytest.skip("pyccr built without scenario support")
    from pyccr import plot

    sc = pyccr.load_scenario(str(ROOT / "scenarios" / "statics_tdcr.toml"), ["solver.duration=0.2"])
    csv = tmp_path / "run.csv"
    pyccr.run_scenario_to_files(sc, str(csv), str(tmp_path / "run.json"), str(plot.frames_path(csv)), frame_count=3)
    names = {p.name for p in plot.plot_run(csv, tmp_path / "fig", instants=3)}
    assert {"tensions.png", "loaded_robot.png", "robot_3d.png"} <= names
    # The sidecar's loads, as the run reads them: linear between the times, held outside.
    wrenches, gravity = plot.loads_at(plot.read_sidecar(csv), [0.5, 1.5, 9.0])
    np.testing.assert_allclose(wrenches[:, :3], [[0.025, 0, 0], [0.025, 0.025, -0.025], [0, 0.05, -0.05]])
    np.testing.assert_allclose(wrenches[:, 3:], 0)
    np.testing.assert_allclose(gravity, [[0, -9.81, 0]] * 3)
    # The robot the figures compute the loaded shapes with has the file's mechanics.
    robot = plot.robot_from_sidecar(plot.read_sidecar(csv))
    np.testing.assert_allclose(robot.mechanics["outer_radius"], [RO, RO])
