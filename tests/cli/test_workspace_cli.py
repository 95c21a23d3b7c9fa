"""Command-line test of ``python -m pyccr.workspace`` (run by the python stage of
scripts/test.sh with pytest): a short run of scenarios/spacer.toml writes its summary,
convergence, arrays and figures with a progress line on stderr, and the summary agrees
with the arrays; bad input exits 1 with one message naming the file or field."""

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "pyccr.workspace", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=600, env=dict(os.environ, MPLBACKEND="Agg"))


def test_a_short_run_writes_summary_convergence_arrays_and_figures(tmp_path):
    out = tmp_path / "out"
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 20000, "--out", out, "--beta-max", 1.5, "--voxel", 0.05,
              "--keep", 5000, "--heights", 0.6, 1.0)
    assert res.returncode == 0, res.stderr
    assert "workspace [" in res.stderr and "20,000 / 20,000" in res.stderr  # the progress line
    written = {Path(line).name for line in res.stdout.split()}
    assert {"summary.csv", "convergence.csv", "workspace.npz", "workspace_xz.png", "workspace_xy.png",
            "workspace_3d.png", "workspace_xz_sigma_min.png", "workspace_xy_travel.png"} <= written
    with open(out / "summary.csv") as f:
        rows = {r["quantity"]: (float(r["value"]), r["unit"]) for r in csv.DictReader(f)}
    assert rows["samples"] == (20000, "1")
    assert rows["volume"][0] == pytest.approx(rows["voxels"][0] * 0.05**3, rel=1e-15) and rows["volume"][1] == "m^3"
    data = np.load(out / "workspace.npz")
    assert data["points"].shape == (5000, 3)
    # The summary's percentiles are those of the kept arrays.
    assert rows["travel_p100"][0] == data["travel"].max() and rows["travel_p100"][1] == "m"
    assert rows["z_max"][0] >= data["points"][:, 2].max()
    # The spacers (0.05 + 0.03 m) make the straight robot 1.58 m at s = L0; s up to 3 L0 here.
    assert 1.58 < rows["z_max"][0] <= 3 * 1.5 + 0.08 + 1e-9
    with open(out / "convergence.csv") as f:
        conv = list(csv.DictReader(f))
    assert conv[0]["samples"] == "1000" and conv[-1]["samples"] == "20000"
    assert float(conv[-1]["volume_m3"]) == rows["volume"][0]
    # 20,000 samples do not fill 0.05 m voxels of a 4 m reach: noted, and the summary says so.
    assert rows["saturated"] == (0, "1") and rows["samples_needed"][0] > 20000
    assert rows["corrected_volume"][0] == pytest.approx(2 * rows["volume"][0] - rows["coarse_volume"][0], rel=1e-12)
    assert "note: volume: 20000 samples do not fill the voxels of 0.05 m" in res.stderr, res.stderr
    assert "samples are needed (--samples), or a larger --voxel" in res.stderr


def test_an_infinite_bending_range_is_noted_and_reported(tmp_path):
    # spacer.toml gives no beta_max: the bending is sampled up to the curvature limit
    # r kappa < 1 at s_max = 3 L0 with r = 0.01 m, i.e. 90, 150 and 210 rad.
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 300, "--out", tmp_path, "--no-figures")
    assert res.returncode == 0, res.stderr
    assert ("note: limits.beta_max is infinite, so the bending was sampled up to the curvature limit kappa_lim "
            "s_max: section 1 up to 90 rad (5157 deg), section 2 up to 150 rad (8594 deg), section 3 up to 210 rad "
            "(12032 deg); --beta-max RAD bounds it") in res.stderr
    with open(tmp_path / "summary.csv") as f:
        rows = {r["quantity"]: (float(r["value"]), r["unit"]) for r in csv.DictReader(f)}
    for i, (L, beta) in enumerate([(0.3, 90.0), (0.5, 150.0), (0.7, 210.0)], start=1):
        assert rows[f"section{i}_beta_max"] == (pytest.approx(beta, rel=2e-6), "rad")
        assert rows[f"section{i}_s_min"] == (pytest.approx(0.2 * L, rel=1e-15), "m")
        assert rows[f"section{i}_s_max"] == (pytest.approx(3.0 * L, rel=1e-15), "m")
    # Bounded by --beta-max: no note of it, and the bound is what was sampled.
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 300, "--out", tmp_path, "--no-figures", "--beta-max", 1.5)
    assert res.returncode == 0 and "limits.beta_max" not in res.stderr, res.stderr
    with open(tmp_path / "summary.csv") as f:
        rows = {r["quantity"]: float(r["value"]) for r in csv.DictReader(f)}
    assert [rows[f"section{i}_beta_max"] for i in (1, 2, 3)] == [1.5, 1.5, 1.5]


