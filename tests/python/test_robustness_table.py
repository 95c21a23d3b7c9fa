"""Keeps docs/robustness.md true: every table row whose Call column holds `py: ...` or
`sim: ...` is re-run here and its Gets column checked (the format is described at
the top of that page). A row that stops being true fails its test."""

from __future__ import annotations

import codecs
import math
import os
import re
import shlex
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pyccr

from conftest import NO_SCENARIOS_REASON, ROOT, ccr_sim_binary

DOC = ROOT / "docs" / "robustness.md"

CALL = re.compile(r"^`(py|sim): (.+)`$")
GETS = re.compile(r"^(?:(CcrError|TypeError|ValueError)|exit (\d+)|status (\w+))(?::\s*`(.+)`)?\s*$")


def split_row(line: str):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    return cells


def table_rows():
    rows = []
    for lineno, line in enumerate(DOC.read_text(encoding="utf-8").splitlines(), 1):
        if not line.startswith("|"):
            continue
        cells = split_row(line)
        calls = [c for c in cells if CALL.match(c)]
        if not calls:
            continue
        assert len(calls) == 1, f"docs/robustness.md:{lineno}: more than one Call cell"
        kind, call = CALL.match(calls[0]).groups()
        gets = cells[cells.index(calls[0]) + 1]
        m = GETS.match(gets)
        assert m, f"docs/robustness.md:{lineno}: cannot read the Gets cell {gets!r}"
        exc, code, status, text = m.groups()
        rows.append(pytest.param(kind, call, exc, None if code is None else int(code), status, text,
                                 id=f"row{cells[0]}-line{lineno}"))
    return rows


ROWS = table_rows()


def test_the_table_has_enough_checked_rows():
    assert len(ROWS) >= 25
    kinds = {p.values[0] for p in ROWS}
    assert kinds == {"py", "sim"}
    assert len({p.values[1] for p in ROWS}) == len(ROWS), "two rows make the same call"


def run_py(call, exc, status, text):
    namespace = {"pyccr": pyccr, "np": np, "math": math,
                 "q9": np.array([2.0, 0.3, 0.1, 1.5, 0.5, 1.0, 1.0, 0.4, -0.5])}
    if exc:
        expected = {"CcrError": pyccr.CcrError, "TypeError": TypeError, "ValueError": ValueError}[exc]
        with pytest.raises(expected) as info:
            eval(call, namespace)  # noqa: S307 - the calls are the documentation's own
        if exc == "TypeError":
            assert not isinstance(info.value, pyccr.CcrError)
        if text:
            assert text in str(info.value), f"{call}: message {str(info.value)!r} lacks {text!r}"
    else:
        result = eval(call, namespace)  # noqa: S307
        got = result["status"] if isinstance(result, dict) else result.status
        assert pyccr.Status(int(got)) == pyccr.Status[status], f"{call}: status {got!r}, expected {status}"


def run_sim(call, code, text, tmp_path: Path):
    exe = ccr_sim_binary()
    if exe is None:
        pytest.skip("ccr_sim is not built (build/release/apps/ccr_sim or $CCR_SIM)")
    tmp = str(tmp_path)
    args, inputs = [], set()
    for k, token in enumerate(shlex.split(call.replace("{tmp}", tmp))):
        if token.startswith("@"):
            path = tmp_path / f"input_{k}.toml"
            path.write_text(codecs.decode(token[1:], "unicode_escape"), encoding="utf-8")
            inputs.add(path.name)
            token = str(path)
        args.append(token)
    p = subprocess.run([str(Path(exe).resolve())] + args, cwd=tmp, capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, LC_ALL="C"))
    assert p.returncode == code, f"ccr_sim {args}: exit {p.returncode}, expected {code}; stderr: {p.stderr}"
    if text:
        want = text.replace("{tmp}", tmp)
        assert want in p.stderr, f"ccr_sim {args}: stderr {p.stderr!r} lacks {want!r}"
    if code != 0:
        left = sorted(set(os.listdir(tmp)) - inputs)
        assert left == [], f"ccr_sim {args} failed but left {left}"


@pytest.mark.parametrize("kind, call, exc, code, status, text", ROWS)
def test_row(kind, call, exc, code, status, text, tmp_path):
    if kind == "py":
        assert code is None, "a py row gets an exception or a status, not an exit code"
        if "load_scenario" in call and not pyccr.HAS_SCENARIOS:
            pytest.skip(NO_SCENARIOS_REASON)
        run_py(call, exc, status, text)
    else:
        assert code is not None, "a sim row gets an exit code"
        run_sim(call, code, text, tmp_path)
