"""What a search writes: the designs and the Pareto front as CSV, one scenario file per
front design (its robot tracking a waypoint path through the targets it reaches, with the
paper scenario's solver options: ccr_sim runs it as it is), and the figures."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from .problem import Problem
from .search import Record

#: scenarios/paper.toml's solver options (position task).
PAPER_SOLVER = dict(task="position", dt=1e-3, gain=10.0, damping_mode="constant", damping=1e-3, limit_gain=30.0,
                    limit_margin=0.2, enforce_limits=True)
#: Seconds per waypoint segment of a written scenario.
SEGMENT_TIME = 1.0

_EVALUATION_COLUMNS = ["coverage", "cost", "total_length_m", "motors", "position_error_m", "direction_error_rad",
                       "sigma_min_mprad", "cable_travel_m", "volume_m3"]


def _write(path: Path, data) -> Path:
    """Writes text or bytes through a temporary renamed over path (pyccr.plot's rules)."""
    from pyccr.plot import _write_replacing

    _write_replacing(path, data.encode("utf-8") if isinstance(data, str) else data)
    return path


def records_csv(problem: Problem, records: Sequence[Record]) -> str:
    """One row per record: trial, the design's values, its evaluation (full precision)."""
    n_max = max(problem.space.sections)
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(["trial"] + list(records[0].design.row(n_max)) + _EVALUATION_COLUMNS if records else ["trial"])
    for r in records:
        e = r.evaluation
        writer.writerow([r.trial] + [repr(v) if isinstance(v, float) else v for v in r.design.row(n_max).values()] +
                        [repr(e.coverage), repr(e.cost), repr(e.total_length), e.motors, repr(e.position_error),
                         repr(e.direction_error), repr(e.sigma_min), repr(e.cable_travel),
                         repr(e.volume) if math.isfinite(e.volume) else ""])
    return text.getvalue()


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return "[" + ", ".join(_toml_value(x) for x in v) + "]"


def scenario_toml(problem: Problem, record: Record) -> Optional[str]:
    """The scenario of a design tracking waypoints through the targets it reaches (in their
    order, SEGMENT_TIME s apart, starting from its IK solution at the first), or None when it
    reaches fewer than two."""
    d, e = record.design, record.evaluation
    reached = [k for k, ok in enumerate(e.reached) if ok]
    if len(reached) < 2:
        return None
    name = f"{problem.name}_trial{record.trial}"
    lines = [f"# Written by python -m pyccr.design: trial {record.trial} of {problem.name}, coverage "
             f"{e.coverage:.4g}, cost {e.cost:.6g}; its robot tracks the {len(reached)} target points it reaches.",
             f"name = {_toml_value(name)}", "", "[robot]", f"lengths = {_toml_value(list(d.lengths))}",
             f"chart = {_toml_value(d.chart)}"]
    if d.spacer > 0.0 and d.sections > 1:
        lines.append("spacers = [" + ", ".join(f"{{after = {i}, length = {d.spacer!r}}}" for i in range(1, d.sections)) + "]")
    lines += ["", "[cables]", 'layout = "constant_disks"', f"radius = {d.hole_radius!r}", 'model = "discrete"',
              f"disk_gaps = {d.disk_gaps}", "", "[limits]", f"beta_max = {d.beta_max!r}"]
    if math.isfinite(problem.targets.cable_travel):
        lines.append(f"cable_travel = {problem.targets.cable_travel!r}")
    points = [[float(x) for x in problem.targets.task_points[k]] for k in reached]
    lines += ["", "[path]", 'type = "waypoints"', f"times = {_toml_value([SEGMENT_TIME * i for i in range(len(points))])}",
              "points = [" + ", ".join(_toml_value(p) for p in points) + "]", "", "[solver]"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in PAPER_SOLVER.items()]
    lines += [f"q0 = {_toml_value(e.q[reached[0]])}", "start_on_path = true", "", "[output]",
              f"file = {_toml_value(name + '.csv')}", "decimation = 10", ""]
    return "\n".join(lines)


def chosen(front: Sequence[Record]) -> Record:
    """The design to build: the cheapest of the highest coverage on the front."""
    top = max(r.evaluation.coverage for r in front)
    return min((r for r in front if r.evaluation.coverage == top), key=lambda r: (r.evaluation.cost, r.trial))


def plot_front(records: Sequence[Record], front: Sequence[Record], choice: Record, path: Path) -> Path:
    """Cost against coverage of every design, the front as a staircase, the chosen design ringed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.scatter([r.evaluation.cost for r in records], [r.evaluation.coverage for r in records], s=6, c="0.7",
               label=f"{len(records)} designs")
    ax.step([r.evaluation.cost for r in front], [r.evaluation.coverage for r in front], where="post", c="C3",
            marker="o", ms=4, label="Pareto front")
    ax.scatter([choice.evaluation.cost], [choice.evaluation.coverage], s=120, facecolors="none", edgecolors="C0",
               label=f"chosen (trial {choice.trial})")
    ax.set_xlabel("cost (per motor + per metre)")
    ax.set_ylabel("coverage (fraction of targets reached)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    plt.close(fig)
    return _write(path, buffer.getvalue())


def plot_design(problem: Problem, record: Record, path: Path, poses: int = 4) -> Path:
    """The design's backbone at up to `poses` of the points it reaches, the task points
    (reached filled, the region's smaller), their approach directions and the entry port, in 3D."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    targets = problem.targets
    robot = record.design.robot(targets.cable_travel)
    reached = [k for k, ok in enumerate(record.evaluation.reached) if ok]
    shown = [reached[i] for i in np.unique(np.linspace(0, len(reached) - 1, min(poses, len(reached))).astype(int))] \
        if reached else []
    fig = plt.figure(figsize=(6.4, 6.0))
    ax = fig.add_subplot(projection="3d")
    for k in shown:
        b = robot.backbone(record.evaluation.q[k], per_section=16)[:, :3, 3]
        ax.plot(b[:, 0], b[:, 1], b[:, 2], lw=2.5)
    p = targets.task_points
    ok = np.array(record.evaluation.reached, dtype=bool)
    size = np.where(np.arange(len(p)) < len(targets.points), 25, 8)
    ax.scatter(p[ok, 0], p[ok, 1], p[ok, 2], c="C2", s=size[ok], label="reached")
    if (~ok).any():
        ax.scatter(p[~ok, 0], p[~ok, 1], p[~ok, 2], c="C3", marker="x", s=size[~ok] * 1.2, label="not reached")
    if targets.task_directions is not None:
        scale = 0.15 * max(float(np.ptp(p, axis=0).max()), 0.02)
        has = np.isfinite(targets.task_directions).all(axis=1)
        d = targets.task_directions[has] * scale
        ax.quiver(p[has, 0], p[has, 1], p[has, 2], d[:, 0], d[:, 1], d[:, 2], color="0.4", lw=0.8)
    if targets.port is not None:
        ax.scatter(*targets.port, c="k", marker="s", s=40, label="entry port")
    ax.scatter([0], [0], [0], c="k", marker="^", s=40, label="base")
    extent = np.vstack([p, np.zeros((1, 3))])
    ax.set_box_aspect(np.maximum(np.ptp(extent, axis=0), 1e-3))  # equal scales on the three axes
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"trial {record.trial}: {record.design.sections} sections, coverage {record.evaluation.coverage:.3f}")
    ax.legend(loc="upper left")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    plt.close(fig)
    return _write(path, buffer.getvalue())


def write_outputs(problem: Problem, records: Sequence[Record], out: Path, figures: bool = True) -> List[Path]:
    """designs.csv, pareto.csv, scenarios/<name>_trial<N>.toml per front design reaching two
    points or more, and (figures) pareto.png and chosen_3d.png, into out; returns the paths."""
    from .search import pareto_front

    out.mkdir(parents=True, exist_ok=True)
    front = pareto_front(records)
    written = [_write(out / "designs.csv", records_csv(problem, records)),
               _write(out / "pareto.csv", records_csv(problem, front))]
    (out / "scenarios").mkdir(exist_ok=True)
    for r in front:
        text = scenario_toml(problem, r)
        if text is not None:
            written.append(_write(out / "scenarios" / f"{problem.name}_trial{r.trial}.toml", text))
    if figures and front:
        choice = chosen(front)
        written.append(plot_front(records, front, choice, out / "pareto.png"))
        written.append(plot_design(problem, choice, out / "chosen_3d.png"))
    return written
