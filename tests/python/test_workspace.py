"""Robot.workspace (batch/workspace.hpp): points and statuses equal the single calls,
dexterity against NumPy's SVD of the batch Jacobian, cable travel against the cable
lengths, the kept subsample, infinite limits refused, the progress callback and bar, and
pyccr.plot's workspace figures with and without the compiled extension."""

import io
import subprocess
import sys

import numpy as np
import pytest

import pyccr
from pyccr import plot
from pyccr._progress import ProgressBar
from test_plot import hidden_extension_env


def limited_robot(**kw):
    """The paper's robot with |beta| <= 1.2 rad and s in [0.8, 1.3] L0."""
    L = [0.3, 0.5, 0.7]
    limits = dict(beta_max=[1.2] * 3, s_min=[0.8 * x for x in L], s_max=[1.3 * x for x in L])
    return pyccr.Robot(L, angles="relative", cables=pyccr.constant_disk_cables(3, 0.01), limits=limits, **kw)


def test_points_statuses_and_configurations_equal_the_single_calls():
    robot = limited_robot()
    ws = robot.workspace(300, sampling="uniform", seed=4, configurations=True, chunk=64)
    assert ws["points"].shape == (300, 3) and ws["status"].shape == (300,) and ws["q"].shape == (300, 9)
    assert ws["samples"] == 300 and ws["stride"] == 1 and not ws["stopped"]
    assert "sigma_min" not in ws and "travel" not in ws and "volume" not in ws
    np.testing.assert_array_equal(ws["points"], robot.tip_positions(ws["q"]))
    for q, s in zip(ws["q"][:20], ws["status"][:20]):
        assert s == robot.forward(q).status
    assert ws["status_counts"].sum() == 300
    np.testing.assert_allclose(ws["lo"], ws["points"].min(axis=0))
    np.testing.assert_allclose(ws["hi"], ws["points"].max(axis=0))
    limits = robot.limits
    arc = ws["q"][:, 1::3] / ws["q"][:, 0::3]  # s = beta / kappa
    assert np.all(arc >= limits["s_min"] * (1 - 1e-12)) and np.all(arc <= limits["s_max"] * (1 + 1e-12))
    assert np.all(np.abs(ws["q"][:, 1::3]) <= 1.2 * (1 + 1e-12))


def test_dexterity_and_travel_against_numpy():
    # The dexterity is taken in (u, v) = beta (cos theta, sin theta) [rad] and s / L0 per
    # section: NumPy's SVD of the Jacobian of the same robot in the exponential_extensible
    # chart, at the (u, v, s) of each sampled paper configuration (relative angles summed).
    robot = limited_robot()
    ws = robot.workspace(50, sampling="halton", dexterity=True, cables=True, configurations=True)
    Q = ws["q"]
    kappa, beta, theta = Q[:, 0::3], Q[:, 1::3], np.cumsum(Q[:, 2::3], axis=1)
    xi = np.empty_like(Q)
    xi[:, 0::3], xi[:, 1::3], xi[:, 2::3] = beta * np.cos(theta), beta * np.sin(theta), beta / kappa
    twin = pyccr.Robot(list(robot.lengths), chart="exponential_extensible", cables=pyccr.constant_disk_cables(3, 0.01))
    np.testing.assert_allclose(twin.tip_positions(xi), ws["points"], atol=1e-12)
    scale = np.where(np.arange(9) % 3 == 2, np.repeat(robot.lengths, 3), 1.0)  # s per L0
    sv = np.linalg.svd(twin.tip_jacobian_batch(xi) * scale, compute_uv=False)
    np.testing.assert_allclose(ws["sigma_min"], sv[:, 2], rtol=1e-9)
    np.testing.assert_allclose(ws["manipulability"], sv.prod(axis=1), rtol=1e-9)
    travel = np.abs(robot.cable_lengths_batch(Q)["delta"]).max(axis=1)
    np.testing.assert_allclose(ws["travel"], travel, rtol=0, atol=1e-14)  # from the twin's one pass: to rounding
    # The statuses are the robot's own (its paper sections' checks), not the twin's.
    np.testing.assert_array_equal(ws["status"], [int(robot.forward(q).status) for q in Q])


