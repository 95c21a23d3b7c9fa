"""Every ```python block of README.md runs as printed."""

import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "tests" / "readme"))
from extract_snippets import snippets  # noqa: E402

README = ROOT / "README.md"
BLOCKS = snippets(README, "python")


def test_readme_has_a_python_quick_start():
    assert BLOCKS, "README.md has no ```python block"


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs(index, capsys):
    exec(compile(BLOCKS[index], f"README.md (python block {index + 1})", "exec"), {"__name__": "__readme__"})
    assert capsys.readouterr().out.strip(), "the quick start prints its result"