def test_stretch_fixes_the_arc_lengths(tmp_path):
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 5000, "--out", tmp_path, "--beta-max", 1.0,
              "--stretch", 1, 1, "--no-figures")
    assert res.returncode == 0, res.stderr
    data = np.load(tmp_path / "workspace.npz")
    reach = np.linalg.norm(data["points"], axis=1)
    assert reach.max() <= 1.58 + 1e-12 and reach.max() > 1.4  # no longer than straight at L0
    assert data["travel"].max() <= 0.01 * 3 * 1.0 + 1e-12  # r sum of the bends: at most 3 beta_max r


def test_bad_input_exits_1_naming_it(tmp_path):
    res = run(tmp_path / "missing.toml", "--out", tmp_path / "o")
    assert res.returncode == 1 and "missing.toml: no such file" in res.stderr
    scenario = tmp_path / "free.toml"
    text = (ROOT / "scenarios" / "spacer.toml").read_text()
    scenario.write_text(text.replace("s_max_ratio = 3.0", ""))  # s_max infinite
    res = run(scenario, "--samples", 100, "--out", tmp_path / "o")
    assert res.returncode == 1 and "limits[1].s_max = inf" in res.stderr, res.stderr
    assert not (tmp_path / "o").exists()


def test_outputs_replace_only_regular_files(tmp_path):
    """--out a file, or an output name taken by a FIFO or a folder: exit 1 with one message,
    nothing written into them, no temporary left; a regular file of that name is replaced."""
    scenario = ROOT / "scenarios" / "spacer.toml"
    args = ("--samples", 2000, "--beta-max", 1.0, "--voxel", 0.1, "--no-figures")
    not_a_folder = tmp_path / "taken"
    not_a_folder.write_text("mine\n")
    res = run(scenario, *args, "--out", not_a_folder)
    assert res.returncode == 1 and "--out" in res.stderr and "Traceback" not in res.stderr, res.stderr
    assert not_a_folder.read_text() == "mine\n"
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "summary.csv")  # a reader would block on it: never opened for writing
    res = run(scenario, *args, "--out", out)
    assert res.returncode == 1 and "summary.csv" in res.stderr and "not a regular file" in res.stderr, res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["summary.csv"]
    os.unlink(out / "summary.csv")
    (out / "workspace.npz").mkdir()
    res = run(scenario, *args, "--out", out)
    assert res.returncode == 1 and "workspace.npz" in res.stderr and "Traceback" not in res.stderr, res.stderr
    (out / "workspace.npz").rmdir()
    (out / "summary.csv").write_text("old\n")
    res = run(scenario, *args, "--out", out)
    assert res.returncode == 0, res.stderr
    assert (out / "summary.csv").read_text().startswith("quantity,value,unit")
    assert not [p for p in out.iterdir() if p.name.startswith(".ccr-")]


@pytest.mark.parametrize("options, message", [
    (("--keep", 0), "pyccr.workspace: --keep 0: the figures need kept samples; give --keep >= 1, or --no-figures"),
    (("--stretch", 0, 1), "pyccr.workspace: --stretch 0.0 1.0: must be finite with 0 < LO <= HI (ratios of L0)"),
    (("--stretch", 2, 1), "pyccr.workspace: --stretch 2.0 1.0: must be finite with 0 < LO <= HI (ratios of L0)"),
    (("--stretch", "nan", 1), "pyccr.workspace: --stretch nan 1.0: must be finite with 0 < LO <= HI (ratios of L0)"),
    (("--beta-max", -1), "pyccr.workspace: --beta-max -1.0: must be finite and > 0 rad"),
    (("--beta-max", "inf"), "pyccr.workspace: --beta-max inf: must be finite and > 0 rad"),
    (("--samples", 0), "--samples: must be an integer in 1..2^53, got 0"),
    (("--keep", -1, "--no-figures"), "--keep: must be an integer in 0..2^53, got -1"),
    (("--voxel", 1e300), "--voxel = "),
    (("--threads", 0), "--threads: must be an integer in 1..1024, got 0"),
    (("--density", "even"), "--density = 'even': must be 'parameters' or 'volume'"),
])
def test_bad_options_exit_1_naming_them(tmp_path, options, message):
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 300, "--out", tmp_path / "o", *options)
    assert res.returncode == 1 and message in res.stderr, res.stderr
    assert "Traceback" not in res.stderr and "box[" not in res.stderr and len(res.stderr.splitlines()) == 1, res.stderr
    assert not (tmp_path / "o").exists()


def test_stretch_without_beta_max_on_an_infinite_bending_range_names_both(tmp_path):
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 300, "--stretch", 1, 1, "--out", tmp_path / "o")
    assert res.returncode == 1 and "--stretch: limits.beta_max of section 1 is infinite" in res.stderr, res.stderr
    assert "give --beta-max RAD with it" in res.stderr and "box[" not in res.stderr


def test_keep_0_without_figures_writes_the_summary(tmp_path):
    res = run(ROOT / "scenarios" / "spacer.toml", "--samples", 300, "--beta-max", 1.0, "--keep", 0, "--no-figures",
              "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    assert np.load(tmp_path / "workspace.npz")["points"].shape == (0, 3)