def test_keep_takes_every_stride_th_sample():
    robot = limited_robot()
    full = robot.workspace(1000, sampling="grid")  # 9 parameters, 1000^(1/9): 2 per parameter, 512 samples
    assert full["samples"] == 512
    part = robot.workspace(1000, sampling="grid", keep=100, chunk=50)
    assert part["stride"] == 6 and len(part["points"]) == 86
    np.testing.assert_array_equal(part["points"], full["points"][::6])
    assert len(robot.workspace(100, keep=0)["points"]) == 0


def test_volume_and_its_convergence():
    robot = limited_robot()
    with pytest.warns(UserWarning, match="volume: 20000 samples do not fill the voxels of 0.05 m"):
        ws = robot.workspace(20000, voxel=0.05)
    assert not ws["saturated"] and ws["samples_needed"] > 20000
    assert ws["voxels"] > 0 and ws["volume"] == pytest.approx(ws["voxels"] * 0.05**3)
    conv = ws["convergence"]
    assert conv[0, 0] == 1000 and conv[-1, 0] == 20000 and conv[-1, 1] == ws["volume"]
    assert np.all(np.diff(conv[:, 1]) >= 0)
    with pytest.raises(pyccr.CcrError, match="max_voxels = 10: more voxels"):
        robot.workspace(20000, voxel=0.05, max_voxels=10)
    with pytest.raises(pyccr.CcrError, match="voxel"):
        robot.workspace(100, voxel=-1.0)


def test_box_reports_the_ranges_sampled():
    robot = limited_robot()
    ws = robot.workspace(50, configurations=True)
    L = np.array([0.3, 0.5, 0.7])
    # beta_max 1.2 rad is below the curvature limit (1 - 1e-6) / 0.01 m * s_max.
    np.testing.assert_array_equal(ws["box"], np.column_stack([[1.2] * 3, 0.8 * L, 1.3 * L]))
    given = [[1.0, 0.3, 0.35], [0.5, 0.45, 0.5], [0.25, 0.7, 0.75]]
    np.testing.assert_array_equal(robot.workspace(10, box=given)["box"], given)
    # No beta_max: the bending range is the curvature limit at the longest arc, 0.9999990 s_max / r.
    open_robot = pyccr.Robot(L.tolist(), angles="relative", cables=pyccr.constant_disk_cables(3, 0.01),
                             limits=dict(s_min=(0.8 * L).tolist(), s_max=(1.3 * L).tolist()))
    box = open_robot.workspace(10)["box"]
    np.testing.assert_allclose(box[:, 0], (1 - 1e-6) * 1.3 * L / 0.01, rtol=1e-15)


def test_infinite_limits_are_refused_unless_a_box_is_given():
    robot = pyccr.Robot([0.3, 0.4], chart="inextensible")
    with pytest.raises(pyccr.CcrError, match=r"limits\[1\]\.beta_max = inf"):
        robot.workspace(10)
    ws = robot.workspace(10, box=[[1.0, 0.3, 0.3], [0.5, 0.4, 0.4]], configurations=True)
    assert np.all(np.abs(ws["q"][:, 2]) <= 0.5)
    with pytest.raises(pyccr.CcrError, match=r"box\[2\]\.beta_max"):
        robot.workspace(10, box=[[1.0, 0.3, 0.3], [-0.5, 0.4, 0.4]])
    with pytest.raises(pyccr.CcrError, match="sampling = 'sobol'"):
        robot.workspace(10, sampling="sobol", box=[[1.0, 0.3, 0.3], [0.5, 0.4, 0.4]])


def test_progress_callback_and_bar():
    robot = limited_robot()
    seen = []
    robot.workspace(5000, chunk=1000, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(k, 5000) for k in range(1000, 6000, 1000)]
    ws = robot.workspace(5000, chunk=1000, progress=lambda done, total: done < 2000)
    assert ws["stopped"] and ws["samples"] == 2000
    with pytest.raises(ZeroDivisionError):  # the callback's exception, raised after the GIL is back
        robot.workspace(5000, chunk=1000, progress=lambda done, total: 1 / 0)
    stream = io.StringIO()
    bar = ProgressBar("workspace", width=10, stream=stream, every=0.0)
    bar(5, 10)
    bar(10, 10)
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("workspace [#####.....]  50 %  5 / 10")
    assert lines[1].startswith("workspace [##########] 100 %  10 / 10")


