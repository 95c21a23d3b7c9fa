"""Every scenario in scenarios/ and a few generated mixed robots (mixed section kinds,
planar sections with plane angles, spacers, a main chart with fewer variables than its
sections have), run the three ways a user may run them: the `ccr_sim` binary (the CSV),
`pyccr.run_scenario` and `pyccr.Solver(...).run` on the scenario's parts. The three must
agree on the column names, the configurations q and the tip positions: ccr_sim and
run_scenario bit for bit (the same C++ run and row code), Solver.run to 1e-12 (its own
model and run loop); q is also rebuilt from the CSV's section columns and the tip
recomputed from q by Robot.tip_positions. Short spans keep it cheap (about 50 steps)."""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pyccr
from pyccr.plot import configurations

from conftest import ROOT, ccr_sim_binary, requires_scenarios

SHORT = ["solver.duration=0.05"]

# The robots: a planar main chart with paper sections (rows overran q's buffer),
# three kinds with plane angles in degrees, spacers and discrete disks, and a two-section
# planar robot with relative angles and a spacer.
MIXED = {
    "planar_main_chart": """
[robot]
lengths = [0.2, 0.2, 0.2]
chart = "planar"
section_charts = ["planar", "paper", "paper"]
plane_angles = [0.3, 0.0, 0.0]
[cables]
layout = "explicit"
list = [
  { section = 1, radius = 0.01, angle = 0.3 }, { section = 1, radius = 0.01, angle = 3.4415926535897931 },
  { section = 2, radius = 0.009, angle_deg = 0 }, { section = 2, radius = 0.009, angle_deg = 120 },
  { section = 2, radius = 0.009, angle_deg = 240 }, { section = 3, radius = 0.008, angle_deg = 60 },
  { section = 3, radius = 0.008, angle_deg = 180 }, { section = 3, radius = 0.008, angle_deg = 300 },
]
[path]
type = "circle"
center = [0.1, 0.05, 0.5]
radius = 0.03
omega = 2.0
[solver]
start_on_path = false
q0 = [0.2, 1.0, 0.2, 0.3, 1.0, 0.2, -0.5]
""",
    "three_kinds_spacers": """
[robot]
lengths = [0.25, 0.2, 0.15]
chart = "exponential"
section_charts = ["exponential_extensible", "inextensible", "planar_extensible"]
plane_angles_deg = [0, 0, 35]
spacers = [{ after = 1, length = 0.04 }, { after = 2, length = 0.02 }]
[cables]
layout = "explicit"
model = "discrete"
disk_gaps = 8
list = [
  { section = 1, radius = 0.012, angle_deg = 10 }, { section = 1, radius = 0.012, angle_deg = 130 },
  { section = 1, radius = 0.012, angle_deg = 250 }, { section = 2, radius = 0.010, angle_deg = 50 },
  { section = 2, radius = 0.010, angle_deg = 170 }, { section = 2, radius = 0.010, angle_deg = 290 },
  { section = 3, radius = 0.008, angle_deg = 35 }, { section = 3, radius = 0.008, angle_deg = 215 },
]
[path]
type = "line"
start = [0.12, 0.04, 0.58]
end = [0.05, 0.1, 0.55]
duration = 0.3
[solver]
start_on_path = false
q0 = [0.3, 0.1, 0.25, 0.4, 0.2, 0.3, 0.15]
""",
    "planar_relative_spacer": """
[robot]
lengths = [0.3, 0.2]
chart = "planar"
angles = "relative"
plane_angles = [0.5, -0.2]
spacers = [{ after = 1, length = 0.05 }]
[cables]
layout = "explicit"
list = [
  { section = 1, radius = 0.01, angle = 0.5 }, { section = 1, radius = 0.01, angle = 3.6415926535897931 },
  { section = 2, radius = 0.008, angle = 0.3 }, { section = 2, radius = 0.008, angle = 3.4415926535897931 },
]
[path]
type = "waypoints"
times = [0.0, 0.3]
points = [[0.1, 0.05, 0.5], [0.12, 0.06, 0.48]]
[solver]
start_on_path = false
q0 = [0.4, 0.6]
""",
}


