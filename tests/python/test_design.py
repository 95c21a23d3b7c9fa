"""pyccr.design: the problem as data and its errors, the evaluation of one design against
closed forms of a single arc, the search (Pareto front, resume after an interruption), the
scenario files it writes (run by the scenario runner), and Dask: a LocalCluster of two
worker processes gives the in-process results bit for bit, also when a worker is killed
mid-run, and an unreachable scheduler gets a one-line error."""

from __future__ import annotations

import importlib.util
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import pyccr

tomllib = pytest.importorskip("tomllib" if sys.version_info >= (3, 11) else "tomli")
design = pytest.importorskip("pyccr.design")
from pyccr.design import (Design, DesignError, DesignSpace, Problem, Region, SearchSettings, Targets, evaluate,  # noqa: E402
                          load_design, pareto_front, run_in_process, search)

ROOT = Path(__file__).resolve().parents[2]
needs_search = pytest.mark.skipif(not all(importlib.util.find_spec(m) for m in ("optuna", "dask", "distributed")),
                                  reason="the search needs the [design] extra (optuna, dask, distributed)")
ENDOSCOPE = ROOT / "scenarios" / "design_endoscope.toml"
# One pytest-xdist worker runs the whole module (scripts/test.sh: --dist loadgroup), so its
# module fixtures (the reference search, the LocalCluster) are made once.
pytestmark = pytest.mark.xdist_group("design")


def arc(L: float, beta: float, theta: float):
    """Tip position and end tangent of one section of arc length L bent by beta in plane theta (eq. 2)."""
    g = (1.0 - math.cos(beta)) / beta
    tip = L * np.array([g * math.cos(theta), g * math.sin(theta), math.sin(beta) / beta])
    tangent = np.array([math.sin(beta) * math.cos(theta), math.sin(beta) * math.sin(theta), math.cos(beta)])
    return tip, tangent


def one_section(**targets) -> Problem:
    space = DesignSpace(sections=(1,), length=(0.1, 0.1), hole_radius=(0.003, 0.003), beta_max=(2.0, 2.0))
    return Problem(space, Targets(**targets))


ONE = Design((0.1,), 0.003, 10, 2.0)


# ---- the problem as data ----------------------------------------------------------------