def test_plot_workspace_from_arrays_and_without_the_extension(tmp_path):
    robot = limited_robot()
    ws = robot.workspace(5000, cables=True)
    written = plot.plot_workspace(ws, tmp_path / "a", heights=[0.5, 0.8])
    names = sorted(p.name for p in written)
    assert names == sorted(["workspace_xz.png", "workspace_xy.png", "workspace_3d.png", "workspace_xz_travel.png",
                            "workspace_xy_travel.png"])
    assert all(p.stat().st_size > 5000 for p in written)
    idx = plot.workspace_slice(ws["points"], "xy", 0.5, 0.02)
    assert len(idx) > 0 and np.all(np.abs(ws["points"][idx, 2] - 0.5) <= 0.01)
    with pytest.raises(ValueError, match="plane = 'yz'"):
        plot.workspace_slice(ws["points"], "yz", 0.5, 0.02)
    np.savez(tmp_path / "ws.npz", points=ws["points"], status=ws["status"])
    env = hidden_extension_env(tmp_path)
    probe = ("import sys, pyccr.plot\n"
             "assert 'pyccr._pyccr' not in sys.modules\n"
             "print(len(pyccr.plot.plot_workspace(sys.argv[1], sys.argv[2])))\n")
    res = subprocess.run([sys.executable, "-c", probe, str(tmp_path / "ws.npz"), str(tmp_path / "b")],
                         capture_output=True, text=True, env=env, timeout=600)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "3"  # x-z, x-y, 3D


@pytest.mark.parametrize("kwargs, message", [
    (dict(samples=2**63 - 1), r"samples: must be an integer in 1\.\.2\^53, got 9223372036854775807"),
    (dict(samples=2**63), r"samples: must be an integer in 1\.\.2\^53"),
    (dict(samples=0), r"samples: must be an integer in 1\.\.2\^53, got 0"),
    (dict(samples=1.5), r"samples: must be an integer in 1\.\.2\^53, got 1\.5"),
    (dict(seed=2**64), r"seed: must be an integer in 0\.\.2\^64 - 1, got 18446744073709551616"),
    (dict(seed=-1), r"seed: must be an integer in 0\.\.2\^64 - 1, got -1"),
    (dict(keep=2**70), r"keep: must be an integer in 0\.\.2\^53, got 1180591620717411303424"),
    (dict(chunk=0), r"chunk: must be an integer in 1\.\.2\^53, got 0"),
    (dict(max_voxels=2**64), r"max_voxels: must be an integer in 1\.\.2\^53"),
    (dict(voxel=1e300), r"voxel = .*: must be > 0 and <= 1e90 m"),
    (dict(voxel=0.0), r"voxel = .*: must be > 0 and <= 1e90 m"),
    (dict(sampling=3), r"sampling = 3: must be 'uniform', 'halton' or 'grid'"),
    (dict(density="even"), r"density = 'even': must be 'parameters' or 'volume'"),
    (dict(density=None), r"density = None: must be 'parameters' or 'volume'"),
    (dict(dexterity="yes"), r"dexterity: expected True or False, got 'yes'"),
    (dict(cables=1), r"cables: expected True or False, got 1"),
    (dict(configurations=None), r"configurations: expected True or False, got None"),
    (dict(threads=0), r"threads: must be an integer in 1\.\.1024, got 0"),
    (dict(progress=lambda done, total: "go"), r"progress: the callback's return value .*got 'go'"),
    (dict(progress=lambda done, total: 0), r"progress: the callback's return value .*got 0"),
])
def test_every_argument_is_checked_naming_it(kwargs, message):
    robot = limited_robot()
    samples = kwargs.pop("samples", 100)
    with pytest.raises(pyccr.CcrError, match=message):
        robot.workspace(samples, voxel=kwargs.pop("voxel", 0.05), **kwargs)


def test_progress_may_return_none_or_a_bool():
    robot = limited_robot()
    assert robot.workspace(3000, chunk=1000, progress=lambda done, total: None)["samples"] == 3000
    assert robot.workspace(3000, chunk=1000, progress=lambda done, total: np.bool_(done < 2000))["samples"] == 2000


