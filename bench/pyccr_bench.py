#!/usr/bin/env python3
"""pyccr's side of bench/run.sh: a whole trajectory in one call and batch forward
kinematics, timed with time.perf_counter (best of several repeats, since a shared
machine only ever adds time).

- trajectory: Solver.run on the paper's robot and path (eq. 24), 1 ms RK4 steps,
  enforce_limits off (the budget case), recording only the first and last instants;
  reported per step, to compare with ccr_bench --case clik_run (the same C++ call).
- batch FK: Robot.tip_positions over 10^6 configurations (K, 9) of the bench's robot
  (L0 = 0.3, 0.4, 0.5 m, paper chart, absolute angles), per configuration, to compare
  with ccr_bench --case fk.

    bench/pyccr_bench.py [--seconds T] [--configs K] [--repeats R] [--json]
"""

import argparse
import json
import time

import numpy as np
import pyccr


def best_of(repeats, call):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated time of the trajectory [s] (default 2)")
    ap.add_argument("--configs", type=int, default=1_000_000, help="configurations of the batch FK (default 1e6)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    # Whole trajectory: the paper robot, as ccr_bench --case clik_run.
    robot = pyccr.paper_robot()
    solver = pyccr.Solver(robot, dt=1e-3, enforce_limits=False)
    path = pyccr.PaperPath()
    q0 = np.array([1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5])
    steps = int(round(args.seconds / 1e-3))
    run = lambda: solver.run(path, q0, 0.0, args.seconds, record_every=steps)  # noqa: E731
    run()  # warm up (and check that it runs)
    per_step_ns = best_of(args.repeats, run) / steps * 1e9

    # Batch FK: the bench's robot, bent configurations like ccr_bench's.
    bench_robot = pyccr.Robot([0.3, 0.4, 0.5], chart="paper", angles="absolute",
                              cables=pyccr.paper_cables(3, 0.01), shared_holes=True)
    rng = np.random.default_rng(7)
    K = args.configs
    Q = np.empty((K, 9))
    for i, L in enumerate([0.3, 0.4, 0.5]):
        beta = 0.4 + 0.2 * np.sin(i) + rng.uniform(-0.1, 0.1, K)
        Q[:, 3 * i] = beta / L
        Q[:, 3 * i + 1] = beta
        Q[:, 3 * i + 2] = 0.7 * i + rng.uniform(-0.1, 0.1, K)
    bench_robot.tip_positions(Q[:1000])
    per_config_ns = best_of(args.repeats, lambda: bench_robot.tip_positions(Q)) / K * 1e9

    stats = {
        "trajectory_steps": steps,
        "trajectory_ns_per_step": per_step_ns,
        "batch_fk_configs": K,
        "batch_fk_ns_per_config": per_config_ns,
        "pyccr": pyccr.__version__,
    }
    if args.json:
        print(json.dumps(stats))
    else:
        for key, value in stats.items():
            print(f"{key:>24}: {value}")


if __name__ == "__main__":
    main()