def cases():
    out = [pytest.param(path, [], id=path.stem) for path in sorted((ROOT / "scenarios").glob("*.toml"))
           if not path.name.startswith("design_")]  # design files (docs/design.md), not scenarios
    # planar.toml with a main chart of one variable per section (two of its sections have two).
    out.append(pytest.param(ROOT / "scenarios" / "planar.toml", ['robot.chart="planar"'], id="planar_main_planar"))
    return out + [pytest.param(name, [], id=name) for name in MIXED]


def read_csv(path: Path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return header, {name: body[:, k] for k, name in enumerate(header)}


@requires_scenarios
@pytest.mark.parametrize("source, overrides", cases())
def test_ccr_sim_run_scenario_and_solver_run_agree(source, overrides, tmp_path):
    exe = ccr_sim_binary()
    if exe is None:
        pytest.skip("ccr_sim is not built (build/release/apps/ccr_sim or $CCR_SIM)")
    if isinstance(source, str):
        path = tmp_path / f"{source}.toml"
        path.write_text(MIXED[source], encoding="utf-8")
        source = path
    sets = overrides + SHORT
    p = subprocess.run([str(exe), "--scenario", str(source), "-o", str(tmp_path / "run.csv"), "-q"] +
                       [a for s in sets for a in ("--set", s)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    header, sim = read_csv(tmp_path / "run.csv")

    sc = pyccr.load_scenario(str(source), sets)
    robot = sc.robot
    run, _ = pyccr.run_scenario(sc)
    solver = pyccr.Solver(robot, sc.task, **sc.solver_options)
    mine = solver.run(sc.path, sc.q0, sc.t0, sc.t_end, record_every=sc.decimation, start_on_path=sc.start_on_path)

    # The columns: one list, the three ways and the scenario's own. Solver.run carries no
    # loads: a statics scenario's (a [mechanics] table) tension and loaded-tip columns,
    # after every kinematic one, are ccr_sim's and run_scenario's only.
    assert header == list(run) == sc.columns
    assert list(mine) == header[:len(mine)] == robot.columns(sc.task)
    assert len(mine) == len(header) or robot.mechanics is not None
    rows = len(sim["t_s"])
    assert rows == len(run["t_s"]) == len(mine["t_s"]) > 2
    # ccr_sim and run_scenario: the same run and rows, bit for bit (%.17g reads back exactly).
    for name in header:
        np.testing.assert_array_equal(np.asarray(run[name], dtype=float), sim[name], err_msg=name)
    # Solver.run: the same trajectory through its own model and loop (rounding apart; the
    # cable accelerations, differences of speeds over dt, carry it 1 / dt larger).
    for name in mine:
        if name != "status":
            atol = 1e-10 if name.startswith("aL") else 1e-13
            np.testing.assert_allclose(mine[name], run[name], rtol=1e-12, atol=atol, err_msg=name)
    np.testing.assert_array_equal(mine["status"], run["status"])

    # q: the robot's own width, the same in both results, and what the CSV's section columns give.
    for result in (run, mine):
        assert result.q.shape == result.qdot.shape == (rows, robot.dof)
    np.testing.assert_allclose(mine.q, run.q, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(configurations(sim, robot), run.q, rtol=1e-12, atol=1e-13)
    # The first row is the start: q0 itself when the run does not first move onto the path.
    if not sc.start_on_path:
        np.testing.assert_array_equal(run.q[0], sc.q0)
    # The tip: the rows' x, y, z are the forward kinematics of their q.
    tips = robot.tip_positions(run.q)
    for axis, name in enumerate(("x_m", "y_m", "z_m")):
        np.testing.assert_allclose(sim[name], tips[:, axis], rtol=1e-12, atol=1e-13, err_msg=name)