def test_an_infinite_bending_range_warns_naming_the_key_and_the_bound():
    # No beta_max, cables of r = 10 mm: each section bends up to kappa_lim s_max = s_max / r.
    robot = pyccr.Robot([0.3, 0.5], chart="inextensible", cables=pyccr.constant_disk_cables(2, 0.01))
    with pytest.warns(UserWarning) as record:
        ws = robot.workspace(100)
    assert len(record) == 1
    bound = ws["box"][:, 0]
    assert bound == pytest.approx([0.3 / 0.01, 0.5 / 0.01], rel=1e-5)
    assert str(record[0].message) == (
        "limits.beta_max is infinite, so the bending was sampled up to the curvature limit kappa_lim s_max: "
        "section 1 up to 30 rad (1719 deg), section 2 up to 50 rad (2865 deg); a box (beta_max per section) bounds it")
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot.workspace(100, box=[[1.0, 0.3, 0.3], [1.0, 0.5, 0.5]])  # bounded: no warning
        limited_robot().workspace(100)


def test_the_coarse_volume_is_that_of_voxels_twice_as_large():
    # The coarse lattice shares the fine one's origin (the base), so its occupancy is that of
    # a run with voxels of 2 h; the corrected volume is their Richardson extrapolation.
    robot = limited_robot()
    fine, coarse = robot.workspace(30000, voxel=0.05), robot.workspace(30000, voxel=0.1)
    assert fine["coarse_volume"] == coarse["volume"]
    assert fine["corrected_volume"] == pytest.approx(2 * fine["volume"] - coarse["volume"], rel=1e-15)
    assert coarse["volume"] > fine["volume"] > fine["corrected_volume"]


def solid_of_revolution(s1, s2, B):
    """One section, s in [s1, s2], beta in [0, B], any plane: its tip lies at distance
    s sinc(beta / 2) from the base at polar angle beta / 2, so it fills the solid
    phi in [0, B / 2], d in [s1 sinc(phi), s2 sinc(phi)]: volume 2 pi / 3 (s2^3 - s1^3) times
    the integral of sin(phi) sinc(phi)^3 (trapezoidal rule, 20,000 intervals)."""
    phi = np.linspace(0.0, B / 2, 20001)
    f = np.sin(phi) * np.sinc(phi / np.pi) ** 3
    return 2 * np.pi / 3 * (s2**3 - s1**3) * float(np.sum((f[1:] + f[:-1]) / 2 * np.diff(phi)))


@pytest.mark.parametrize("density", ["parameters", "volume"])
def test_the_extrapolated_volume_of_one_section_against_its_solid(density):
    s1, s2, B = 0.12, 0.2, 2.0
    robot = pyccr.Robot([s2], chart="exponential_extensible", limits=dict(beta_max=[B], s_min=[s1], s_max=[s2]))
    V = solid_of_revolution(s1, s2, B)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # saturated: no warning
        ws = robot.workspace(1_500_000, voxel=0.008, density=density, keep=0)
    assert ws["saturated"] and ws["samples_needed"] == 1_500_000
    assert abs(ws["extrapolated_volume"] - V) < 0.01 * V
    assert ws["extrapolated_volume"] == pytest.approx(
        ws["corrected_volume"] + (ws["corrected_volume"] - ws["half_corrected_volume"]) / (2 ** (1 / 3) - 1), rel=1e-12)
    assert ws["volume"] > V > ws["corrected_volume"]  # the raw count over, the corrected one under


def test_the_volume_density_draws_s_by_its_cube():
    # Density 'volume': one section's arc length has density s^2, so s^3 is uniform.
    s1, s2 = 0.12, 0.2
    robot = pyccr.Robot([s2], chart="exponential_extensible", limits=dict(beta_max=[2.0], s_min=[s1], s_max=[s2]))
    q = robot.workspace(20000, density="volume", configurations=True)["q"]
    s = q[:, 2]  # exponential_extensible: (u, v, s)
    u = (s**3 - s1**3) / (s2**3 - s1**3)
    assert np.all((u > -1e-12) & (u < 1 + 1e-12))
    assert np.mean(u) == pytest.approx(0.5, abs=0.005) and np.mean(u**2) == pytest.approx(1 / 3, abs=0.005)
    flat = robot.workspace(20000, configurations=True)["q"][:, 2]
    assert np.mean((flat - s1) / (s2 - s1)) == pytest.approx(0.5, abs=0.005)
