"""MJCF (MuJoCo's model format) of a ccr robot at one configuration: the text that
:meth:`pyccr.Robot.write_mjcf` writes (docs/mujoco.md).

Disks are bodies (static, in the world frame, at ccr's torsion-free disk frames of
:meth:`pyccr.Robot.disks`), holes are sites in them, and each cable is a spatial tendon
from the base disk to its end disk through its holes, so that MuJoCo's tendon length
(``mj_forward``, ``data.ten_length``) is ccr's discrete-model cable length:

- with disk thickness t = 0, one site per hole (its centre): the tendon is the polyline
  through them, the discrete model's chords;
- with t > 0, each hole has a site on its entry face (z = -t/2 in the disk frame) and
  one on its exit face (z = +t/2), and the cable's first and last holes a site on the
  mid-plane too (z = 0): ccr measures a cable from the mid-plane of the base disk to the
  mid-plane of its end disk, the bores (t each, along the disk normal) included.
"""

from __future__ import annotations

import math
from typing import List
from xml.sax.saxutils import quoteattr

import numpy as np


def _num(x: float) -> str:
    """The shortest text that reads back as the same double."""
    x = float(x)
    return "0" if x == 0.0 else repr(x)


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _quaternion(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method: the largest
    of the four candidates, so no division by a small number)."""
    t = np.trace(R)
    candidates = [t, R[0, 0], R[1, 1], R[2, 2]]
    k = int(np.argmax(candidates))
    if k == 0:
        s = math.sqrt(1.0 + t) * 2.0
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif k == 1:
        s = math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2.0
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif k == 2:
        s = math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2.0
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2.0
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q / np.linalg.norm(q)


def disk_name(d: int, disk_gaps: int) -> str:
    """Body name of disk d: ``base_disk`` for d = 0, else ``disk_{i}_{k}``, disk k
    (1..disk_gaps) of section i (numbered from 1)."""
    if d == 0:
        return "base_disk"
    i, k = divmod(d - 1, disk_gaps)
    return f"disk_{i + 1}_{k + 1}"


def cable_name(section: int, number: int) -> str:
    """Tendon name of cable ``number`` of ``section`` (both from 1), as in the CSV's dL{i}_{k}_m."""
    return f"cable_{section}_{number}"


def mjcf_text(robot, q, model_name: str = "ccr", disk_radius: float = 0.0) -> str:
    """The MJCF text of robot at q (m,), in the robot's chart and angle convention.

    disk_radius [m] sizes the disks' cylinder geoms (drawing only, no collisions;
    0: 1.4 times the largest hole radius). The tendons are named ``cable_{i}_{k}`` and
    come in the robot's cable order, so ``data.ten_length[c]`` is cable c's length."""
    disks = robot.disks(q)
    gaps, t = disks.disk_gaps, disks.disk_thickness
    cables = robot.cables
    radii = [c.radius for c in cables]
    radius = disk_radius if disk_radius > 0 else 1.4 * (max(radii) if radii else 0.01)
    half = t / 2 if t > 0 else 0.0005  # a thin drawn disk when the model has none
    site_size = _num(0.1 * min(radii) if radii else 0.001)
    names = [cable_name(c.section, k) for c, k in zip(cables, robot.cable_numbers)]
    q_text = _vec(np.asarray(q, dtype=float))
    # Sites of each disk: (name, local position) per cable passing it.
    sites: List[List[str]] = [[] for _ in range(disks.positions.shape[0])]
    tendons: List[List[str]] = []
    for c, (cable, name) in enumerate(zip(cables, names)):
        local = (cable.radius * math.cos(cable.angle), cable.radius * math.sin(cable.angle))
        last = cable.section * gaps
        path: List[str] = []
        for d in range(last + 1):
            faces = [("", 0.0)] if t == 0 else [("_in", -t / 2), ("_out", t / 2)]
            if t > 0 and d == 0:
                faces = [("_mid", 0.0), ("_out", t / 2)]
            elif t > 0 and d == last:
                faces = [("_in", -t / 2), ("_mid", 0.0)]
            for suffix, z in faces:
                site = f"{name}_d{d}{suffix}"
                sites[d].append(f'      <site name="{site}" pos="{_vec((local[0], local[1], z))}" size="{site_size}"/>')
                path.append(f'      <site site="{site}"/>')
        tendons.append(path)
    lines = [
        f"<mujoco model={quoteattr(model_name)}>",
        f"  <!-- ccr robot at q = [{q_text}] (chart {robot.chart!r}, angles {robot.angles!r}); disks at ccr's",
        f"       torsion-free disk frames, {gaps} gaps per section, thickness {_num(t)} m; tendon lengths are",
        "       ccr's discrete-model cable lengths (docs/mujoco.md) -->",
        '  <compiler angle="radian"/>',
        "  <worldbody>",
    ]
    for d in range(disks.positions.shape[0]):
        lines.append(f'    <body name="{disk_name(d, gaps)}" pos="{_vec(disks.positions[d])}" '
                     f'quat="{_vec(_quaternion(disks.rotations[d]))}">')
        lines.append(f'      <geom type="cylinder" size="{_num(radius)} {_num(half)}" contype="0" conaffinity="0" '
                     'rgba="0.7 0.7 0.75 0.6"/>')
        lines.extend(sites[d])
        lines.append("    </body>")
    lines.append("  </worldbody>")
    if tendons:
        lines.append("  <tendon>")
        for name, path in zip(names, tendons):
            lines.append(f'    <spatial name="{name}" width="{site_size}" rgba="0.8 0.2 0.1 1">')
            lines.extend(path)
            lines.append("    </spatial>")
        lines.append("  </tendon>")
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n"
