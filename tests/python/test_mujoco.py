"""The MJCF export read by MuJoCo (docs/mujoco.md): MuJoCo's tendon lengths after
mj_forward equal ccr's discrete-model cable lengths to 1e-12 m, with and without disk
thickness, at several configurations; the sites sit at ccr's holes."""

from __future__ import annotations

import os
import stat

import numpy as np
import pytest

import pyccr
from conftest import random_paper_q

# An optional test dependency (scripts/deps.sh installs it into .venv where MuJoCo has wheels).
mujoco = pytest.importorskip("mujoco", reason="the optional test package mujoco (PyPI) is not installed in this "
                                              "environment (scripts/deps.sh test installs it where MuJoCo has wheels)")


def load(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def robots(thickness):
    """The paper's robot (shared holes) and a mounted robot of another chart and layout."""
    paper = pyccr.paper_robot().replace(cable_model="discrete", disk_gaps=5, disk_thickness=thickness)
    mounted = pyccr.Robot([0.3, 0.4], chart="exponential_extensible", cables=pyccr.varied_disk_cables([0.012, 0.008]),
                          cable_model="discrete", disk_gaps=7, disk_thickness=thickness,
                          base_rotation=[[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]], base_position=[0.2, 0.0, 0.1])
    return paper, mounted


def configurations(robot, rng):
    if robot.chart == "paper":
        return [random_paper_q(rng, robot.n, robot.lengths) for _ in range(3)]
    return [np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.4])] + [
        np.array([u for L in robot.lengths for u in (*rng.uniform(-1.5, 1.5, 2), L * rng.uniform(0.7, 1.3))])
        for _ in range(3)]


@pytest.mark.parametrize("thickness", [0.0, 0.003])
def test_mujoco_tendon_lengths_are_ccr_cable_lengths(tmp_path, rng, thickness):
    for robot in robots(thickness):
        for k, q in enumerate(configurations(robot, rng)):
            path = tmp_path / f"robot_{robot.chart}_{k}.xml"
            robot.write_mjcf(str(path), q)
            model, data = load(path)
            ccr = robot.cable_lengths(q).length
            assert model.ntendon == robot.cable_count
            names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_TENDON, t) for t in range(model.ntendon)]
            assert names == [f"cable_{c.section}_{n}" for c, n in zip(robot.cables, robot.cable_numbers)]
            np.testing.assert_allclose(data.ten_length, ccr, rtol=0, atol=1e-12)
            assert model.nbody == 1 + 1 + robot.n * robot.disk_gaps  # the world and every disk
            # Each cable's first site is its hole's centre in the base disk, its last in its end disk.
            disks = robot.disks(q)
            for t, holes in enumerate(disks.holes):
                first = model.wrap_objid[model.tendon_adr[t]]
                last = model.wrap_objid[model.tendon_adr[t] + model.tendon_num[t] - 1]
                np.testing.assert_allclose(data.site_xpos[first], holes[0].mean(axis=0), atol=1e-13)
                np.testing.assert_allclose(data.site_xpos[last], holes[-1].mean(axis=0), atol=1e-13)


def test_a_continuous_robot_exports_its_disks(tmp_path, q_paper):
    """The file of a robot with the continuous model has its disks: the tendons measure the
    discrete model of the same robot."""
    robot = pyccr.paper_robot()
    robot.write_mjcf(str(tmp_path / "paper.xml"), q_paper)
    _, data = load(tmp_path / "paper.xml")
    np.testing.assert_allclose(data.ten_length, robot.replace(cable_model="discrete").cable_lengths(q_paper).length,
                               rtol=0, atol=1e-12)
    assert np.abs(data.ten_length - robot.cable_lengths(q_paper).length).max() > 1e-7  # chords, not arcs


def test_write_mjcf_refuses_special_files(tmp_path, paper_robot, q_paper):
    os.mkfifo(tmp_path / "fifo.xml")
    with pytest.raises(pyccr.CcrError, match="FIFO"):
        paper_robot.write_mjcf(str(tmp_path / "fifo.xml"), q_paper)
    assert stat.S_ISFIFO(os.lstat(tmp_path / "fifo.xml").st_mode)
    target = tmp_path / "robot.xml"
    target.write_text("old")
    paper_robot.write_mjcf(str(target), q_paper)
    assert target.read_text().startswith("<mujoco model=\"ccr\">")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.xml", "robot.xml"]
