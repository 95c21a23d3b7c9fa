"""Scenario files through the C++ parser (ccr_io): path, TOML text and dict inputs, runs
that match ccr_sim's CSV, and the error when pyccr was built without toml++."""

import subprocess
import sys

import numpy as np
import pytest

import pyccr
from conftest import ROOT, ccr_sim_binary, requires_scenarios

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = None

SHORT = ["solver.duration=0.3"]


SCENARIO_CALLS = ["load_scenario", "paper_scenario", "paper_scenario_toml", "run_scenario", "run_scenario_to_files"]


@pytest.mark.skipif(pyccr.HAS_SCENARIOS, reason="pyccr was built with scenarios (toml++ found)")
@pytest.mark.parametrize("name", SCENARIO_CALLS + ["Scenario"])
def test_without_toml_the_functions_explain(name):
    """A build without toml++ keeps every scenario name; each call raises CcrError naming the cause."""
    assert name in pyccr.__all__
    with pytest.raises(pyccr.CcrError, match=f"^{name}: pyccr was built without scenario support: "
                                             "toml\\+\\+ \\(Debian: libtomlplusplus-dev\\) was not found"):
        getattr(pyccr, name)("scenarios/paper.toml")


def test_scenario_names_exist_in_every_build():
    for name in SCENARIO_CALLS + ["Scenario"]:
        assert name in pyccr.__all__ and callable(getattr(pyccr, name)), name
    assert isinstance(pyccr.HAS_SCENARIOS, bool)
    assert not isinstance(object(), pyccr.Scenario)


@requires_scenarios
def test_paper_scenario_resolved():
    sc = pyccr.paper_scenario()
    assert sc.name == "paper" and sc.task == "position" and sc.path_type == "paper"
    robot = sc.robot
    np.testing.assert_allclose(robot.lengths, [0.3, 0.5, 0.7])
    assert robot.chart == "paper" and robot.angles == "relative" and robot.cable_count == 9
    assert isinstance(sc.path, pyccr.PaperPath)
    assert sc.q0.shape == (9,)
    assert sc.columns[:4] == ["t_s", "xd_m", "yd_m", "zd_m"] and "dLbend3_3_m" in sc.columns
    assert sc.steps == int(np.ceil((sc.t_end - sc.t0) / sc.solver_options["dt"] - 1e-9))
    assert '"robot"' in sc.to_json()
    assert "Scenario(name='paper'" in repr(sc)


@requires_scenarios
@pytest.mark.skipif(tomllib is None, reason="tomllib needs Python 3.11")
def test_path_text_and_dict_give_identical_runs(tmp_path):
    text = pyccr.paper_scenario_toml()
    path = tmp_path / "paper.toml"
    path.write_text(text, encoding="utf-8")
    from_path = pyccr.load_scenario(path, overrides=SHORT)
    from_str_path = pyccr.load_scenario(str(path), overrides=SHORT)
    from_text = pyccr.load_scenario(text, overrides=SHORT, name="paper.toml")
    from_dict = pyccr.load_scenario(tomllib.loads(text), overrides=SHORT, name="paper.toml")
    assert from_path.overrides == SHORT and from_dict.overrides == SHORT
    assert from_path.to_json().replace(str(path), "paper.toml") == from_text.to_json()
    runs = [pyccr.run_scenario(s)[0] for s in (from_path, from_str_path, from_text, from_dict)]
    assert list(runs[0]) == from_path.columns
    for other in runs[1:]:
        assert list(other) == list(runs[0])
        for key in runs[0]:
            np.testing.assert_array_equal(other[key], runs[0][key])


