"""Design command: the workspace of a scenario's robot.

    python -m pyccr.workspace SCENARIO.toml --samples 1000000 --out DIR

samples the robot's configurations within its limits (Robot.workspace: each section
uniform in arc length, bending angle and plane angle; --beta-max bounds a bending range the
scenario leaves infinite, --stretch LO HI replaces its arc-length range by LO L0 .. HI L0),
streams them in chunks through the batch kernels into a voxel
grid (bounded memory for any --samples), and writes into DIR:

- ``summary.csv``: one row per quantity (quantity, value, unit): samples, the ranges
  sampled per section (beta_max, s_min, s_max), voxel edge, occupied voxels, volume, the
  volume with voxels twice as large and the two extrapolated (corrected_volume), that after
  half of the samples and the extrapolation in the samples as well (extrapolated_volume),
  whether the samples fill the voxels (saturated) and the samples needed for it, bounding box, status counts, percentiles of sigma_min, manipulability and cable travel;
- ``convergence.csv``: the volume estimate as samples grow (samples, volume_m3);
- ``workspace.npz``: the kept samples (points, status, sigma_min, manipulability, travel),
  which ``pyccr.plot.plot_workspace`` draws without the compiled extension;
- the figures of ``pyccr.plot.plot_workspace``: x-z and x-y slices, coloured by each value,
  and a 3D view.

``--density volume`` draws each section's arc length and bend by its own tip's volume
element instead of uniformly (docs/workspace.md compares the two). A progress line goes to
stderr, a note when a section's bending range is infinite in the scenario (then sampled up to
its curvature limit, kappa_lim s_max), and a note when the samples do not fill the voxels
(naming the samples needed). Bad input: one message naming the file, option or field,
exit status 1.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
import warnings
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np

_STATUS = ["ok", "limit_active", "near_singular", "unreachable", "invalid_input", "cap_reached"]


def _box(robot, beta_max: Optional[float], stretch: Optional[Sequence[float]]):
    """(n, 3) rows (beta_max, s_min, s_max) from the robot's limits with beta_max capped and
    the arc-length range replaced by stretch (ratios of L0), or None when neither is given."""
    if beta_max is None and stretch is None:
        return None
    limits = robot.limits
    lengths = np.asarray(robot.lengths, dtype=float)
    from . import section_kinds

    stretchable = {kind["name"] for kind in section_kinds() if kind["extensible"]}
    extensible = [c in stretchable for c in robot.section_charts]
    rows = []
    for i, L in enumerate(lengths):
        s_min = float(limits["s_min"][i]) if extensible[i] else L
        s_max = float(limits["s_max"][i]) if extensible[i] else L
        if stretch is not None and extensible[i]:
            s_min, s_max = stretch[0] * L, stretch[1] * L
        bend = float(limits["beta_max"][i])
        if beta_max is None and not np.isfinite(bend):
            import pyccr
            raise pyccr.CcrError(f"--stretch: limits.beta_max of section {i + 1} is infinite, and --stretch replaces "
                                 "the limits by an explicit range: give --beta-max RAD with it")
        rows.append((bend if beta_max is None else min(beta_max, bend), s_min, s_max))
    return np.array(rows)


class OptionError(ValueError):
    """A command-line option that breaks its rule (the message names it)."""


def check_options(args: argparse.Namespace) -> None:
    """Raises OptionError naming the first option outside its rule that Robot.workspace
    would see only through the box it makes (--beta-max, --stretch) or that the figures
    need (--keep)."""
    if args.beta_max is not None and not (math.isfinite(args.beta_max) and args.beta_max > 0):
        raise OptionError(f"--beta-max {args.beta_max!r}: must be finite and > 0 rad")
    if args.stretch is not None:
        lo, hi = args.stretch
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
            raise OptionError(f"--stretch {lo!r} {hi!r}: must be finite with 0 < LO <= HI (ratios of L0)")
    if args.keep == 0 and not args.no_figures:
        raise OptionError("--keep 0: the figures need kept samples; give --keep >= 1, or --no-figures")


#: Robot.workspace's arguments that name a command-line option of the same meaning.
_OPTIONS = ("samples", "seed", "voxel", "max_voxels", "keep", "threads", "density")


def option_message(message: str) -> str:
    """A Robot.workspace message about one of its arguments, naming the option instead
    ('samples: ...' -> '--samples: ...')."""
    for name in _OPTIONS:
        if message.startswith((name + ":", name + " =")):
            return "--" + name.replace("_", "-") + message[len(name):]
    return message


def bending_note(caught: Sequence[warnings.WarningMessage]) -> Optional[str]:
    """The note for stderr from Robot.workspace's warning that a bending range was sampled up
    to the curvature limit (an infinite limits.beta_max), naming --beta-max as the bound."""
    for w in caught:
        text = str(w.message)
        if text.startswith("limits.beta_max is infinite"):
            return "note: " + text.rsplit("; ", 1)[0] + "; --beta-max RAD bounds it"
    return None


def volume_note(caught: Sequence[warnings.WarningMessage]) -> Optional[str]:
    """The note for stderr from Robot.workspace's warning that the samples do not fill the
    voxels (saturated false), naming --samples and --voxel."""
    for w in caught:
        text = str(w.message)
        if text.startswith("volume: "):
            return "note: " + text.replace("samples are needed, or a larger voxel",
                                           "samples are needed (--samples), or a larger --voxel")
    return None


def summary_rows(ws: Dict[str, np.ndarray]) -> List[tuple]:
    """(quantity, value, unit) rows of a Robot.workspace result."""
    rows = [("samples", ws["samples"], "1")]
    if "volume" in ws:
        rows += [("voxel", ws["voxel"], "m"), ("voxels", ws["voxels"], "1"), ("volume", ws["volume"], "m^3"),
                 ("coarse_volume", ws["coarse_volume"], "m^3"), ("corrected_volume", ws["corrected_volume"], "m^3"),
                 ("half_corrected_volume", ws["half_corrected_volume"], "m^3"),
                 ("extrapolated_volume", ws["extrapolated_volume"], "m^3"), ("saturated", int(ws["saturated"]), "1"),
                 ("samples_needed", ws["samples_needed"], "1")]
    for i, (beta_max, s_min, s_max) in enumerate(ws.get("box", ())):
        rows += [(f"section{i + 1}_beta_max", beta_max, "rad"), (f"section{i + 1}_s_min", s_min, "m"),
                 (f"section{i + 1}_s_max", s_max, "m")]
    for axis, lo, hi in zip("xyz", ws["lo"], ws["hi"]):
        rows += [(f"{axis}_min", lo, "m"), (f"{axis}_max", hi, "m")]
    for name, count in zip(_STATUS, ws["status_counts"]):
        rows.append((f"status_{name}", int(count), "1"))
    units = {"sigma_min": "m/rad", "manipulability": "m^3/rad^3", "travel": "m"}
    for key, unit in units.items():
        if key in ws:
            values = np.asarray(ws[key], dtype=float)
            values = values[np.isfinite(values)]
            if len(values):
                for q in (0, 5, 50, 95, 100):
                    rows.append((f"{key}_p{q}", float(np.percentile(values, q)), unit))
    return rows


def write_outputs(ws: Dict[str, np.ndarray], out: Path) -> List[Path]:
    """summary.csv, convergence.csv and workspace.npz into out; returns their paths. The
    files are written through temporaries and committed together (all replaced or none:
    an interrupted or failed write leaves the old files); a FIFO, device or folder of one
    of these names is refused."""
    from pyccr.plot import _write_together

    out.mkdir(parents=True, exist_ok=True)
    files = []

    def csv_file(name: str, rows) -> None:
        text = io.StringIO(newline="")
        csv.writer(text).writerows(rows)
        files.append((out / name, text.getvalue().encode("utf-8")))

    csv_file("summary.csv", [["quantity", "value", "unit"]] +
             [[name, repr(float(value)) if isinstance(value, float) else value, unit]
              for name, value, unit in summary_rows(ws)])
    if "convergence" in ws:
        csv_file("convergence.csv", [["samples", "volume_m3"]] + [[int(n), repr(float(v))] for n, v in ws["convergence"]])
    arrays = {k: ws[k] for k in ("points", "status", "sigma_min", "manipulability", "travel") if k in ws}
    data = io.BytesIO()
    np.savez_compressed(data, **arrays)
    files.append((out / "workspace.npz", data.getvalue()))
    _write_together(files)
    return [path for path, _ in files]


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pyccr.workspace",
                                     description="Workspace, volume, dexterity and cable-travel maps of a scenario's robot.")
    parser.add_argument("scenario", type=Path, help="scenario TOML file (its robot, cables and limits)")
    parser.add_argument("--samples", type=int, default=1_000_000, help="configurations sampled (default 10^6)")
    parser.add_argument("--out", type=Path, default=Path("workspace"), help="folder for the outputs (default: workspace)")
    parser.add_argument("--sampling", choices=["halton", "uniform", "grid"], default="halton")
    parser.add_argument("--density", default="parameters",
                        help="parameters (default): uniform in (s, beta, theta); volume: s and beta by each section's "
                             "volume element")
    parser.add_argument("--seed", type=int, default=0, help="uniform: the seed; halton: the shift (default 0)")
    parser.add_argument("--voxel", type=float, default=0.01, help="voxel edge [m] (default 0.01)")
    parser.add_argument("--max-voxels", type=int, default=1 << 24, help="occupied voxels allowed (default 2^24)")
    parser.add_argument("--beta-max", type=float, default=None,
                        help="bending range of every section [rad] where the scenario's is wider or infinite")
    parser.add_argument("--stretch", type=float, nargs=2, default=None, metavar=("LO", "HI"),
                        help="arc lengths of the extensible sections from LO L0 to HI L0 instead of the scenario's limits")
    parser.add_argument("--keep", type=int, default=200_000, help="samples kept for the figures (default 200,000)")
    parser.add_argument("--threads", type=int, default=None, help="threads (default: every core)")
    parser.add_argument("--heights", type=float, nargs="*", default=None, help="heights z of the x-y slices [m]")
    parser.add_argument("--no-figures", action="store_true", help="write the CSV and NPZ files only")
    args = parser.parse_args(argv)

    import pyccr
    from pyccr import plot
    from pyccr._progress import ProgressBar

    try:
        check_options(args)
    except OptionError as e:
        print(f"pyccr.workspace: {e}", file=sys.stderr)
        return 1
    try:
        if not args.scenario.is_file():
            raise pyccr.CcrError(f"{args.scenario}: no such file")
        robot = pyccr.load_scenario(str(args.scenario)).robot
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ws = robot.workspace(args.samples, sampling=args.sampling, density=args.density, seed=args.seed,
                                 box=_box(robot, args.beta_max, args.stretch), voxel=args.voxel,
                                 max_voxels=args.max_voxels, dexterity=True, cables=robot.cable_count > 0,
                                 keep=args.keep, threads=args.threads, progress=ProgressBar("workspace"))
    except pyccr.CcrError as e:
        print(f"pyccr.workspace: {args.scenario}: {option_message(str(e))}", file=sys.stderr)
        return 1
    for note in (bending_note(caught), volume_note(caught)):
        if note:
            print(f"pyccr.workspace: {args.scenario}: {note}", file=sys.stderr)
    try:
        written = write_outputs(ws, args.out)
        if not args.no_figures:
            written += plot.plot_workspace(ws, args.out, heights=args.heights)
    except (OSError, pyccr.CcrError) as e:
        print(f"pyccr.workspace: --out {args.out}: {e}", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