def test_the_endoscope_file_reads_as_written():
    problem, settings = load_design(ENDOSCOPE)
    raw = tomllib.loads(ENDOSCOPE.read_text())
    assert problem.space.sections == (2, 3)
    assert problem.space.beta_max == pytest.approx((math.radians(45), math.radians(120)))
    assert problem.targets.points.shape == (8, 3)
    np.testing.assert_allclose(np.linalg.norm(problem.targets.directions, axis=1), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(problem.targets.directions, raw["targets"]["directions"], atol=1e-7)
    assert problem.targets.angle_tolerance == pytest.approx(math.radians(5.0))
    assert settings == SearchSettings(designs=1200, population=60, seed=1)


GOOD = """
[design]
sections = [2, 3]
length = [0.05, 0.1]
[targets]
points = [[0.0, 0.05, 0.12]]
"""


@pytest.mark.parametrize("change, message", [
    (("sections = [2, 3]", "sections = []"), "design.sections: empty"),
    (("length = [0.05, 0.1]", "length = [0.1, 0.05]"), "design.length: min 0.1 > max 0.05"),
    (("length = [0.05, 0.1]", "length = [nan, 0.1]"), "design.length[0]: must be finite"),
    (("length = [0.05, 0.1]", "length = [0.05, 0.1]\nhole_radius = [0.003, 0.002]"), "design.hole_radius: min"),
    (("[[0.0, 0.05, 0.12]]", "[[0.0, 0.05, 0.12], [0.0, 0.0, 0.31]]"), "targets.points[1]: 0.31 m from the base, beyond"),
    (("[[0.0, 0.05, 0.12]]", "[[0.0, nan, 0.12]]"), "targets.points[0]: must be finite"),
    (("[[0.0, 0.05, 0.12]]", "[[0.0, 0.05, 0.12]]\ndirections = [[0.0, 0.0, 2.0]]"), "targets.directions[0]: must be a unit"),
    (("[[0.0, 0.05, 0.12]]", "[[0.0, 0.05, 0.12]]\nspeed = 1"), "targets.speed: unknown key"),
    (("[[0.0, 0.05, 0.12]]", "[[0.0, 0.05, 0.12]]\ncable_travel = -1.0"), "targets.cable_travel: must be > 0"),
    (("sections = [2, 3]", "sections = [2, 3]\nhole_radius = 0.05\nbeta_max = 2.0"), "design.hole_radius: a hole"),
])
def test_bad_input_names_the_field(change, message, tmp_path):
    text = GOOD.replace(*change)
    assert text != GOOD
    with pytest.raises(DesignError) as e:
        load_design(tomllib.loads(text))
    assert message in str(e.value)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(DesignError, match=str(path)):
        load_design(path)
    load_design(tomllib.loads(GOOD))


# ---- one design against a single arc's closed forms ---------------------------------------

@pytest.mark.parametrize("beta, theta", [(0.6, 0.4), (1.3, -2.0)])
def test_a_point_of_the_arc_is_reached_with_its_own_tangent_and_no_other(beta, theta):
    tip, tangent = arc(0.1, beta, theta)
    off = np.cross(tangent, [0.0, 0.0, 1.0])
    off /= np.linalg.norm(off)
    tilted = math.cos(0.3) * tangent + math.sin(0.3) * off  # 17 degrees from the only tangent there
    problem = one_section(points=[tip, tip], directions=[tangent, tilted], tolerance=1e-4,
                          angle_tolerance=math.radians(2.0))
    e = evaluate(problem, ONE)
    assert e.reached == [True, False]
    assert e.coverage == 0.5
    robot = ONE.robot()
    assert np.linalg.norm(robot.tip_position(e.q[0]) - tip) <= 1e-4
    # sigma_min of a finite-difference Jacobian of the tip position at that configuration.
    q, h = np.array(e.q[0]), 1e-6
    J = np.column_stack([(robot.tip_position(q + h * dq) - robot.tip_position(q - h * dq)) / (2 * h) for dq in np.eye(len(q))])
    assert e.sigma_min == pytest.approx(np.linalg.svd(J, compute_uv=False)[-1], rel=1e-6)
    assert e.direction_error <= math.radians(2.0)
    assert e.cost == pytest.approx(3 * 1.0 + 10.0 * 0.1)


def test_each_requirement_is_checked_on_the_robot():
    from pyccr.design.evaluate import requirements_met

    robot, straight = ONE.robot(), np.zeros(2)  # tip at (0, 0, 0.1), tool axis +z, every cable at rest
    tilt = [math.sin(0.1), 0.0, math.cos(0.1)]  # 5.7 degrees from +z
    tip = [0.0, 0.0, 0.1]

    def met(**targets):
        return requirements_met(robot, Targets(**targets), straight, 0)

    values = met(points=[tip], directions=[[0.0, 0.0, 1.0]], port=[0.0, 0.0, 0.05])
    assert values["position_error"] == pytest.approx(0.0, abs=1e-15) and values["direction_error"] == 0.0
    assert values["cable_travel"] == pytest.approx(0.0, abs=1e-15)
    assert met(points=[[0.0, 0.0, 0.0985]], tolerance=1e-3) is None  # 1.5 mm short
    assert met(points=[tip], directions=[tilt], angle_tolerance=math.radians(5.0)) is None
    assert met(points=[tip], directions=[tilt], angle_tolerance=math.radians(6.0)) is not None
    assert met(points=[tip], port=[0.003, 0.0, 0.05], port_tolerance=2e-3) is None
    assert met(points=[tip], port=[0.0015, 0.0, 0.05], port_tolerance=2e-3) is not None
    # Straight, x = L u / 2 and y = L v / 2 to first order (eq. 2 with u = beta cos theta): sigma_min = L / 2.
    assert met(points=[tip])["sigma_min"] == pytest.approx(0.05, rel=1e-9)
    assert met(points=[tip], sigma_min_floor=0.0499) is not None
    assert met(points=[tip], sigma_min_floor=0.0501) is None


def test_entry_port_and_cable_travel_decide_reachability():
    tip, _ = arc(0.1, 1.0, 0.0)
    # On the arc halfway (closed form), then 5 mm beside it.
    half, _ = arc(0.05, 0.5, 0.0)
    assert evaluate(one_section(points=[tip], port=half, port_tolerance=1e-3), ONE).coverage == 1.0
    assert evaluate(one_section(points=[tip], port=half + [0.0, 0.005, 0.0], port_tolerance=1e-3), ONE).coverage == 0.0
    # Continuous-arc travel of the hole at sigma = 0 is r beta = 3 mm; the discrete model's chords differ
    # by O(beta^2 / gaps^2): 2.5 mm stops it, 4 mm does not.
    e = evaluate(one_section(points=[tip], cable_travel=0.004), ONE)
    assert e.coverage == 1.0 and e.cable_travel == pytest.approx(0.003, rel=0.05)
    assert evaluate(one_section(points=[tip], cable_travel=0.0025), ONE).coverage == 0.0


def test_out_of_reach_points_count_as_missed_and_values_are_nan():
    space = DesignSpace(sections=(1,), length=(0.1, 0.2), hole_radius=(0.003, 0.003), beta_max=(2.0, 2.0))
    e = evaluate(Problem(space, Targets(points=[[0.0, 0.0, 0.15]])), ONE)
    assert e.reached == [False] and e.coverage == 0.0 and math.isnan(e.sigma_min)


def test_evaluation_is_bit_for_bit_repeatable():
    problem, _ = load_design(ENDOSCOPE)
    d = Design((0.05, 0.06, 0.04), 0.002, 8, 1.5, 0.01)
    assert evaluate(problem, d, seed=3).to_json() == evaluate(problem, d, seed=3).to_json()


# ---- regions and volume --------------------------------------------------------------------

def test_a_box_region_is_the_grid_of_cell_centres():
    # 20 x 10 mm, flat in z: cells of edge sqrt(200 / 8) = 5 mm, so 4 x 2 x 1.
    r = Region(box=([0.0, 0.0, 0.1], [0.02, 0.01, 0.1]), count=8)
    x, y = np.meshgrid([0.0025, 0.0075, 0.0125, 0.0175], [0.0025, 0.0075], indexing="ij")
    np.testing.assert_allclose(r.points, np.column_stack([x.ravel(), y.ravel(), np.full(8, 0.1)]), rtol=0, atol=1e-15)
    cube = Region(box=([-0.01, -0.01, 0.05], [0.01, 0.01, 0.07]), count=27).points
    assert cube.shape == (27, 3) and len(np.unique(cube[:, 0])) == 3
    assert (cube >= [-0.01, -0.01, 0.05]).all() and (cube <= [0.01, 0.01, 0.07]).all()
    np.testing.assert_allclose(cube.mean(axis=0), [0.0, 0.0, 0.06], atol=1e-15)
    assert Region(box=([0.0, 0.0, 0.1], [0.0, 0.0, 0.1]), count=5).points.shape == (1, 3)  # a point


def test_a_region_counts_the_points_on_the_reachable_surface():
    """One fixed-length section reaches only the surface of its arcs' tips (eq. 2): three of
    them are reached, the same three pulled 5 % toward the base (off the surface: r(beta) =
    2 L sin(beta / 2) / beta at the angle beta / 2 from the axis is one-to-one) are not."""
    on = [arc(0.1, b, t)[0] for b, t in ((0.5, 0.3), (1.0, -1.2), (1.5, 2.5))]
    problem = one_section(region=Region(cloud=on + [0.95 * p for p in on]), tolerance=1e-3)
    assert problem.targets.points.shape == (0, 3) and problem.targets.task_points.shape == (6, 3)
    e = evaluate(problem, ONE)
    assert e.reached == [True, True, True, False, False, False] and e.coverage == 0.5
    for k in range(3):
        assert np.linalg.norm(ONE.robot().tip_position(e.q[k]) - on[k]) <= 1e-3


def test_points_with_directions_and_a_region_without():
    tip, tangent = arc(0.1, 0.8, 0.0)
    targets = Targets(points=[tip], directions=[tangent], region=Region(cloud=[arc(0.1, 1.2, 1.0)[0]]))
    assert targets.direction(0) is not None and targets.direction(1) is None
    e = evaluate(one_section(points=[tip], directions=[tangent], region=Region(cloud=[arc(0.1, 1.2, 1.0)[0]]),
                             angle_tolerance=math.radians(2.0)), ONE)
    assert e.reached == [True, True]


def test_region_in_a_design_file(tmp_path):
    (tmp_path / "cavity.csv").write_text("x,y,z\n0.0,0.0,0.1\n0.01,0.0,0.09\n")
    base = GOOD.replace('points = [[0.0, 0.05, 0.12]]', 'region = { cloud = "cavity.csv" }')
    path = tmp_path / "d.toml"
    path.write_text(base)
    problem, _ = load_design(path)
    np.testing.assert_allclose(problem.targets.task_points, [[0.0, 0.0, 0.1], [0.01, 0.0, 0.09]], rtol=0, atol=0)
    path.write_text(GOOD.replace('points = [[0.0, 0.05, 0.12]]',
                                 'region = { box = [[-0.01, -0.01, 0.1], [0.01, 0.01, 0.12]], points = 8 }'))
    assert load_design(path)[0].targets.task_points.shape == (8, 3)


@pytest.mark.parametrize("region, message", [
    ('{ box = [[0.01, 0.0, 0.1], [0.0, 0.0, 0.1]] }', "targets.region.box: lo x 0.01 > hi x 0.0"),
    ('{ box = [[0.0, 0.0, 0.1], [0.01, 0.0, 0.1]], points = 0 }', "targets.region.points: must be an integer in 1..10000"),
    ('{ box = [[0.0, 0.0, 0.1], [0.01, 0.0, 0.1]], cloud = [[0.0, 0.0, 0.1]] }', "targets.region: give box"),
    ('{ cloud = [[0.0, nan, 0.1]] }', "targets.region.cloud[0]: must be finite"),
    ('{ cloud = "missing.csv" }', "targets.region.cloud: cannot read"),
    ('{ cloud = "bad.csv" }', "line 2: expected three numbers x, y, z [m]"),
    ('{ cloud = [[0.0, 0.0, 0.5]] }', "targets.region point 0 [0.0, 0.0, 0.5]: 0.5 m from the base, beyond"),
    ('{ size = 3 }', "targets.region.size: unknown key"),
])
def test_bad_regions_name_the_field(tmp_path, region, message):
    (tmp_path / "bad.csv").write_text("0.0,0.0,0.1\n0.0,0.1\n")
    path = tmp_path / "d.toml"
    path.write_text(GOOD.replace('points = [[0.0, 0.05, 0.12]]', f"region = {region}"))
    with pytest.raises(DesignError, match=re.escape(message)):
        load_design(path)


def test_volume_when_asked_is_the_designs_workspace_volume():
    """Two sections of 50 mm: the figure Robot.workspace gives for the same robot, samples,
    seed and voxel (its accuracy against closed forms is test_workspace's), inside the ball
    of the robot's length."""
    space = DesignSpace(sections=(2,), length=(0.05, 0.05), hole_radius=(0.003, 0.003), beta_max=(1.5, 1.5))
    d = Design((0.05, 0.05), 0.003, 10, 1.5)
    plain = evaluate(Problem(space, Targets(points=[[0.0, 0.0, 0.1]])), d)
    assert math.isnan(plain.volume)
    e = evaluate(Problem(space, Targets(points=[[0.0, 0.0, 0.1]], volume_samples=20000, volume_voxel=0.004)), d, seed=2)
    ball = 4.0 / 3.0 * math.pi * 0.1 ** 3
    assert 0.0 < e.volume < ball
    direct = d.robot().workspace(20000, seed=2, voxel=0.004, keep=0, threads=1)["corrected_volume"]
    assert e.volume == direct
    with pytest.raises(DesignError, match=re.escape("targets.volume.samples: must be an integer in 0..10^8")):
        Targets(points=[[0.0, 0.0, 0.1]], volume_samples=-1)


# ---- the search -------------------------------------------------------------------------

def small_problem():
    problem, _ = load_design(ENDOSCOPE)
    targets = Targets(points=problem.targets.points[:4], directions=problem.targets.directions[:4],
                      tolerance=1e-3, angle_tolerance=math.radians(10), seeds=2)
    return Problem(problem.space, targets, "small"), SearchSettings(designs=16, population=8, seed=5)


def as_json(records):
    return [json.dumps([r.trial, r.design.to_json(), r.evaluation.to_json()]) for r in records]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The small problem's search, in this process, once."""
    problem, settings = small_problem()
    path = tmp_path_factory.mktemp("reference") / "results.jsonl"
    return search(problem, settings, path, unit_size=3)


@needs_search
def test_front_is_the_non_dominated_set(reference):
    assert [r.trial for r in reference] == list(range(16))
    front = pareto_front(reference)
    assert front
    for r in reference:  # brute force: on the front iff no record dominates it
        dominated = any(o.evaluation.cost <= r.evaluation.cost and o.evaluation.coverage >= r.evaluation.coverage and
                        (o.evaluation.cost, o.evaluation.coverage) != (r.evaluation.cost, r.evaluation.coverage)
                        for o in reference)
        duplicate = any(o.trial < r.trial and (o.evaluation.cost, o.evaluation.coverage) ==
                        (r.evaluation.cost, r.evaluation.coverage) for o in reference)
        assert (r in front) == (not dominated and not duplicate)


@needs_search
def test_an_interrupted_search_resumes_to_the_same_records(reference, tmp_path):
    problem, settings = small_problem()
    evaluated = []

    def interrupted(problem_, units, seed):
        for i, result in run_in_process(problem_, units, seed):
            evaluated.extend(units[i])
            yield i, result
            if len(evaluated) >= 5:
                raise KeyboardInterrupt

    path = tmp_path / "results.jsonl"
    with pytest.raises(KeyboardInterrupt):
        search(problem, settings, path, runner=interrupted, unit_size=3)
    kept = len(path.read_text().splitlines()) - 1
    assert kept == 6  # two units of three: none lost
    path.write_text(path.read_text() + '{"trial": 6, "des')  # a line cut short by a kill: ignored

    def counting(problem_, units, seed):
        for i, result in run_in_process(problem_, units, seed):
            evaluated.extend(units[i])
            yield i, result

    evaluated.clear()
    resumed = search(problem, settings, path, runner=counting, unit_size=3)
    assert len(evaluated) == 16 - kept  # the finished designs are not evaluated again
    assert as_json(resumed) == as_json(reference)
    trials = [json.loads(line)["trial"] for line in path.read_text().splitlines()[1:]]
    assert sorted(trials) == list(range(16))
    with pytest.raises(DesignError, match="another design problem"):
        search(problem, SearchSettings(designs=16, population=8, seed=6), path)


@needs_search
def test_written_scenarios_run_through_their_targets(reference, tmp_path):
    from pyccr.design import output

    problem, _ = small_problem()
    written = output.write_outputs(problem, reference, tmp_path, figures=True)
    scenarios = sorted((tmp_path / "scenarios").glob("*.toml"))
    assert scenarios and (tmp_path / "pareto.png").stat().st_size > 0 and (tmp_path / "chosen_3d.png").exists()
    assert (tmp_path / "pareto.csv") in written
    front_rows = (tmp_path / "pareto.csv").read_text().splitlines()
    assert len(front_rows) == 1 + len(pareto_front(reference))
    if not pyccr.HAS_SCENARIOS:
        pytest.skip("pyccr built without scenario support")
    for path in scenarios:
        scenario_dict = tomllib.loads(path.read_text())
        trajectory, summary = pyccr.run_scenario(pyccr.load_scenario(str(path)))
        t = np.asarray(trajectory["t_s"])
        tip = np.column_stack([trajectory["x_m"], trajectory["y_m"], trajectory["z_m"]])
        for when, point in zip(scenario_dict["path"]["times"], scenario_dict["path"]["points"]):
            row = int(np.argmin(np.abs(t - when)))
            assert np.linalg.norm(tip[row] - point) < 2e-3, (path.name, when)


# ---- the command ------------------------------------------------------------------------

def run_cli(*args, timeout=120):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.run([sys.executable, "-m", "pyccr.design", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_import_pyccr_imports_neither_dask_nor_optuna():
    code = "import sys, pyccr, pyccr.design; print(sorted(m for m in ('dask', 'distributed', 'optuna') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


@needs_search
def test_command_errors_are_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(GOOD.replace("length = [0.05, 0.1]", "length = [0.1, 0.05]"))
    r = run_cli(bad, "--out", tmp_path / "out", "--in-process")
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "design.length: min 0.1 > max 0.05" in r.stderr
    with socket.socket() as s:  # a closed port on the loopback
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    r = run_cli(ENDOSCOPE, "--out", tmp_path / "out", "--scheduler", f"tcp://127.0.0.1:{port}", "--connect-timeout", "1")
    assert r.returncode == 1, r.stderr
    assert r.stderr.startswith(f"pyccr.design: --scheduler tcp://127.0.0.1:{port}: cannot connect within 1 s")
    assert r.stderr.count("\n") == 1, r.stderr


@needs_search
def test_ctrl_c_stops_the_command_cleanly_and_it_resumes(tmp_path):
    out = tmp_path / "out"
    command = [sys.executable, "-c", "import runpy, signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
               "sys.argv[0] = 'pyccr.design'; runpy.run_module('pyccr.design', run_name='__main__')",
               str(ENDOSCOPE), "--out", str(out), "--designs", "5000", "--population", "8", "--in-process", "--no-figures"]
    p = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    results = out / "results.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not results.exists() or len(results.read_text().splitlines()) < 4):
        time.sleep(0.01)
    os.killpg(p.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert err.splitlines()[-1].startswith("pyccr.design: interrupted; every finished design is in"), err
    trials = [json.loads(line)["trial"] for line in results.read_text().splitlines()[1:]]
    assert len(trials) == len(set(trials)) >= 3
    more = len(trials) + 5  # on from where it stopped, with a few designs more
    r = run_cli(ENDOSCOPE, "--out", out, "--designs", more, "--population", 8, "--in-process", "--no-figures")
    assert r.returncode == 0, r.stderr
    assert sorted(json.loads(line)["trial"] for line in results.read_text().splitlines()[1:]) == list(range(more))
    assert len((out / "designs.csv").read_text().splitlines()) == 1 + more


# ---- Dask -------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    from pyccr.design import cluster

    local = cluster.local_cluster(2)
    c = distributed.Client(local)
    yield c
    c.close()
    local.close()


@needs_search
def test_two_worker_processes_give_the_in_process_results(client, reference, tmp_path):
    from pyccr.design.cluster import DaskRunner

    problem, settings = small_problem()
    records = search(problem, settings, tmp_path / "results.jsonl", runner=DaskRunner(client), unit_size=3)
    assert len(client.scheduler_info()["workers"]) == 2
    assert as_json(records) == as_json(reference)


@needs_search
def test_the_command_on_a_named_scheduler_gives_the_in_process_front(client, reference, tmp_path):
    from pyccr.design.output import records_csv
    from pyccr.design.search import fingerprint

    problem, settings = small_problem()
    raw = tomllib.loads(ENDOSCOPE.read_text())
    design_table = ENDOSCOPE.read_text().split("[targets]")[0].replace('name = "endoscope"', 'name = "small"')
    points = ", ".join(str(p) for p in raw["targets"]["points"][:4])
    directions = ", ".join(str(d) for d in raw["targets"]["directions"][:4])
    path = tmp_path / "small.toml"
    path.write_text(design_table + f"[targets]\npoints = [{points}]\ndirections = [{directions}]\ntolerance = 0.001\n"
                    f"angle_tolerance_deg = 10.0\nseeds = 2\n\n[search]\ndesigns = 16\npopulation = 8\nseed = 5\n")
    written, written_settings = load_design(path)
    assert written_settings == settings and fingerprint(written, settings) == fingerprint(problem, settings)
    r = run_cli(path, "--out", tmp_path / "out", "--scheduler", client.scheduler.address, "--no-figures")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "designs.csv").read_bytes() == records_csv(problem, reference).encode()


@needs_search
def test_a_killed_worker_loses_and_doubles_nothing(client, reference, tmp_path):
    from pyccr.design.cluster import DaskRunner

    problem, settings = small_problem()
    killed, stop = [], threading.Event()

    def kill_a_busy_worker():
        """SIGKILL the first worker process seen running a task of the search."""
        while not stop.is_set() and not killed:
            busy = [w for w, tasks in client.processing().items() if tasks]
            if busy:
                pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.002)

    killer = threading.Thread(target=kill_a_busy_worker)
    killer.start()
    path = tmp_path / "results.jsonl"
    try:
        records = search(problem, settings, path, runner=DaskRunner(client), unit_size=1)
    finally:
        stop.set()
        killer.join()
    assert killed
    assert as_json(records) == as_json(reference)
    trials = [json.loads(line)["trial"] for line in path.read_text().splitlines()[1:]]
    assert sorted(trials) == list(range(16))
