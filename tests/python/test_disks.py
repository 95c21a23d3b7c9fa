"""Robot.disks: every disk frame and hole in the world frame (ccr::disk_frames), against
frames chained here from the arc formulas of conftest.py, holes placed here at
p + R (r cos sigma, r sin sigma, +-t/2), and the discrete model's cable lengths measured
along them."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyccr
from conftest import arc_rotation, arc_tip, paper_sections, random_paper_q


def reference_disks(robot, q):
    """(R, p) of every disk, chained section by section from the base: disk k of section
    i at arc fraction k / m of an arc (s, beta, Theta) is its start frame times the arc
    (tau s, tau beta, Theta), tau = k / m."""
    m = robot.disk_gaps
    R, p = robot.base_rotation, robot.base_position
    frames = [(R, p)]
    for s, beta, theta in paper_sections(q, robot.angles):
        for k in range(1, m + 1):
            tau = k / m
            frames.append((R @ arc_rotation(tau * beta, theta), p + R @ arc_tip(tau * s, tau * beta, theta)))
        R, p = frames[-1]
    return frames


def mounted_robot(thickness, cable_model="discrete", angles="relative"):
    Rb = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]) @ np.array(
        [[1.0, 0.0, 0.0], [0.0, math.cos(0.4), -math.sin(0.4)], [0.0, math.sin(0.4), math.cos(0.4)]])
    return pyccr.Robot([0.3, 0.5, 0.4], angles=angles, cables=pyccr.constant_disk_cables(3, 0.012),
                       cable_model=cable_model, disk_gaps=6, disk_thickness=thickness, base_rotation=Rb,
                       base_position=[0.1, -0.2, 0.05])


@pytest.mark.parametrize("thickness", [0.0, 0.003])
@pytest.mark.parametrize("angles", ["relative", "absolute"])
def test_disks_against_chained_frames_and_placed_holes(rng, thickness, angles):
    robot = mounted_robot(thickness, angles=angles)
    for _ in range(4):
        q = random_paper_q(rng, 3, robot.lengths)
        disks = robot.disks(q)
        ref = reference_disks(robot, q)
        D = 1 + 3 * robot.disk_gaps
        assert disks.rotations.shape == (D, 3, 3) and disks.positions.shape == (D, 3) and disks.frames.shape == (D, 4, 4)
        for d, (R, p) in enumerate(ref):
            np.testing.assert_allclose(disks.rotations[d], R, atol=1e-13)
            np.testing.assert_allclose(disks.positions[d], p, atol=1e-13)
        np.testing.assert_array_equal(disks.frames[:, :3, :3], disks.rotations)
        np.testing.assert_array_equal(disks.frames[:, :3, 3], disks.positions)
        np.testing.assert_array_equal(disks.frames[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (D, 1)))
        np.testing.assert_array_equal(disks.frames, robot.backbone(q, robot.disk_gaps))
        f = robot.forward(q)
        for i in range(3):  # section i's end disk
            np.testing.assert_allclose(disks.positions[(i + 1) * robot.disk_gaps], f.section_positions[i], atol=1e-15)
        # Holes: one array per cable, base disk to end disk, faces -t/2 then +t/2.
        faces = [-thickness / 2, thickness / 2] if thickness > 0 else [0.0]
        assert len(disks.holes) == robot.cable_count
        for cable, holes in zip(robot.cables, disks.holes):
            assert holes.shape == (1 + cable.section * robot.disk_gaps, len(faces), 3)
            for d in range(holes.shape[0]):
                R, p = ref[d]
                for face, z in enumerate(faces):
                    expected = p + R @ [cable.radius * math.cos(cable.angle), cable.radius * math.sin(cable.angle), z]
                    np.testing.assert_allclose(holes[d, face], expected, atol=1e-13)


@pytest.mark.parametrize("thickness", [0.0, 0.003])
def test_discrete_lengths_are_the_spans_between_the_hole_faces(rng, thickness):
    """ccr's discrete length of a cable: from each disk's exit face to the next disk's entry
    face, plus t per gap (from the base disk's mid-plane to the end disk's)."""
    robot = mounted_robot(thickness)
    for _ in range(4):
        q = random_paper_q(rng, 3, robot.lengths)
        lengths = robot.cable_lengths(q).length
        for c, holes in enumerate(robot.disks(q).holes):
            exit_faces, entry_faces = holes[:-1, -1], holes[1:, 0]
            spans = np.linalg.norm(entry_faces - exit_faces, axis=1) + thickness
            assert spans.sum() == pytest.approx(lengths[c], abs=1e-13)
            path = np.linalg.norm(np.diff(holes.reshape(-1, 3), axis=0), axis=1).sum()
            assert path - thickness == pytest.approx(lengths[c], abs=1e-13)


def test_continuous_robots_have_the_same_disks(rng, q_paper):
    cont = mounted_robot(0.003, cable_model="continuous")
    disc = cont.replace(cable_model="discrete")
    a, b = cont.disks(q_paper), disc.disks(q_paper)
    np.testing.assert_array_equal(a.rotations, b.rotations)
    assert a.disk_thickness == 0.0 and a.holes[0].shape[1] == 1  # the continuous model has no thickness
    np.testing.assert_allclose(a.holes[0][:, 0], 0.5 * (b.holes[0][:, 0] + b.holes[0][:, 1]), rtol=0, atol=1e-15)
    assert "Disks(disks=19, cables=9" in repr(a)


def test_disks_reject_a_q_outside_the_chart(paper_robot):
    with pytest.raises(pyccr.CcrError, match="kappa = 0"):
        paper_robot.disks([0.0, 0.3, 0.0] * 3)
