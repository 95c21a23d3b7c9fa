"""The CRVisToolkit frames file (docs/crvis.md): Robot.write_frames and ccr_sim --frames
write the same bytes, and the file reads the way the toolkit's draw_tdcr(g, seg_end) reads it."""

import json
import subprocess

import numpy as np
import pytest

import pyccr
from conftest import ccr_sim_binary

from pyccr import plot


def read_as_the_toolkit(path):
    """What a CRVisToolkit user does: json.load, g (rows, 16), seg_end (n, 1) 1-based."""
    data = json.loads(path.read_text())
    seg_end = np.array(data["seg_end"]).reshape(-1, 1)
    return [np.array(i["g"]) for i in data["instants"]], seg_end, data


def test_layout_is_the_backbone_with_junctions_repeated(tmp_path, paper_robot, q_paper):
    Q = np.stack([q_paper, q_paper * np.tile([1.1, 1.0, 0.5], 3)])
    paper_robot.write_frames(str(tmp_path / "f.json"), Q, [0.0, 0.25])
    gs, seg_end, data = read_as_the_toolkit(tmp_path / "f.json")
    P, n = paper_robot.disk_gaps, paper_robot.n
    assert data["per_section"] == P and data["sections"] == n
    assert [i["t_s"] for i in data["instants"]] == [0.0, 0.25]
    np.testing.assert_array_equal(seg_end[:, 0], [(i + 1) * (P + 1) for i in range(n)])
    for g, q in zip(gs, Q):
        frames = paper_robot.backbone(q, per_section=P)  # (1 + n P, 4, 4)
        rows = pyccr.frames_as_rows(frames)
        want = np.concatenate([rows[i * P: (i + 1) * P + 1] for i in range(n)])
        np.testing.assert_array_equal(g, want)
        # draw_tdcr plots segment i from row seg_end[i-1] (0-based): its first frame is the
        # junction, so the backbone has no gap.
        for i in range(1, n):
            np.testing.assert_array_equal(g[seg_end[i - 1, 0]], g[seg_end[i - 1, 0] - 1])
        np.testing.assert_allclose(g[-1, 12:15], paper_robot.tip_position(q), atol=1e-15)
        R = g[:, :12].reshape(-1, 3, 4)[:, :, :3]
        np.testing.assert_allclose(R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-14)


def test_errors_name_the_argument(tmp_path, paper_robot, q_paper):
    with pytest.raises(pyccr.CcrError, match="t"):
        paper_robot.write_frames(str(tmp_path / "f.json"), np.stack([q_paper]), [0.0, 1.0])
    with pytest.raises(pyccr.CcrError, match="Q"):
        paper_robot.write_frames(str(tmp_path / "f.json"), q_paper[:5][None, :], [0.0])
    with pytest.raises(pyccr.CcrError, match="cannot write"):
        paper_robot.write_frames(str(tmp_path / "no" / "f.json"), q_paper[None, :], [0.0])


def test_hole_paths_are_the_sidecar_geometry_in_the_disk_frames(tmp_path, paper_robot, q_paper):
    paper_robot.write_frames(str(tmp_path / "f.json"), q_paper[None, :], [0.0])
    frames = plot.read_frames(tmp_path / "f.json")
    cables = [(int(s), r, a) for s, r, a in paper_robot.cables]
    paths = plot.hole_paths(frames["g"][0], frames["seg_end"], cables)
    P = paper_robot.disk_gaps
    disks = paper_robot.backbone(q_paper, per_section=P)
    for (sec, r, a), path in zip(cables, paths):
        hole = disks[:, :3, 3] + disks[:, :3, :3] @ [r * np.cos(a), r * np.sin(a), 0.0]
        want = np.concatenate([hole[i * P: (i + 1) * P + 1] for i in range(sec)])  # junction disks twice
        np.testing.assert_allclose(path, want, rtol=0, atol=1e-15)


@pytest.mark.skipif(ccr_sim_binary() is None, reason="ccr_sim is not built (build/release/apps/ccr_sim or $CCR_SIM)")
def test_ccr_sim_and_pyccr_write_the_same_file(tmp_path):
    subprocess.run([str(ccr_sim_binary()), "--set", "solver.duration=0.5", "--frames", "sim_frames.json",
                    "--frame-count", "9", "-o", "sim.csv", "-q"], check=True, cwd=tmp_path)
    run = plot.read_run(tmp_path / "sim.csv")
    robot = plot.robot_from_sidecar(plot.read_sidecar(tmp_path / "sim.csv"))
    t = np.array([i["t_s"] for i in json.loads((tmp_path / "sim_frames.json").read_text())["instants"]])
    rows = np.searchsorted(run["t_s"], t)
    np.testing.assert_array_equal(run["t_s"][rows], t)
    robot.write_frames(str(tmp_path / "py_frames.json"), plot.configurations(run, robot)[rows], t)
    assert (tmp_path / "py_frames.json").read_bytes() == (tmp_path / "sim_frames.json").read_bytes()
