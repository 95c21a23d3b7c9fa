"""Long runs stop on Ctrl-C: Solver.run and run_scenario advance in chunks with the GIL
released and check for signals between them (a real SIGINT sent to a real child process).
Before, a run of 1e8 steps ignored Ctrl-C for hours."""

import os
import signal
import subprocess
import sys

import pytest

pyccr = pytest.importorskip("pyccr")

SOLVER_RUN = """
import pyccr
solver = pyccr.Solver(pyccr.paper_robot())
q = [1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5]
solver.run(pyccr.PaperPath(), q, 0.0, 0.01)  # warm: the module is loaded, the path works
print("started", flush=True)
solver.run(pyccr.PaperPath(), q, 0.0, 1e5, record_every=10**7)  # 1e8 steps: hours
print("finished", flush=True)
"""

RUN_SCENARIO = """
import pyccr
scenario = pyccr.paper_scenario(["solver.duration=1e5", "output.decimation=10000000"])  # 1e8 steps: hours
print("started", flush=True)
pyccr.run_scenario(scenario)
print("finished", flush=True)
"""


def interrupt(code):
    """Runs code in a child interpreter, sends SIGINT once it printed 'started', returns
    (return code, stdout, stderr). A child that ignores the signal is killed after 120 s
    and fails the test."""
    env = dict(os.environ)
    # SIGINT as a terminal delivers it: a runner started in the background (`&` in a script,
    # nohup, some CI services) passes SIGINT on ignored, and an interpreter that starts with
    # it ignored installs no KeyboardInterrupt handler, so the child would never see Ctrl-C.
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=env, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    first = child.stdout.readline()
    assert first.strip() == "started", child.communicate()[1]
    child.send_signal(signal.SIGINT)
    try:
        out, err = child.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        child.kill()
        out, err = child.communicate()
        pytest.fail("the run ignored SIGINT")
    return child.returncode, first + out, err


def test_solver_run_stops_on_ctrl_c():
    rc, out, err = interrupt(SOLVER_RUN)
    assert "finished" not in out
    assert rc != 0
    assert "KeyboardInterrupt" in err


@pytest.mark.skipif(not pyccr.HAS_SCENARIOS, reason="pyccr was built without toml++ (no scenario files)")
def test_run_scenario_stops_on_ctrl_c():
    rc, out, err = interrupt(RUN_SCENARIO)
    assert "finished" not in out
    assert rc != 0
    assert "KeyboardInterrupt" in err