@requires_scenarios
def test_run_scenario_summary_and_columns():
    sc = pyccr.paper_scenario(SHORT)
    run, summary = pyccr.run_scenario(sc)
    rows = len(run["t_s"])
    assert rows == summary["rows"] == sc.steps // sc.decimation + 1
    assert summary["steps"] == sc.steps
    for name in sc.columns:
        assert np.all(np.isfinite(run[name])), name
    err = np.sqrt(run["ex_m"] ** 2 + run["ey_m"] ** 2 + run["ez_m"] ** 2)
    assert summary["tracking_error_max"] >= err.max()
    assert summary["delta_max"].shape == (9,)
    assert np.all(summary["delta_max"] >= np.abs(np.stack([run[f"dL{i}_{k}_m"] for i in (1, 2, 3)
                                                            for k in (1, 2, 3)])).max(axis=1) - 1e-15)
    assert isinstance(summary["worst_status"], pyccr.Status)


@requires_scenarios
def test_run_agrees_with_python_solver():
    """run_scenario and a Solver built from the scenario's parts follow the same trajectory."""
    sc = pyccr.paper_scenario(SHORT)
    run, _ = pyccr.run_scenario(sc)
    solver = pyccr.Solver(sc.robot, sc.task, **sc.solver_options)
    mine = solver.run(sc.path, sc.q0, sc.t0, sc.t_end, record_every=sc.decimation, start_on_path=sc.start_on_path)
    assert list(mine) == list(run)
    for key in run:
        if key != "status":
            np.testing.assert_allclose(mine[key], run[key], rtol=1e-12, atol=1e-14, err_msg=key)


@requires_scenarios
def test_scenario_errors(tmp_path):
    with pytest.raises(pyccr.CcrError, match="unknown key"):
        pyccr.load_scenario({"robot": {"lenghts": [0.3]}})
    with pytest.raises(pyccr.CcrError, match="robot.lengths"):
        pyccr.load_scenario(pyccr.paper_scenario_toml(), overrides=["robot.lengths=[0.3, -0.5, 0.7]"])
    with pytest.raises(pyccr.CcrError, match="no_such.toml"):
        pyccr.load_scenario(tmp_path / "no_such.toml")
    with pytest.raises(pyccr.CcrError, match="scenario dict: robot.lengths\\[1\\]: expected a bool, int, float"):
        pyccr.load_scenario({"robot": {"lengths": [0.3, object()]}})
    with pytest.raises(pyccr.CcrError, match="overrides: expected a list"):
        pyccr.load_scenario(pyccr.paper_scenario_toml(), overrides="solver.dt=1e-3")
    with pytest.raises(pyccr.CcrError, match="expected a pyccr.Scenario"):
        pyccr.run_scenario({"robot": {}})


@requires_scenarios
def test_numpy_values_in_dicts():
    d = tomllib.loads(pyccr.paper_scenario_toml())
    d["robot"]["lengths"] = np.array([0.3, 0.5, 0.7])
    d["solver"]["dt"] = np.float64(1e-3)
    d["output"]["decimation"] = np.int64(10)
    sc = pyccr.load_scenario(d, overrides=SHORT)
    np.testing.assert_allclose(sc.robot.lengths, [0.3, 0.5, 0.7])


@requires_scenarios
def test_run_scenario_to_files(tmp_path):
    sc = pyccr.paper_scenario(SHORT)
    summary = pyccr.run_scenario_to_files(sc, str(tmp_path / "p.csv"))
    assert (tmp_path / "p.csv").is_file() and (tmp_path / "p.json").is_file()
    header = (tmp_path / "p.csv").read_text().splitlines()[0].split(",")
    assert header == sc.columns
    assert summary["rows"] == len((tmp_path / "p.csv").read_text().splitlines()) - 1


@requires_scenarios
@pytest.mark.skipif(ccr_sim_binary() is None, reason="ccr_sim is not built (build/release/apps/ccr_sim or $CCR_SIM)")
def test_paper_scenario_agrees_with_ccr_sim(tmp_path):
    csv = tmp_path / "p.csv"
    subprocess.run([str(ccr_sim_binary()), "-o", str(csv)], check=True, cwd=tmp_path, capture_output=True)
    data = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    run, _ = pyccr.run_scenario(pyccr.paper_scenario())
    assert list(data.dtype.names) == list(run)
    for key in run:
        ref = np.asarray(data[key], dtype=float)
        np.testing.assert_allclose(run[key], ref, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(ref).max()), err_msg=key)
