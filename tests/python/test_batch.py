"""Batch calls equal per-call results; fixed-size and Dynamic instantiations agree."""

import os
import signal
import time

import numpy as np
import pytest

import pyccr
from conftest import chain, paper_sections, random_paper_q


def test_batch_equals_per_call(rng, paper_robot):
    Q = np.array([random_paper_q(rng, 3, [0.3, 0.5, 0.7]) for _ in range(50)])
    P = paper_robot.tip_positions(Q)
    J = paper_robot.tip_jacobian_batch(Q)
    C = paper_robot.cable_lengths_batch(Q)
    assert P.shape == (50, 3) and J.shape == (50, 3, 9)
    assert C["length"].shape == (50, 9) and C["status"].shape == (50,) and C["status"].dtype == np.int8
    for k in range(50):
        np.testing.assert_array_equal(P[k], paper_robot.tip_position(Q[k]))
        np.testing.assert_array_equal(J[k], paper_robot.tip_jacobian(Q[k]))
        single = paper_robot.cable_lengths(Q[k])
        for key in ("length", "delta", "delta_bend"):
            np.testing.assert_array_equal(C[key][k], getattr(single, key))
        assert C["status"][k] == single.status


def test_empty_batch(paper_robot):
    assert paper_robot.tip_positions(np.zeros((0, 9))).shape == (0, 3)
    assert paper_robot.tip_positions([]).shape == (0, 3)  # an empty list of rows
    with pytest.raises(pyccr.CcrError, match=r"Q: expected shape \(K, m=9\), got \(0,\)"):
        paper_robot.tip_positions(np.zeros(0))
    assert paper_robot.tip_jacobian_batch(np.zeros((0, 9))).shape == (0, 3, 9)


def test_batch_error_names_the_row(rng, paper_robot):
    Q = np.array([random_paper_q(rng, 3, [0.3, 0.5, 0.7]) for _ in range(5)])
    Q[3, 0] = 0.0  # kappa = 0: outside the paper chart
    with pytest.raises(pyccr.CcrError, match=r"Q\[3\]: section 1 has kappa = 0"):
        paper_robot.tip_positions(Q)
    Q[3, 0] = np.nan
    with pytest.raises(pyccr.CcrError, match=r"Q\[3\]\[0\] is NaN"):
        paper_robot.cable_lengths_batch(Q)


@pytest.mark.parametrize("n", [1, 2, 4])
def test_only_three_sections_are_fixed(n):
    robot = pyccr.Robot(list(np.linspace(0.3, 0.6, n)))
    assert robot.is_dynamic and "N=Dynamic" in repr(robot)


def test_fixed_and_dynamic_agree(rng):
    n = 3
    L = list(np.linspace(0.3, 0.6, n))
    kw = dict(angles="relative", cables=pyccr.constant_disk_cables(n, 0.01))
    fixed = pyccr.Robot(L, **kw)
    dyn = pyccr.Robot(L, dynamic=True, **kw)
    assert not fixed.is_dynamic and dyn.is_dynamic
    assert "N=Dynamic" in repr(dyn) and f"N={n}" in repr(fixed)
    Q = np.array([random_paper_q(rng, n, L) for _ in range(20)])
    tol = dict(rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(dyn.tip_positions(Q), fixed.tip_positions(Q), **tol)
    np.testing.assert_allclose(dyn.tip_jacobian_batch(Q), fixed.tip_jacobian_batch(Q), **tol)
    for key in ("length", "delta", "delta_bend"):
        np.testing.assert_allclose(dyn.cable_lengths_batch(Q)[key], fixed.cable_lengths_batch(Q)[key], **tol)
    np.testing.assert_allclose(dyn.cable_jacobian(Q[0]), fixed.cable_jacobian(Q[0]), **tol)
    # The solver too.
    path = pyccr.CirclePath(center=fixed.tip_position(Q[0]) + [0, 0, -0.01], radius=0.01, omega=2.0)
    runs = [pyccr.Solver(r, dt=2e-3).run(path, Q[0], 0.0, 0.2, record_every=5) for r in (fixed, dyn)]
    for key in runs[0]:
        np.testing.assert_allclose(runs[1][key], runs[0][key], rtol=1e-12, atol=1e-13)


def test_five_sections_run_dynamic(rng):
    L = [0.2, 0.25, 0.3, 0.35, 0.4]
    robot = pyccr.Robot(L, angles="relative")
    assert robot.is_dynamic and robot.n == 5 and robot.dof == 15
    Q = np.array([random_paper_q(rng, 5, L) for _ in range(10)])
    for q, p in zip(Q, robot.tip_positions(Q)):
        np.testing.assert_allclose(p, chain(paper_sections(q, "relative"))[0], rtol=1e-12, atol=1e-14)


def test_many_cables_fall_back_to_dynamic():
    cables = [(1, 0.01, a) for a in np.linspace(0, 6, 5)]  # 5 cables on one section > 4 per section
    robot = pyccr.Robot([0.3], cables=cables)
    assert robot.is_dynamic and robot.cable_count == 5


def test_batch_threads_give_the_same_results(rng, paper_robot):
    # 26 chunks of 64, a partial packet: enough work for 3 threads (8 chunks each).
    Q = np.array([random_paper_q(rng, 3, [0.3, 0.5, 0.7]) for _ in range(1601)])
    one = paper_robot.tip_positions(Q, threads=1)
    for k in (0, 500, 1000):
        np.testing.assert_array_equal(one[k], paper_robot.tip_position(Q[k]))
    for threads in (2, 3, None):
        np.testing.assert_array_equal(paper_robot.tip_positions(Q, threads=threads), one)
        np.testing.assert_array_equal(paper_robot.tip_jacobian_batch(Q, threads=threads),
                                      paper_robot.tip_jacobian_batch(Q, threads=1))
        np.testing.assert_array_equal(paper_robot.cable_lengths_batch(Q, threads=threads)["delta"],
                                      paper_robot.cable_lengths_batch(Q, threads=1)["delta"])


@pytest.mark.parametrize("bad", [0, -1, 2.5, "two"])
def test_batch_threads_must_be_a_positive_int(paper_robot, bad):
    with pytest.raises(pyccr.CcrError, match="threads"):
        paper_robot.tip_positions(np.zeros((0, 9)), threads=bad)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
def test_batch_threads_work_in_a_forked_child(rng, paper_robot):
    # The parent's pool of threads does not survive fork(); the child gets a pool of its own.
    Q = np.array([random_paper_q(rng, 3, [0.3, 0.5, 0.7]) for _ in range(2048)])
    want = paper_robot.tip_positions(Q, threads=2)  # starts the parent's pool
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: a two-thread batch, then its verdict through the pipe
        try:
            same = np.array_equal(paper_robot.tip_positions(Q, threads=2), want)
            os.write(write, b"1" if same else b"0")
        finally:
            os._exit(0)
    os.close(write)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        done, _ = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        time.sleep(0.05)
    else:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        pytest.fail("the forked child's batch call hung")
    assert os.read(read, 1) == b"1"
    os.close(read)
