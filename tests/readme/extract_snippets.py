#!/usr/bin/env python3
"""Extract, compile and run the code snippets of README.md.

Only fenced code blocks whose info string starts with ``cpp`` or ``python``
are taken; every other block is ignored.

Command line (the ``readme_snippets`` CTest test)::

    extract_snippets.py README.md OUTDIR [--config snippet_config.json]

writes every ``cpp`` block to OUTDIR/snippet_NN.cpp and every ``python`` block
to OUTDIR/snippet_NN.py. With ``--config`` (a JSON file written by CMake:
compiler, flags, include dirs) each C++ snippet is then compiled and run, and
must exit with 0. A README with no ``cpp`` snippet is an error: the C++ quick
start is mandatory.

As a module (e.g. from a pytest test that runs the Python snippets)::

    from extract_snippets import snippets
    for code in snippets("README.md", "python"):
        exec(compile(code, "README.md", "exec"), {})
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Union

LANGS = ("cpp", "python")

_FENCE_OPEN = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})(?P<info>.*)$")


@dataclass
class Block:
    lang: str  # first word of the info string, lower-cased ("" if none)
    line: int  # 1-based line number of the first line of code
    code: str


def blocks(path: Union[str, os.PathLike]) -> List[Block]:
    """All fenced code blocks of a Markdown file, in order (CommonMark fences)."""
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    result: List[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE_OPEN.match(lines[i])
        if not m:
            i += 1
            continue
        fence = m.group("fence")
        info = m.group("info").strip()
        if fence[0] == "`" and "`" in info:  # not a fence (inline code)
            i += 1
            continue
        indent = len(m.group("indent"))
        lang = info.split()[0].lower() if info else ""
        close = re.compile(r"^ {0,3}" + re.escape(fence[0]) + "{" + str(len(fence)) + r",}\s*$")
        body: List[str] = []
        start = i + 2
        i += 1
        while i < len(lines) and not close.match(lines[i]):
            text = lines[i]
            # Remove up to `indent` spaces, as CommonMark does.
            strip = min(indent, len(text) - len(text.lstrip(" ")))
            body.append(text[strip:])
            i += 1
        i += 1  # skip the closing fence (or run past EOF)
        result.append(Block(lang=lang, line=start, code="\n".join(body) + ("\n" if body else "")))
    return result


def snippets(path: Union[str, os.PathLike], lang: str) -> List[str]:
    """The code of every fenced block tagged ``lang`` ("cpp" or "python")."""
    lang = lang.lower()
    return [b.code for b in blocks(path) if b.lang == lang]


def _clean(values) -> List[str]:
    return [v for v in (values or []) if v]


def _write_snippets(readme: Path, outdir: Path) -> dict:
    outdir.mkdir(parents=True, exist_ok=True)
    for old in outdir.glob("snippet_*"):
        if old.is_file():
            old.unlink()
    written = {lang: [] for lang in LANGS}
    ext = {"cpp": "cpp", "python": "py"}
    for block in blocks(readme):
        if block.lang not in LANGS:
            continue
        n = len(written[block.lang]) + 1
        path = outdir / f"snippet_{n:02d}.{ext[block.lang]}"
        if block.lang == "cpp":
            text = f'#line {block.line} "{readme.as_posix()}"\n' + block.code
        else:
            text = block.code
        path.write_text(text, encoding="utf-8")
        written[block.lang].append((path, block.line))
    return written


def _compile_and_run(cpp_snippets, config: dict, outdir: Path) -> int:
    cxx = config["cxx"]
    flags = _clean(config.get("flags"))
    includes = [f"-I{d}" for d in _clean(config.get("include_dirs"))]
    system = [a for d in _clean(config.get("system_include_dirs")) for a in ("-isystem", d)]
    defines = [f"-D{d}" for d in _clean(config.get("definitions"))]
    libs = _clean(config.get("libraries"))
    failures = 0
    commands = [[cxx, *flags, *defines, *includes, *system, str(src), "-o", str(outdir / src.stem), *libs]
                for src, _ in cpp_snippets]
    for src, line in cpp_snippets:
        print(f"[readme] compiling cpp snippet at README line {line}: {src.name}", flush=True)
    # The compiles at once (a few snippets, one compiler each): the test's time is one
    # snippet's compile, not their sum; they are run one by one, in README order.
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, len(commands))) as pool:
        results = list(pool.map(lambda cmd: subprocess.run(cmd, capture_output=True, text=True), commands))
    for (src, line), cmd, res in zip(cpp_snippets, commands, results):
        exe = outdir / src.stem
        if res.returncode != 0:
            failures += 1
            print(" ".join(cmd))
            print(res.stdout + res.stderr)
            print(f"[readme] FAILED to compile the snippet at README line {line}", flush=True)
            continue
        try:
            run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300, cwd=outdir)
        except subprocess.TimeoutExpired:
            failures += 1
            print(f"[readme] snippet at README line {line} timed out", flush=True)
            continue
        sys.stdout.write(run.stdout)
        sys.stdout.write(run.stderr)
        if run.returncode != 0:
            failures += 1
            print(f"[readme] snippet at README line {line} exited with {run.returncode}", flush=True)
        else:
            print(f"[readme] snippet at README line {line}: ok", flush=True)
    return failures


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("readme", type=Path)
    parser.add_argument("outdir", type=Path)
    parser.add_argument("--config", type=Path, help="JSON compile config; compile and run the cpp snippets")
    args = parser.parse_args(argv)

    readme = args.readme.resolve()
    if not readme.is_file():
        print(f"[readme] {readme} does not exist", file=sys.stderr)
        return 1
    outdir = args.outdir.resolve()
    written = _write_snippets(readme, outdir)
    n_cpp, n_py = len(written["cpp"]), len(written["python"])
    print(f"[readme] {readme.name}: {n_cpp} cpp snippet(s), {n_py} python snippet(s) -> {outdir}")
    if n_cpp == 0:
        print("[readme] FAILED: README has no ```cpp snippet (the C++ quick start is mandatory)", file=sys.stderr)
        return 1
    if args.config is None:
        return 0
    config = json.loads(args.config.read_text(encoding="utf-8"))
    failures = _compile_and_run(written["cpp"], config, outdir)
    if failures:
        print(f"[readme] {failures} of {n_cpp} cpp snippet(s) failed", file=sys.stderr)
        return 1
    print(f"[readme] all {n_cpp} cpp snippet(s) compiled and ran")
    return 0


if __name__ == "__main__":
    sys.exit(main())
