#!/usr/bin/env python3
"""The NumPy baseline of bench/run.sh: one RK4 CLIK step of eq. (17) as a user would
write it from the paper in plain NumPy (paper chart (kappa, beta, theta), relative
angles, n = 3, the paper's path eq. (24)), timed per step with time.perf_counter.

The same algorithm as the plain-Eigen baseline (bench/baseline.hpp): the chain of
eqs. (8)-(11) with Rz/Ry matrices and the 1/kappa positions of eq. (2), the Jacobian by
the product rule over the chain, the damped pseudoinverse J^T (J J^T + lambda^2 I)^-1
with an explicit 9 x 9 null-space projector, RK4 with h = 1 ms, Kp = 10, lambda = 1e-3.

    bench/numpy_clik.py [--steps K] [--check] [--json]

Prints mean, p50, p99 and worst per step [us]. --check compares the trajectory with
pyccr's solver (when importable). Only for timing: ccr's tests define correctness.
"""

import argparse
import json
import sys
import time

import numpy as np

LAMBDA = 1e-3
KP = 10.0
H = 1e-3


def rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def drz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[-s, -c, 0.0], [c, -s, 0.0], [0.0, 0.0, 0.0]])


def ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def dry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[-s, 0.0, c], [0.0, 0.0, 0.0], [-c, 0.0, -s]])


def arc(k, b):
    """Eq. (2): tip of a section in its own frame."""
    return np.array([(1.0 - np.cos(b)) / k, 0.0, np.sin(b) / k])


def arc_dk(k, b):
    return -arc(k, b) / k


def arc_db(k, b):
    return np.array([np.sin(b) / k, 0.0, np.cos(b) / k])


def tip_and_jacobian(q):
    """Tip position and its 3 x 9 Jacobian, eqs. (8)-(11) by the product rule."""
    n = len(q) // 3
    F = [np.eye(3)]  # frame before section i
    for i in range(n):
        F.append(F[i] @ rz(q[3 * i + 2]) @ ry(q[3 * i + 1]))
    x = np.zeros(3)
    for i in range(n):
        x += F[i] @ rz(q[3 * i + 2]) @ arc(q[3 * i], q[3 * i + 1])
    J = np.zeros((3, 3 * n))
    for j in range(n):
        k, b, t = q[3 * j], q[3 * j + 1], q[3 * j + 2]
        dT = F[j] @ drz(t)
        dB = F[j] @ rz(t) @ dry(b)
        dk = F[j] @ rz(t) @ arc_dk(k, b)
        db = F[j] @ rz(t) @ arc_db(k, b)
        dt = dT @ arc(k, b)
        for i in range(j + 1, n):
            rest_t = dT @ ry(b)
            rest_b = dB
            for l in range(j + 1, i):
                step = rz(q[3 * l + 2]) @ ry(q[3 * l + 1])
                rest_t = rest_t @ step
                rest_b = rest_b @ step
            term = rz(q[3 * i + 2]) @ arc(q[3 * i], q[3 * i + 1])
            dt = dt + rest_t @ term
            db = db + rest_b @ term
        J[:, 3 * j] = dk
        J[:, 3 * j + 1] = db
        J[:, 3 * j + 2] = dt
    return x, J


def paper_path(t):
    """Eq. (24) and its velocity."""
    xd = np.array([0.6 + 0.2 * np.sin(t), 0.1 + 0.5 * np.cos(t), 0.4 - 0.1 * np.cos(t)])
    vd = np.array([0.2 * np.cos(t), -0.5 * np.sin(t), 0.1 * np.sin(t)])
    return xd, vd


def rate(t, q, q0dot):
    """Eq. (17) with an explicit pseudoinverse and projector."""
    xd, vd = paper_path(t)
    x, J = tip_and_jacobian(q)
    pinv = J.T @ np.linalg.inv(J @ J.T + LAMBDA**2 * np.eye(3))
    null = np.eye(len(q)) - pinv @ J
    return pinv @ (vd + KP * (xd - x)) + null @ q0dot


def step(t, q, q0dot):
    """One RK4 step."""
    k1 = rate(t, q, q0dot)
    k2 = rate(t + H / 2, q + H / 2 * k1, q0dot)
    k3 = rate(t + H / 2, q + H / 2 * k2, q0dot)
    k4 = rate(t + H, q + H * k3, q0dot)
    return q + H / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def start_on_path(q):
    """Damped Newton iterations to the path's start (what bench's baseline does with solve_to)."""
    target = paper_path(0.0)[0]
    for _ in range(200):
        x, J = tip_and_jacobian(q)
        e = target - x
        if np.linalg.norm(e) < 1e-12:
            break
        lam = max(LAMBDA, min(0.1, np.linalg.norm(e)))
        dq = J.T @ np.linalg.solve(J @ J.T + lam**2 * np.eye(3), e)
        norm = np.linalg.norm(dq)
        if norm > 0.2:
            dq *= 0.2 / norm
        q = q + dq
    return q


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=3000, help="timed steps (default 3000)")
    ap.add_argument("--check", action="store_true", help="compare 100 steps with pyccr's solver")
    ap.add_argument("--json", action="store_true", help="print the statistics as JSON")
    args = ap.parse_args()

    q_start = start_on_path(np.array([1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5]))
    q0dot = np.zeros(9)
    for _ in range(50):  # warm up
        step(0.0, q_start, q0dot)
    times = np.empty(args.steps)
    q, t = q_start.copy(), 0.0
    for k in range(args.steps):
        if k % 4096 == 0:  # the same bounded stretch of the path as ccr_bench
            q, t = q_start.copy(), 0.0
        t0 = time.perf_counter()
        q = step(t, q, q0dot)
        times[k] = time.perf_counter() - t0
        t += H
    us = times * 1e6
    stats = {
        "steps": args.steps,
        "mean_us": float(us.mean()),
        "p50_us": float(np.percentile(us, 50)),
        "p99_us": float(np.percentile(us, 99)),
        "worst_us": float(us.max()),
        "numpy": np.__version__,
        "python": sys.version.split()[0],
    }
    x, _ = tip_and_jacobian(q)
    stats["tracking_error_m"] = float(np.linalg.norm(paper_path(t)[0] - x))

    if args.check:
        try:
            import pyccr
        except ImportError:
            stats["check"] = "pyccr not importable"
        else:
            solver = pyccr.Solver(pyccr.paper_robot(), dt=H, gain=KP, damping=LAMBDA, enforce_limits=False)
            path = pyccr.PaperPath()
            qa, qb, t = q_start.copy(), q_start.copy(), 0.0
            for _ in range(100):
                qa = step(t, qa, q0dot)
                qb = solver.step(t, qb, path).q
                t += H
            stats["check_max_dq_vs_pyccr"] = float(np.max(np.abs(qa - qb)))

    if args.json:
        print(json.dumps(stats))
    else:
        for key, value in stats.items():
            print(f"{key:>24}: {value}")


if __name__ == "__main__":
    main()
