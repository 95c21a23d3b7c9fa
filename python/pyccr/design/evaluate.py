"""Evaluation of one design against the targets: which points the robot reaches by IK
(pyccr.Solver.solve_to, in C++ without the GIL) from several seeded starts, and what it
takes there (approach-direction error, sigma_min, cable travel, the entry port).

Deterministic: the starts come from numpy.random.default_rng((seed, point index)) only, so
one design and seed give the same Evaluation bit for bit in any process, with the same
build of pyccr (tests/python/test_design.py).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from .candidate import Design
from .problem import Problem, Targets

#: The IK's damped steps (docs/solver.md): the paper scenario's damping, a bounded iteration count.
IK_OPTIONS = dict(damping=1e-3, ik_max_iterations=200, ik_max_step=0.2, enforce_limits=True)


@dataclass(frozen=True)
class Evaluation:
    """What one design achieves. coverage: the fraction of target points reached (within
    the position tolerance, the approach-direction tolerance, through the entry port, with
    sigma_min above its floor and every cable within its travel). Over the reached points:
    the worst position error [m], the worst approach-direction error [rad], the smallest
    sigma_min of the tip position Jacobian [m/rad], the largest cable travel |Delta L| [m]
    (all nan when no point is reached). cost, total_length [m], motors: the design's cost.
    reached: one flag per task point (the points, then the region's); q: the configuration
    reaching each reached point (None for the others). volume: the design's workspace
    volume [m^3] when the targets ask for it (Targets.volume_samples), else nan."""

    coverage: float
    position_error: float
    direction_error: float
    sigma_min: float
    cable_travel: float
    cost: float
    total_length: float
    motors: int
    reached: List[bool]
    q: List[Optional[List[float]]]
    volume: float = math.nan

    def to_json(self) -> Dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: Dict[str, Any]) -> "Evaluation":
        return cls(**data)


def _segment_distance(points: np.ndarray, x: np.ndarray) -> float:
    """The distance [m] from x to the polyline through points (P, 3)."""
    a, b = points[:-1], points[1:]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", x - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - x, axis=1)))


def seed_configurations(robot, beta_max: float, seeds: int, rng: np.random.Generator) -> np.ndarray:
    """(seeds, m) starts: every section bent by up to 0.8 beta_max in a random plane; the
    first start nearly straight (bent 0.1 rad toward +x)."""
    n = robot.n
    beta = rng.uniform(0.0, 0.8 * beta_max, size=(seeds, n))
    beta[0] = 0.1
    theta = rng.uniform(-math.pi, math.pi, size=(seeds, n))
    theta[0] = 0.0
    if robot.chart == "inextensible":  # (beta, theta) per section
        return np.stack([beta, theta], axis=2).reshape(seeds, 2 * n)
    return np.stack([beta * np.cos(theta), beta * np.sin(theta)], axis=2).reshape(seeds, 2 * n)  # (u, v)


def requirements_met(robot, targets: Targets, q: np.ndarray, k: int) -> Optional[Dict[str, float]]:
    """The values at q (position error [m], direction error [rad], sigma_min [m/rad], cable
    travel [m]) if the robot at q meets every requirement of point k, else None."""
    f = robot.forward(q)
    position_error = float(np.linalg.norm(f.tip_position - targets.task_points[k]))
    if not position_error <= targets.tolerance:
        return None
    direction_error = 0.0
    direction = targets.direction(k)
    if direction is not None:
        z = f.tip_rotation[:, 2]
        direction_error = float(math.acos(min(1.0, max(-1.0, float(np.dot(z, direction))))))
        if not direction_error <= targets.angle_tolerance:
            return None
    if targets.port is not None:
        backbone = robot.backbone(q, per_section=16)[:, :3, 3]
        if not _segment_distance(backbone, targets.port) <= targets.port_tolerance:
            return None
    sigma = float(np.linalg.svd(robot.tip_jacobian(q), compute_uv=False)[-1])
    if not sigma >= targets.sigma_min_floor:
        return None
    travel = float(np.max(np.abs(robot.cable_lengths(q).delta)))
    if not travel <= targets.cable_travel * (1.0 + 1e-9):
        return None
    return dict(position_error=position_error, direction_error=direction_error, sigma_min=sigma, cable_travel=travel)


def workspace_volume(robot, targets: Targets, seed: int) -> float:
    """The volume [m^3] of the robot's workspace within its limits: Robot.workspace's
    Richardson-corrected voxel volume from targets.volume_samples Halton samples (shifted by
    seed) and voxels of targets.volume_voxel, on this thread (docs/workspace.md gives its error).
    Every design is compared at the same samples and voxel, so the warning that they do not
    fill the voxels (Robot.workspace's saturated) is not repeated per design."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="volume: ", category=UserWarning)
        result = robot.workspace(targets.volume_samples, seed=seed, voxel=targets.volume_voxel, keep=0, threads=1)
    return float(result["corrected_volume"])


def evaluate(problem: Problem, design: Design, seed: int = 0) -> Evaluation:
    """Evaluates design on problem.targets: per task point, solve_to from targets.seeds
    starts (the direction task when the point has an approach direction) until one start
    meets every requirement; the workspace volume when the targets ask for it."""
    import pyccr

    targets = problem.targets
    robot = design.robot(targets.cable_travel)
    tolerance = 0.01 * targets.tolerance
    position_solver = None
    reached: List[bool] = []
    qs: List[Optional[List[float]]] = []
    values: List[Dict[str, float]] = []
    for k, point in enumerate(targets.task_points):
        direction = targets.direction(k)
        if direction is None:
            if position_solver is None:
                position_solver = pyccr.Solver(robot, "position", ik_tolerance=tolerance, **IK_OPTIONS)
            solver = position_solver
        else:
            solver = pyccr.Solver(robot, "direction", target_direction=direction, ik_tolerance=tolerance, **IK_OPTIONS)
        starts = seed_configurations(robot, design.beta_max, targets.seeds, np.random.default_rng((seed, k)))
        found = None
        for q0 in starts:
            q = solver.solve_to(point, q0).q
            found = requirements_met(robot, targets, q, k)
            if found is not None:
                break
        reached.append(found is not None)
        qs.append([float(x) for x in q] if found is not None else None)
        if found is not None:
            values.append(found)

    def worst(key: str, pick) -> float:
        return float(pick([v[key] for v in values])) if values else math.nan

    volume = workspace_volume(robot, targets, seed) if targets.volume_samples > 0 else math.nan
    return Evaluation(coverage=len(values) / len(targets.task_points), position_error=worst("position_error", max),
                      direction_error=worst("direction_error", max), sigma_min=worst("sigma_min", min),
                      cable_travel=worst("cable_travel", max), cost=design.cost(problem.space),
                      total_length=design.total_length, motors=design.motors, reached=reached, q=qs, volume=volume)


def evaluate_batch(problem: Problem, designs: Sequence[Design], seed: int = 0) -> List[Evaluation]:
    """evaluate() of each design in turn: one work unit of the search (a Dask task)."""
    return [evaluate(problem, d, seed) for d in designs]
