"""Figures of a ccr run (the paper's Figs. 6-14), a 3D view of the robot and an animation.

Command line (no display needed, matplotlib's Agg backend)::

    python -m pyccr.plot RUN.csv --out DIR [--sidecar RUN.json] [--frames RUN_frames.json]
                         [--instants 5] [--animate]

reads files only, so it needs NumPy and matplotlib (pillow for the GIF) but not the
compiled extension: RUN.csv (the columns of DESIGN section 6, as written by ccr_sim or by
:func:`save_run`), its JSON sidecar (same stem; the cable geometry) and its frames file
(``ccr_sim --frames``, the CRVisToolkit format of docs/crvis.md: the disk frames at chosen
instants, computed by ccr's forward kinematics), and writes into DIR:

=============================  ==================================================
``fig06_desired_path.png``     desired tip path in 3D (and the path reached)
``fig07_desired_velocity.png`` desired tip velocity
``fig08_curvatures.png``       curvature of each section
``fig09_bending_angles.png``   bending angle of each section
``fig10_orientation_angles.png`` orientation angle of each section
``fig11_path_error.png``       tracking error xd - x
``fig12_cables_section1.png``  cable changes of section 1: the paper's Delta L_bend
                               and the rest-referenced Delta L (Figs. 12-14; one
                               figure per section, numbered on)
``arc_lengths.png``            arc length of each section
``robot_3d.png``               the robot at a few instants of the frames file:
                               backbone, disks and cables (needs the sidecar and
                               the frames file; skipped with a note without them)
``tensions.png``               a statics run (a [mechanics] table): the cable
                               tensions of each section over time
``loaded_robot.png``           a statics run: the kinematic and the loaded tip
                               paths, and at a few instants the robot as the
                               kinematics put it (frames file) beside the robot
                               under its loads (computed with the extension,
                               skipped with a note without it)
``robot.gif``                  with ``--animate``: the robot, its disks and cables
                               at every instant of the frames file, the desired
                               path drawn
=============================  ==================================================

and prints the files written. Exit codes: 0 ok; 1 a file that cannot be read or drawn (one
line naming that file, CSV, sidecar or frames file, and the line, column or key with the
rule), a figure that cannot be written (naming ``--out``), or ``--animate`` without the
sidecar or the frames file; 2 a bad command line (argparse: e.g. ``--instants 0``). Cable holes are placed from the sidecar's geometry in each
disk frame, hole = p + R (r cos sigma, r sin sigma, 0), and joined by chords between the
disks. Library use: :func:`plot_run`, :func:`read_run`, :func:`read_sidecar`,
:func:`read_frames`, :func:`hole_paths`, :func:`draw_robot`, :func:`animate_run`; with
pyccr built also :func:`robot_from_sidecar`, :func:`configurations`, :func:`save_run`.
"""

from __future__ import annotations

import argparse
import hashlib
import io
import json
import math
import os
import re
import secrets
import stat
import sys
import tempfile
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import CcrError  # without the extension: a ValueError of the same name (pyccr/__init__.py)

__all__ = [
    "read_run",
    "read_sidecar",
    "sidecar_path_of",
    "read_frames",
    "frames_path",
    "robot_from_sidecar",
    "configurations",
    "loads_at",
    "hole_paths",
    "draw_robot",
    "plot_run",
    "animate_run",
    "save_run",
    "read_workspace",
    "workspace_slice",
    "plot_workspace",
    "main",
]

_CABLE_COLUMN = re.compile(r"^dL(\d+)_(\d+)_m$")
_SECTION_COLUMN = re.compile(r"^kappa(\d+)_1pm$")
_TENSION_COLUMN = re.compile(r"^tau(\d+)_(\d+)_N$")
# The sidecar's mechanics (the scenario's JSON) by the keys of Robot(mechanics=...).
_MECHANICS_KEYS = {"youngs_modulus_Pa": "youngs_modulus", "shear_modulus_Pa": "shear_modulus",
                   "poisson_ratio": "poisson_ratio", "outer_radius_m": "outer_radius", "inner_radius_m": "inner_radius",
                   "bending_stiffness_Nm2": "bending_stiffness", "torsional_stiffness_Nm2": "torsional_stiffness",
                   "axial_stiffness_N": "axial_stiffness", "mass_per_length_kgpm": "mass_per_length",
                   "disk_mass_kg": "disk_mass", "extensible": "extensible"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


# ---------------------------------------------------------------------------
# Reading


def sidecar_path_of(csv_path) -> Path:
    """The sidecar of a CSV, as ccr_sim names it: the stem + .json for a .csv name, else the name + .json."""
    p = Path(csv_path)
    return p.with_suffix(".json") if p.suffix == ".csv" else p.with_name(p.name + ".json")


def _read_regular(path) -> bytes:
    """The bytes of a regular file (a FIFO or a device would hang or never end); CcrError otherwise."""
    try:
        mode = os.stat(path).st_mode
    except OSError as e:
        raise CcrError(f"{path}: cannot read: {e.strerror}") from None
    if not stat.S_ISREG(mode):
        raise CcrError(f"{path}: not a regular file (a run is read from regular files only)")
    with open(path, "rb") as f:
        return f.read()


def _check_pair(csv_path, csv_bytes: bytes, sidecar: dict, sidecar_path) -> None:
    """Raises CcrError if the sidecar records a csv_sha256 that is not the CSV's."""
    recorded = sidecar.get("csv_sha256")
    if recorded is None:  # written before ccr recorded it
        return
    actual = hashlib.sha256(csv_bytes).hexdigest()
    if recorded != actual:
        raise CcrError(
            f"{sidecar_path} does not describe {csv_path}: the sidecar records the CSV's SHA-256 {recorded}, "
            f"the CSV's is {actual} (the files come from different runs, or one of them was changed)")


def _json_object(path: Path, what: str) -> dict:
    """The JSON object in the regular file path; CcrError naming the file for bytes that are
    not UTF-8 JSON (a truncated file included) or JSON that is not an object."""
    try:
        value = json.loads(_read_regular(path).decode("utf-8"))
    except UnicodeDecodeError as e:
        raise CcrError(f"{path}: not a {what}: byte {e.start + 1} is not UTF-8") from None
    except json.JSONDecodeError as e:
        raise CcrError(f"{path}: not a {what}: not valid JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
    except RecursionError:
        raise CcrError(f"{path}: not a {what}: nested too deep") from None
    if not isinstance(value, dict):
        raise CcrError(f"{path}: not a {what}: a JSON object is expected, the file holds a {_json_type(value)}")
    return value


def _json_type(value) -> str:
    """The JSON name of a decoded value's type, for messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, (int, float)):
        return "number"
    return {str: "string", list: "list", dict: "object"}.get(type(value), type(value).__name__)


def _number(value, where: str, *, integer: bool = False, minimum=None):
    """A JSON number (an integer if asked, finite, >= minimum if given); CcrError naming where."""
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or (not integer and not math.isfinite(value)):
        kind = "an integer" if integer else "a finite number"
        raise CcrError(f"{where}: must be {kind}, got {_json_type(value)} {json.dumps(value)[:40]}")
    if minimum is not None and value < minimum:
        raise CcrError(f"{where} = {value}: must be >= {minimum}")
    return value


def _list(value, where: str, *, nonempty: bool = False) -> list:
    if not isinstance(value, list):
        raise CcrError(f"{where}: must be a list, got a {_json_type(value)}")
    if nonempty and not value:
        raise CcrError(f"{where}: must not be empty")
    return value


def _object(value, where: str) -> dict:
    if not isinstance(value, dict):
        raise CcrError(f"{where}: must be an object, got a {_json_type(value)}")
    return value


def _check_sidecar(sidecar: dict, path: Path) -> dict:
    """The keys pyccr.plot reads from a sidecar, checked: csv_sha256 (a string or null) and
    cables (a list of {section >= 1, radius_m >= 0, angle_rad}, or the scenario's
    {"list": [...]}). CcrError naming the file and the key."""
    sha = sidecar.get("csv_sha256")
    if sha is not None and not isinstance(sha, str):
        raise CcrError(f"{path}: csv_sha256: must be a string (the CSV's SHA-256), got a {_json_type(sha)}")
    cables = sidecar.get("cables")
    if cables is None:
        return sidecar
    key = "cables"
    if isinstance(cables, dict):  # the scenario's form {"list": [...]}
        cables, key = cables.get("list", []), "cables.list"
    for k, c in enumerate(_list(cables, f"{path}: {key}")):
        where = f"{path}: {key}[{k + 1}]"
        _object(c, where)
        for name in ("section", "radius_m", "angle_rad"):
            if name not in c:
                raise CcrError(f"{where}: no '{name}' (each cable has section, radius_m and angle_rad)")
        _number(c["section"], f"{where}.section", integer=True, minimum=1)
        _number(c["radius_m"], f"{where}.radius_m", minimum=0)
        _number(c["angle_rad"], f"{where}.angle_rad")
    return sidecar


def _load_sidecar(path: Path) -> Optional[dict]:
    if not path.is_file():
        return None
    return _check_sidecar(_json_object(path, "sidecar (a ccr_sim JSON sidecar)"), path)


def _read_csv(path, data: bytes) -> Dict[str, np.ndarray]:
    """The columns of a run's CSV: a header of unique names, then at least one row of as many
    numbers. CcrError naming the file, the line and the column of the first thing wrong."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise CcrError(f"{path}: not a run's CSV: byte {e.start + 1} is not UTF-8") from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise CcrError(f"{path}: empty: a run's CSV has a header row of column names, then its rows")
    names = [n.strip() for n in lines[0].split(",")]
    seen = set()
    for k, name in enumerate(names):
        if not name:
            raise CcrError(f"{path}: line 1: column {k + 1} has no name")
        if name in seen:
            raise CcrError(f"{path}: line 1: the column '{name}' appears twice")
        seen.add(name)
    if len(lines) < 2:
        raise CcrError(f"{path}: no rows: a run's CSV has at least one row below its header")
    try:
        table = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, ndmin=2, dtype=float)
    except ValueError:
        table = None
    if table is None or table.shape[1] != len(names):
        for lineno, line in enumerate(lines[1:], start=2):
            cells = line.split(",")
            if len(cells) != len(names):
                raise CcrError(f"{path}: line {lineno} has {len(cells)} values, the header {len(names)} columns")
            for name, cell in zip(names, cells):
                try:
                    float(cell)
                except ValueError:
                    raise CcrError(f"{path}: line {lineno}, column '{name}': {cell.strip()[:40]!r} is not a number") \
                        from None
        raise CcrError(f"{path}: not a run's CSV: not a table of numbers")
    return {name: table[:, k].copy() for k, name in enumerate(names)}


def read_run(csv_path, sidecar_path=None) -> Dict[str, np.ndarray]:
    """The CSV as a dict {column: array (rows,)}, columns in file order. If its sidecar
    (sidecar_path, default the CSV's stem + .json) exists and records the CSV's SHA-256,
    the CSV must match it: CcrError says when the pair does not. CcrError, naming the file
    (and line, column or key), for a CSV that is empty, has no rows, a repeated column, a
    row of another length or a value that is not a number, and for a sidecar that is not a
    JSON object or holds a key pyccr.plot reads with the wrong type."""
    data_bytes = _read_regular(csv_path)
    side_path = Path(sidecar_path) if sidecar_path else sidecar_path_of(csv_path)
    sidecar = _load_sidecar(side_path)
    if sidecar is not None:
        _check_pair(csv_path, data_bytes, sidecar, side_path)
    return _read_csv(csv_path, data_bytes)


def read_sidecar(csv_path, sidecar_path=None) -> Optional[dict]:
    """The JSON sidecar of a CSV (same stem, .json), or None if there is none. If it records
    the CSV's SHA-256, the CSV must match it: CcrError says when the pair does not."""
    path = Path(sidecar_path) if sidecar_path else sidecar_path_of(csv_path)
    sidecar = _load_sidecar(path)
    if sidecar is not None:
        _check_pair(csv_path, _read_regular(csv_path), sidecar, path)
    return sidecar


def _matrix(value, default):
    if value is None:
        return default
    return np.asarray(value, dtype=float).reshape(3, 3)


def _vector(value, default):
    if value is None:
        return default
    return np.asarray(value, dtype=float).reshape(3)


def frames_path(csv_path) -> Path:
    """The frames file beside a CSV: its stem + ``_frames.json`` (``out/paper.csv`` ->
    ``out/paper_frames.json``), the name scripts/run.sh gives ``ccr_sim --frames``."""
    csv_path = Path(csv_path)
    return csv_path.with_name(csv_path.stem + "_frames.json")


def read_frames(path) -> Optional[dict]:
    """The frames file (docs/crvis.md) as ``{"t": (K,) [s], "g": (K, rows, 16),
    "seg_end": (n,) 1-based, "per_section": P}``, or None if there is none. CcrError naming
    the file and the key for anything but that layout: not a JSON object, another format,
    no instants, an instant whose t_s is not a finite number or whose g is not rows of 16
    finite numbers (as many in every instant), seg_end not increasing integers from 1 whose
    last is the row count, per_section not an integer >= 1."""
    path = Path(path)
    if not path.is_file():
        return None
    data = _json_object(path, "ccr frames file")
    if data.get("format") != "ccr CRVisToolkit frames":
        raise CcrError(f"{path}: not a ccr frames file (format {data.get('format')!r}, "
                       "expected 'ccr CRVisToolkit frames')")
    for key in ("instants", "seg_end", "per_section"):
        if key not in data:
            raise CcrError(f"{path}: no '{key}' (a frames file has instants, seg_end and per_section)")
    instants = _list(data["instants"], f"{path}: instants", nonempty=True)
    t, g = [], []
    for k, instant in enumerate(instants):
        where = f"{path}: instants[{k + 1}]"
        _object(instant, where)
        t.append(_number(instant.get("t_s"), f"{where}.t_s"))
        rows = _list(instant.get("g"), f"{where}.g", nonempty=True)
        for r, row in enumerate(rows):
            if not isinstance(row, list) or len(row) != 16:
                raise CcrError(f"{where}.g[{r + 1}]: must be a list of 16 numbers (a 4x4 transform, column-major)")
            for c, x in enumerate(row):
                _number(x, f"{where}.g[{r + 1}][{c + 1}]")
        if g and len(rows) != len(g[0]):
            raise CcrError(f"{where}.g: {len(rows)} rows, instants[1].g {len(g[0])} (every instant has the same rows)")
        g.append(rows)
    rows = len(g[0])
    seg_end = _list(data["seg_end"], f"{path}: seg_end", nonempty=True)
    for i, end in enumerate(seg_end):
        _number(end, f"{path}: seg_end[{i + 1}]", integer=True, minimum=1 if i == 0 else seg_end[i - 1] + 1)
    if seg_end[-1] != rows:
        raise CcrError(f"{path}: seg_end[{len(seg_end)}] = {seg_end[-1]}: the last section must end on the last of "
                       f"the {rows} rows of each instant's g")
    per_section = _number(data["per_section"], f"{path}: per_section", integer=True, minimum=1)
    return {
        "t": np.array(t, dtype=float),
        "g": np.array(g, dtype=float),
        "seg_end": np.asarray(seg_end, dtype=int),
        "per_section": int(per_section),
    }


def _pyccr():
    import pyccr  # the compiled extension: only the helpers that build a Robot need it

    return pyccr


def robot_from_sidecar(sidecar: dict):
    """The pyccr.Robot a sidecar describes (lengths, chart, angles, cables, disk model, base
    and tool). Needs the compiled extension."""
    pyccr = _pyccr()
    scenario_robot = (sidecar.get("scenario") or {}).get("robot") or {}
    lengths = sidecar.get("lengths_m", scenario_robot.get("lengths_m"))
    if lengths is None:
        raise pyccr.CcrError("sidecar: no robot lengths ('lengths_m')")
    cables = _cable_list(sidecar)
    disk = sidecar.get("disk_model") or {}
    return pyccr.Robot(
        lengths,
        chart=sidecar.get("chart", scenario_robot.get("chart", "paper")),
        angles=sidecar.get("angles", scenario_robot.get("angles", "absolute")),
        cables=cables or None,
        cable_model=disk.get("model", "continuous"),
        disk_gaps=int(disk.get("disk_gaps", 10)),
        disk_thickness=float(disk.get("disk_thickness_m", 0.0)),
        shared_holes=bool(disk.get("shared_holes", False)),
        base_rotation=_matrix(scenario_robot.get("base_rotation"), None),
        base_position=_vector(scenario_robot.get("base_position_m"), None),
        tool_rotation=_matrix(scenario_robot.get("tool_rotation"), None),
        tool_offset=_vector(scenario_robot.get("tool_offset_m"), None),
        section_charts=sidecar.get("section_charts"),
        plane_angles=sidecar.get("plane_angles_rad"),
        spacers=[(int(sp["after"]), float(sp["length_m"])) for sp in sidecar.get("spacers") or []] or None,
        mechanics=_mechanics_from_sidecar(sidecar),
    )


def _mechanics_from_sidecar(sidecar: dict) -> Optional[dict]:
    """The Robot(mechanics=...) dict of a statics run's sidecar, or None."""
    mech = (sidecar.get("scenario") or {}).get("mechanics")
    if not mech:
        return None
    sections = mech.get("sections") or []
    out = {key: [s[field] for s in sections] for field, key in _MECHANICS_KEYS.items()}
    tensions = mech.get("tensions") or []
    if tensions:
        out["tau_min"] = [t["tau_min_N"] for t in tensions]
        out["tau_max"] = [math.inf if t["tau_max_N"] is None else t["tau_max_N"] for t in tensions]  # JSON: inf as null
    return out


def loads_at(sidecar: dict, t) -> Tuple[np.ndarray, np.ndarray]:
    """The [load] table of a statics run's sidecar at times t (K,): wrenches (K, 6) = (tip
    force [N], tip moment [N m]) and gravity (K, 3) [m/s^2], base frame; linear between the
    table's times, held outside (as the run)."""
    load = (sidecar.get("scenario") or {}).get("load") or {}
    t = np.atleast_1d(np.asarray(t, dtype=float))
    times = np.asarray(load.get("times_s") or [], dtype=float)

    def series(key):
        v = np.asarray(load.get(key) or [[0.0, 0.0, 0.0]], dtype=float).reshape(-1, 3)
        if len(v) == 1:
            return np.tile(v[0], (len(t), 1))
        return np.stack([np.interp(t, times, v[:, j]) for j in range(3)], axis=1)

    return np.hstack([series("tip_force_N"), series("tip_moment_Nm")]), series("gravity_mps2")


def configurations(run: Dict[str, np.ndarray], robot) -> np.ndarray:
    """Joint vectors q (rows, m) of a run, rebuilt from its kappa/beta/theta/s columns in
    the robot's chart and angle convention (the inverse of the CSV's section columns): each
    variable by its name, as pyccr.section_kinds() gives the chart's variables."""
    from . import section_kinds

    variables = {kind["name"]: kind["variables"] for kind in section_kinds()}
    rows = len(run["t_s"])
    q = np.empty((rows, robot.dof))
    j = 0
    for i, chart in enumerate(robot.section_charts, start=1):
        beta, theta = run[f"beta{i}_rad"], run[f"theta{i}_rad"]
        written = {"kappa": lambda: run[f"kappa{i}_1pm"], "beta": lambda: beta, "theta": lambda: theta,
                   "s": lambda: run[f"s{i}_m"], "u": lambda: beta * np.cos(theta), "v": lambda: beta * np.sin(theta)}
        for name in variables[chart]:
            q[:, j] = written[name]()  # a planar section's theta column holds its fixed plane angle
            j += 1
    return q


def _sections(run) -> List[int]:
    return sorted(int(m.group(1)) for m in map(_SECTION_COLUMN.match, run) if m)


def _cables_by_section(run) -> Dict[int, List[int]]:
    out: Dict[int, List[int]] = {}
    for name in run:
        m = _CABLE_COLUMN.match(name)
        if m:
            out.setdefault(int(m.group(1)), []).append(int(m.group(2)))
    return {i: sorted(ks) for i, ks in sorted(out.items())}


# ---------------------------------------------------------------------------
# Drawing


def _cable_list(sidecar: Optional[dict]) -> List[Tuple[int, float, float]]:
    """(section, radius [m], angle [rad]) of each cable in a sidecar."""
    cables = (sidecar or {}).get("cables") or []
    if isinstance(cables, dict):  # the scenario's form {"list": [...]}
        cables = cables.get("list", [])
    return [(int(c["section"]), float(c["radius_m"]), float(c["angle_rad"])) for c in cables]


def hole_paths(g: np.ndarray, seg_end: Sequence[int], cables) -> List[np.ndarray]:
    """World positions (rows, 3) [m] of each cable's hole in the disk frames g (rows, 16) of
    one instant of a frames file, from the base to the cable's end disk: p + R (r cos sigma,
    r sin sigma, 0) per frame, each section's start frame included (after a spacer its far
    end, so the path runs straight through the spacer; elsewhere the junction repeated).
    cables: (section, r [m], sigma [rad]) as in the sidecar."""
    R = g[:, :12].reshape(-1, 3, 4)[:, :, :3].transpose(0, 2, 1)  # column-major: columns 0..2 of the 4x4
    p = g[:, 12:15]
    out = []
    for sec, r, sigma in cables:
        last = int(seg_end[int(sec) - 1])
        hole = np.array([r * math.cos(sigma), r * math.sin(sigma), 0.0])
        out.append(p[:last] + R[:last] @ hole)
    return out


def _disk_radii(g: np.ndarray, seg_end: Sequence[int], cables) -> np.ndarray:
    """Radius [m] of each disk row: just outside the outermost hole through it (2 % of the
    robot's length where no cable passes)."""
    rows = g.shape[0]
    section = np.searchsorted(np.asarray(seg_end) - 1, np.arange(rows))  # 0-based section of each row
    hole_r = np.zeros(len(seg_end))
    for sec, r, _ in cables:
        hole_r[: int(sec)] = np.maximum(hole_r[: int(sec)], r)
    length = float(np.sum(np.linalg.norm(np.diff(g[:, 12:15], axis=0), axis=1)))
    return np.where(hole_r > 0, 1.4 * hole_r, 0.02 * max(length, 1e-3))[section]


_RING = np.stack([np.cos(np.linspace(0.0, 2.0 * math.pi, 33)), np.sin(np.linspace(0.0, 2.0 * math.pi, 33)),
                  np.zeros(33)])


def _robot_lines(g: np.ndarray, seg_end: Sequence[int], cables) -> Tuple[np.ndarray, List[np.ndarray], List[np.ndarray]]:
    """The polylines of one instant: backbone (rows, 3), disk circles, cable paths."""
    R = g[:, :12].reshape(-1, 3, 4)[:, :, :3].transpose(0, 2, 1)
    p = g[:, 12:15]
    radii = _disk_radii(g, seg_end, cables)
    disks = [(p[k][:, None] + R[k] @ (radii[k] * _RING)).T for k in range(g.shape[0])]
    return p, disks, hole_paths(g, seg_end, cables)


def draw_robot(ax, g: np.ndarray, seg_end: Sequence[int], cables, *, color="C0", alpha: float = 1.0,
               label: Optional[str] = None) -> None:
    """Draws one instant of a frames file (g: rows x 16, seg_end 1-based) on a 3D axis: the
    backbone through the disk frames, each disk (a circle just outside its outermost hole)
    and every cable (its hole in each disk, chords between disks); cables as in the sidecar."""
    backbone, disks, paths = _robot_lines(g, seg_end, cables)
    ax.plot(backbone[:, 0], backbone[:, 1], backbone[:, 2], color=color, lw=2.5, alpha=alpha, label=label)
    for circle in disks:
        ax.plot(circle[:, 0], circle[:, 1], circle[:, 2], color="0.45", lw=0.7, alpha=alpha)
    for (sec, _, _), path in zip(cables, paths):
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color=f"C{1 + (int(sec) - 1) % 9}", lw=0.8, alpha=alpha)


def _equal_3d(ax, points: np.ndarray) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    c, r = (lo + hi) / 2.0, max(float(np.max(hi - lo)) / 2.0, 1e-3)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)


def _time_plot(plt, out: Path, name: str, t, series: Sequence[Tuple[np.ndarray, str]], ylabel: str, title: str):
    fig, ax = plt.subplots(figsize=(7, 4))
    for y, label in series:
        ax.plot(t, y, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = out / name
    _save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path


def plot_run(csv_path, out_dir, sidecar_path=None, instants: int = 5, frames_file=None) -> List[Path]:
    """Writes the figures of a run (see the module doc) into out_dir; returns their paths.
    frames_file: the frames file (default :func:`frames_path` of the CSV)."""
    plt = _pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    run = read_run(csv_path, sidecar_path)
    _require_columns(run, csv_path)
    robot = _robot_files(csv_path, sidecar_path, frames_file, "robot_3d.png")  # read before any figure is written
    t = run["t_s"]
    sections = _sections(run)
    written: List[Path] = []

    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(run["xd_m"], run["yd_m"], run["zd_m"], label="desired")
    ax.plot(run["x_m"], run["y_m"], run["z_m"], "--", label="reached")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("Desired endpoint path (Fig. 6)")
    ax.legend()
    fig.tight_layout()
    written.append(out / "fig06_desired_path.png")
    _save_figure(fig, written[-1], dpi=120)
    plt.close(fig)

    written.append(_time_plot(plt, out, "fig07_desired_velocity.png", t,
                              [(run["vxd_mps"], "vx_d"), (run["vyd_mps"], "vy_d"), (run["vzd_mps"], "vz_d")],
                              "velocity [m/s]", "Desired endpoint velocity (Fig. 7)"))
    written.append(_time_plot(plt, out, "fig08_curvatures.png", t,
                              [(run[f"kappa{i}_1pm"], f"kappa{i}") for i in sections],
                              "curvature [1/m]", "Curvatures of the sections (Fig. 8)"))
    written.append(_time_plot(plt, out, "fig09_bending_angles.png", t,
                              [(run[f"beta{i}_rad"], f"beta{i}") for i in sections],
                              "bending angle [rad]", "Bending angles (Fig. 9)"))
    written.append(_time_plot(plt, out, "fig10_orientation_angles.png", t,
                              [(run[f"theta{i}_rad"], f"theta{i}") for i in sections],
                              "orientation angle [rad]", "Orientation angles (Fig. 10)"))
    written.append(_time_plot(plt, out, "fig11_path_error.png", t,
                              [(run["ex_m"], "ex"), (run["ey_m"], "ey"), (run["ez_m"], "ez")],
                              "error [m]", "Path error of the endpoint, xd - x (Fig. 11)"))

    for number, (i, ks) in enumerate(_cables_by_section(run).items(), start=12):
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4), sharex=True)
        for k in ks:
            a1.plot(t, 1e3 * run[f"dLbend{i}_{k}_m"], label=f"cable {k}")
            a2.plot(t, 1e3 * run[f"dL{i}_{k}_m"], label=f"cable {k}")
        a1.set_title(f"Section {i}: Delta L_bend, the paper's (Fig. {number})")
        a2.set_title(f"Section {i}: Delta L, rest-referenced")
        for a in (a1, a2):
            a.set_xlabel("t [s]")
            a.set_ylabel("length change [mm] (+ = shorter)")
            a.grid(True, alpha=0.3)
            a.legend()
        fig.tight_layout()
        written.append(out / f"fig{number:02d}_cables_section{i}.png")
        _save_figure(fig, written[-1], dpi=120)
        plt.close(fig)

    written.append(_time_plot(plt, out, "arc_lengths.png", t, [(run[f"s{i}_m"], f"s{i}") for i in sections],
                              "arc length [m]", "Arc lengths s = beta / kappa"))
    written += _statics_figures(plt, out, run, robot, instants)

    if robot is not None:
        sidecar, frames = robot
        cables = _cable_list(sidecar)
        fig = plt.figure(figsize=(7, 6))
        ax = fig.add_subplot(projection="3d")
        g = frames["g"]
        picks = np.unique(np.linspace(0, len(g) - 1, max(1, min(instants, len(g)))).round().astype(int))
        for c, k in enumerate(picks):
            draw_robot(ax, g[k], frames["seg_end"], cables, color=f"C{c % 10}", alpha=0.9,
                       label=f"t = {frames['t'][k]:.2f} s")
        _finish_robot_axes(ax, run, g)
        ax.set_title("Robot: backbone, disks and cables")
        ax.legend(fontsize=7, loc="upper left")
        fig.tight_layout()
        written.append(out / "robot_3d.png")
        _save_figure(fig, written[-1], dpi=120)
        plt.close(fig)
    return written


def _statics_figures(plt, out: Path, run: Dict[str, np.ndarray], robot, instants: int) -> List[Path]:
    """A statics run's figures (its CSV has tau{i}_{k}_N and xl_m yl_m zl_m): the tensions
    over time, and the loaded robot beside the kinematic one. robot: (sidecar, frames) or None."""
    taus: Dict[int, List[int]] = {}
    for name in run:
        m = _TENSION_COLUMN.match(name)
        if m:
            taus.setdefault(int(m.group(1)), []).append(int(m.group(2)))
    if not taus or "xl_m" not in run:
        return []
    t = run["t_s"]
    written = []
    fig, axes = plt.subplots(1, len(taus), figsize=(5.5 * len(taus), 4), sharex=True, squeeze=False)
    for a, (i, ks) in zip(axes[0], sorted(taus.items())):
        for k in ks:
            a.plot(t, run[f"tau{i}_{k}_N"], label=f"cable {k}")
        a.set_title(f"Section {i}: cable tensions (without load)")
        a.set_xlabel("t [s]")
        a.set_ylabel("tension [N] (>= 0 pulls)")
        a.grid(True, alpha=0.3)
        a.legend()
    fig.tight_layout()
    written.append(out / "tensions.png")
    _save_figure(fig, written[-1], dpi=120)
    plt.close(fig)

    kinematic = np.stack([run["x_m"], run["y_m"], run["z_m"]], axis=1)
    loaded = np.stack([run["xl_m"], run["yl_m"], run["zl_m"]], axis=1)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*kinematic.T, "k:", lw=1, label="tip, kinematic")
    ax.plot(*loaded.T, "C3", lw=1.5, label="tip, loaded")
    points = [kinematic, loaded]
    title = "Loaded tip beside the kinematic one"
    if robot is not None:
        sidecar, frames = robot
        cables = _cable_list(sidecar)
        g = frames["g"]
        picks = np.unique(np.linspace(0, len(g) - 1, max(1, min(instants, len(g)))).round().astype(int))
        rows = [int(np.argmin(np.abs(t - frames["t"][k]))) for k in picks]
        loaded_g = _loaded_frames(sidecar, run, taus, rows)
        for c, (k, row) in enumerate(zip(picks, rows)):
            draw_robot(ax, g[k], frames["seg_end"], cables, color="0.6", alpha=0.5,
                       label="kinematic" if c == 0 else None)
            points.append(g[k][:, 12:15])
            if loaded_g is not None:
                draw_robot(ax, loaded_g["g"][c], loaded_g["seg_end"], cables, color=f"C{c % 10}", alpha=0.9,
                           label=f"loaded, t = {t[row]:.2f} s")
                points.append(loaded_g["g"][c][:, 12:15])
        title = "The robot under its loads (colour) and as the kinematics put it (grey)" if loaded_g is not None \
            else "Loaded tip beside the kinematic robot (the loaded shapes need the extension)"
    _equal_3d(ax, np.concatenate(points))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    written.append(out / "loaded_robot.png")
    _save_figure(fig, written[-1], dpi=120)
    plt.close(fig)
    return written


def _loaded_frames(sidecar: dict, run: Dict[str, np.ndarray], taus: Dict[int, List[int]], rows: List[int]):
    """The frames (as read_frames gives them) of the loaded robot at the given rows of a
    statics run: its tensions and the sidecar's loads through Robot.statics. None without
    the compiled extension."""
    try:
        robot = robot_from_sidecar(sidecar)
    except (ImportError, AttributeError):  # no compiled extension (pyccr/__init__.py then has no Robot)
        return None
    names = [f"tau{i}_{k}_N" for i, ks in sorted(taus.items()) for k in ks]  # the model's cable order
    t = run["t_s"][rows]
    wrenches, gravity = loads_at(sidecar, t)
    Q = np.array([robot.statics([run[n][row] for n in names], wrench=wrenches[j], gravity=gravity[j]).q
                  for j, row in enumerate(rows)])
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "loaded_frames.json"
        robot.write_frames(str(path), Q, t)
        return read_frames(path)


def _robot_files(csv_path, sidecar_path, frames_file, what: str) -> Optional[Tuple[dict, dict]]:
    """The sidecar and frames file a robot drawing needs, or None (with a note on stderr)."""
    sidecar = read_sidecar(csv_path, sidecar_path)
    side = Path(sidecar_path) if sidecar_path else sidecar_path_of(csv_path)
    frames_file = Path(frames_file) if frames_file else frames_path(csv_path)
    frames = read_frames(frames_file)
    if sidecar is None or frames is None:
        missing = side if sidecar is None else frames_file
        print(f"pyccr.plot: no {missing} ({'the sidecar' if sidecar is None else 'ccr_sim --frames'}): "
              f"{what} skipped", file=sys.stderr)
        return None
    sections = len(frames["seg_end"])
    for k, (sec, _, _) in enumerate(_cable_list(sidecar), start=1):
        if sec > sections:
            raise CcrError(f"{side}: cables[{k}].section = {sec}: the frames file {frames_file} has {sections} "
                           "sections (the two files are not of the same robot)")
    return sidecar, frames


def _require_columns(run: Dict[str, np.ndarray], csv_path) -> None:
    """CcrError naming the CSV and the first column plot_run needs that it lacks: time, the
    desired and reached tip, its desired velocity, the error, and per section (kappa{i})
    its beta, theta and s, per cable (dL{i}_{k}) its dLbend."""
    need = ["t_s", "xd_m", "yd_m", "zd_m", "x_m", "y_m", "z_m", "vxd_mps", "vyd_mps", "vzd_mps", "ex_m", "ey_m", "ez_m"]
    for i in _sections(run):
        need += [f"beta{i}_rad", f"theta{i}_rad", f"s{i}_m"]
    for i, ks in _cables_by_section(run).items():
        need += [f"dLbend{i}_{k}_m" for k in ks]
    for name in need:
        if name not in run:
            raise CcrError(f"{csv_path}: no column '{name}' (pyccr.plot draws the CSV of a ccr run, docs/ccr_sim.md)")


def _finish_robot_axes(ax, run: Dict[str, np.ndarray], g: np.ndarray) -> None:
    """The desired path, equal axes around it and every frame, axis labels."""
    desired = np.stack([run["xd_m"], run["yd_m"], run["zd_m"]], axis=1)
    ax.plot(desired[:, 0], desired[:, 1], desired[:, 2], "k:", lw=1, label="desired path")
    _equal_3d(ax, np.concatenate([desired, g[:, :, 12:15].reshape(-1, 3)]))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")


def animate_run(csv_path, gif_path, sidecar_path=None, frames_file=None, fps: float = 10.0) -> Optional[Path]:
    """Writes a GIF (matplotlib + pillow) of the robot following the run: at every instant of
    the frames file its backbone, disks and cables, the desired path and the tip's path so
    far. Returns the GIF's path, or None without the sidecar or frames file."""
    plt = _pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter

    robot = _robot_files(csv_path, sidecar_path, frames_file, Path(gif_path).name)
    if robot is None:
        return None
    sidecar, frames = robot
    run = read_run(csv_path, sidecar_path)
    _require_columns(run, csv_path)
    cables = _cable_list(sidecar)
    g, seg_end, times = frames["g"], frames["seg_end"], frames["t"]
    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    _finish_robot_axes(ax, run, g)
    backbone, disks, paths = _robot_lines(g[0], seg_end, cables)
    bb_line, = ax.plot(*backbone.T, color="C0", lw=2.5)
    disk_lines = [ax.plot(*c.T, color="0.45", lw=0.7)[0] for c in disks]
    cable_lines = [ax.plot(*path.T, color=f"C{1 + (int(sec) - 1) % 9}", lw=0.8)[0]
                   for (sec, _, _), path in zip(cables, paths)]
    tip_line, = ax.plot([], [], [], color="C3", lw=1, label="tip")
    tip = g[:, -1, 12:15]
    ax.legend(fontsize=7, loc="upper left")

    def update(k):
        backbone, disks, paths = _robot_lines(g[k], seg_end, cables)
        bb_line.set_data_3d(*backbone.T)
        for line, c in zip(disk_lines, disks):
            line.set_data_3d(*c.T)
        for line, path in zip(cable_lines, paths):
            line.set_data_3d(*path.T)
        tip_line.set_data_3d(*tip[: k + 1].T)
        ax.set_title(f"Robot, disks and cables: t = {times[k]:.2f} s")
        return [bb_line, tip_line, *disk_lines, *cable_lines]

    gif_path = Path(gif_path)
    with tempfile.TemporaryDirectory() as scratch:  # PillowWriter writes to a path; then replaced as the PNGs
        frames_gif = Path(scratch) / "robot.gif"
        FuncAnimation(fig, update, frames=len(g)).save(frames_gif, writer=PillowWriter(fps=fps), dpi=80)
        _write_replacing(gif_path, frames_gif.read_bytes())
    plt.close(fig)
    return gif_path


# ---------------------------------------------------------------------------
# Writing a run made in Python


def _output_target(path: Path) -> Path:
    """The file an output replaces or creates: path itself, or the regular file a symbolic
    link names; CcrError for anything else (a FIFO, a device, a directory)."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return Path(path)
    if not stat.S_ISREG(mode):
        raise CcrError(f"cannot write '{path}': it is not a regular file; an output replaces only a "
                       "regular file or creates a new one")
    return Path(os.path.realpath(path))


def _same_output(a: Path, b: Path) -> bool:
    """True if two targets are one file: the same path with every link, '.' and '..'
    resolved, or the same existing file (a hard link)."""
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def _keep_mode(temp: Path, old: os.stat_result) -> None:
    """Gives the new file the replaced one's owner where allowed (root; else its group, if
    the process may), then its mode."""
    try:
        os.chown(temp, old.st_uid, old.st_gid)
    except OSError:
        try:
            os.chown(temp, -1, old.st_gid)
        except OSError:
            pass
    os.chmod(temp, stat.S_IMODE(old.st_mode))


def _write_together(files: Sequence[Tuple[Path, bytes]]) -> None:
    """Writes each (path, data) through a temporary file in its folder and commits them
    together: all replaced (or created) or none. Each target is a new file or a regular
    file (a symbolic link is followed to it), else CcrError; two targets may not be one
    file. Every target is checked again before the first rename; each replaced file keeps
    its mode (and owner where allowed) and stays as a hidden hard link until every rename
    succeeded, and is put back if one fails."""
    staged = []  # [path as given, target, temporary, backup or None, backup moved (not linked)]
    placed = 0
    try:
        for path, data in files:
            target = _output_target(path)
            for other in staged:
                if _same_output(target, other[1]):
                    raise CcrError(f"cannot write '{path}' and '{other[0]}': they are the same file; "
                                   "give each output its own")
            temp = target.with_name(".ccr-" + secrets.token_hex(4))
            staged.append([path, target, temp, None, False])
            with open(temp, "xb") as f:
                f.write(data)
        for entry in staged:  # again: something may have appeared at a name meanwhile
            path, target, temp, _, _ = entry
            try:
                old = os.lstat(target)
            except FileNotFoundError:
                continue
            if not stat.S_ISREG(old.st_mode):
                raise CcrError(f"cannot write '{path}': it is not a regular file; an output replaces only a "
                               "regular file or creates a new one")
            _keep_mode(temp, old)
            backup = target.with_name(".ccr-" + secrets.token_hex(4))
            try:
                os.link(target, backup)
            except OSError:  # no hard links here: the old file is moved aside instead
                os.replace(target, backup)
                entry[4] = True
            entry[3] = backup
        for _, target, temp, _, _ in staged:
            os.replace(temp, target)
            placed += 1
    except BaseException:
        for k, (_, target, temp, backup, moved) in enumerate(staged):
            if k < placed or (backup is not None and moved):
                if backup is not None:
                    os.replace(backup, target)
                elif k < placed:
                    target.unlink(missing_ok=True)
            elif backup is not None:
                backup.unlink(missing_ok=True)
            temp.unlink(missing_ok=True)
        raise
    for _, _, _, backup, _ in staged:
        if backup is not None:
            backup.unlink(missing_ok=True)


def _write_replacing(path: Path, data: bytes) -> None:
    """Writes data to path through a temporary file in its folder, renamed over it
    (_write_together of one file)."""
    _write_together([(path, data)])


def _save_figure(fig, path: Path, **options) -> None:
    """fig as PNG into path by _write_replacing: a figure that fails to render leaves the
    old file, and a FIFO, device or folder of that name is refused, not written into."""
    data = io.BytesIO()
    fig.savefig(data, format="png", **options)
    _write_replacing(path, data.getvalue())


def save_run(csv_path, run: Dict[str, np.ndarray], robot, frame_count: int = 60) -> Tuple[Path, Path, Path]:
    """Writes a run dict (from Solver.run or run_scenario) made with the pyccr.Robot robot as
    CSV (full precision), a JSON sidecar with the robot and the CSV's SHA-256 (the keys
    ccr_sim writes that plotting reads) and the frames file (:func:`frames_path`,
    robot.write_frames) at frame_count rows spread evenly over the run. Returns the three
    paths. The three files commit together (all replaced or none, :func:`_write_together`)
    and replace only regular files (CcrError otherwise). Needs the compiled extension."""
    pyccr = _pyccr()
    csv_path = Path(csv_path)
    names = list(run)
    table = np.column_stack([np.asarray(run[n], dtype=float) for n in names])
    fmt = ["%d" if n == "status" else "%.17g" for n in names]
    text = io.StringIO()
    np.savetxt(text, table, delimiter=",", header=",".join(names), comments="", fmt=fmt)
    csv_bytes = text.getvalue().encode("utf-8")
    numbers = robot.cable_numbers
    sidecar = {
        "format": "ccr_sim trajectory sidecar",
        "format_version": 1,
        "library": {"name": "ccr", "version": pyccr.__version__},
        "csv": csv_path.name,
        "csv_sha256": hashlib.sha256(csv_bytes).hexdigest(),
        "columns": names,
        "chart": robot.chart,
        "angles": robot.angles,
        "sections": robot.n,
        "lengths_m": robot.lengths.tolist(),
        "cables": [
            {"section": int(s), "index": int(k), "radius_m": float(r), "angle_rad": float(a)}
            for (s, r, a), k in zip(robot.cables, numbers)
        ],
        "disk_model": {
            "model": robot.cable_model,
            "disk_gaps": robot.disk_gaps,
            "disk_thickness_m": robot.disk_thickness,
            "shared_holes": robot.shared_holes,
        },
        "scenario": {
            "robot": {
                "base_position_m": robot.base_position.tolist(),
                "base_rotation": robot.base_rotation.tolist(),
                "tool_offset_m": robot.tool_offset.tolist(),
                "tool_rotation": robot.tool_rotation.tolist(),
            }
        },
    }
    json_path = sidecar_path_of(csv_path)
    rows = len(run["t_s"])
    picks = np.unique(np.linspace(0, rows - 1, min(rows, frame_count)).round().astype(int))
    frames = frames_path(csv_path)
    with tempfile.TemporaryDirectory() as scratch:  # write_frames writes to a path; then committed with the others
        staged = Path(scratch) / "frames.json"
        robot.write_frames(str(staged), configurations(run, robot)[picks], np.asarray(run["t_s"])[picks])
        _write_together([(csv_path, csv_bytes), (json_path, (json.dumps(sidecar, indent=1) + "\n").encode("utf-8")),
                         (frames, staged.read_bytes())])
    return csv_path, json_path, frames


# ---------------------------------------------------------------------------
# Workspaces (Robot.workspace, python -m pyccr.workspace)

# The per-sample values a workspace may carry, with their colour-bar labels.
_WORKSPACE_VALUES = {
    "sigma_min": "smallest singular value of J_x [m/rad]",
    "manipulability": "manipulability sqrt(det(J J^T)) [m^3/rad^3]",
    "travel": "largest cable travel |Delta L| [m]",
}


def read_workspace(source) -> Dict[str, np.ndarray]:
    """The arrays of a workspace: a dict from Robot.workspace (returned as it is) or the
    ``workspace.npz`` that ``python -m pyccr.workspace`` writes (points (K, 3) [m], status,
    and sigma_min, manipulability, travel when computed). Needs no compiled extension."""
    if isinstance(source, dict):
        return source
    with np.load(Path(source)) as data:
        return {key: data[key] for key in data.files}


def workspace_slice(points: np.ndarray, plane: str, at: float, thickness: float) -> np.ndarray:
    """Indices of the points within thickness / 2 of a plane: "xz" (y = at) or "xy" (z = at) [m]."""
    axis = {"xz": 1, "xy": 2}.get(plane)
    if axis is None:
        raise ValueError(f"plane = {plane!r}: must be 'xz' or 'xy'")
    if not thickness > 0:
        raise ValueError(f"thickness = {thickness}: must be > 0 m")
    return np.flatnonzero(np.abs(points[:, axis] - at) <= thickness / 2)


def _valid(ws: Dict[str, np.ndarray]) -> np.ndarray:
    points = np.asarray(ws["points"], dtype=float)
    ok = np.all(np.isfinite(points), axis=1)
    if "status" in ws:
        ok &= np.asarray(ws["status"]) != 4  # invalid_input
    return ok


def plot_workspace(source, out_dir, *, heights: Optional[Sequence[float]] = None, y: float = 0.0,
                   thickness: Optional[float] = None, prefix: str = "workspace",
                   max_points_3d: int = 20000) -> List[Path]:
    """Figures of a workspace (read_workspace's source) into out_dir: the x-z slice at y
    (``{prefix}_xz.png``), x-y slices at the given heights z [m] (``{prefix}_xy.png``; default:
    three between the lowest and highest tip) and a 3D view of a subsample
    (``{prefix}_3d.png``), the slices coloured by each per-sample value present
    (``{prefix}_xz_sigma_min.png``, ...). thickness: of each slice [m] (default: 2 % of the
    workspace's extent). Returns the paths written."""
    plt = _pyplot()
    ws = read_workspace(source)
    ok = _valid(ws)
    points = np.asarray(ws["points"], dtype=float)[ok]
    if len(points) == 0:
        raise ValueError("the workspace has no valid tip points")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lo, hi = points.min(axis=0), points.max(axis=0)
    extent = float(np.max(hi - lo)) or 1.0
    thickness = 0.02 * extent if thickness is None else thickness
    heights = list(np.linspace(lo[2], hi[2], 5)[1:4]) if heights is None else list(heights)
    values = {key: np.asarray(ws[key], dtype=float)[ok] for key in _WORKSPACE_VALUES if key in ws}
    written: List[Path] = []

    def slices(key: Optional[str]):
        suffix = f"_{key}" if key else ""
        fig, ax = plt.subplots(figsize=(6, 5))
        idx = workspace_slice(points, "xz", y, thickness)
        colour = values[key][idx] if key else "C0"
        art = ax.scatter(points[idx, 0], points[idx, 2], c=colour, s=1, linewidths=0)
        if key:
            fig.colorbar(art, ax=ax, label=_WORKSPACE_VALUES[key])
        ax.set(xlabel="x [m]", ylabel="z [m]", aspect="equal",
               title=f"x-z slice |y - {y:g}| <= {thickness / 2:.3g} m ({len(idx):,} tips)")
        path = out / f"{prefix}_xz{suffix}.png"
        _save_figure(fig, path, dpi=120, bbox_inches="tight")
        plt.close(fig)
        written.append(path)
        fig, axes = plt.subplots(1, len(heights), figsize=(4.5 * len(heights), 4.2), squeeze=False)
        for ax, z in zip(axes[0], heights):
            idx = workspace_slice(points, "xy", z, thickness)
            colour = values[key][idx] if key else "C0"
            art = ax.scatter(points[idx, 0], points[idx, 1], c=colour, s=1, linewidths=0)
            ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", title=f"z = {z:.3g} m ({len(idx):,} tips)")
            if key and len(idx):
                fig.colorbar(art, ax=ax, label=_WORKSPACE_VALUES[key] if ax is axes[0][-1] else None)
        path = out / f"{prefix}_xy{suffix}.png"
        _save_figure(fig, path, dpi=120, bbox_inches="tight")
        plt.close(fig)
        written.append(path)

    slices(None)
    for key in values:
        slices(key)
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    step = max(1, len(points) // max_points_3d)
    sub = points[::step]
    ax.scatter(sub[:, 0], sub[:, 1], sub[:, 2], s=1, alpha=0.3, linewidths=0)
    _equal_3d(ax, sub)
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title=f"reachable tips ({len(sub):,} of {len(points):,})")
    path = out / f"{prefix}_3d.png"
    _save_figure(fig, path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    written.append(path)
    return written


def _instant_count(text: str) -> int:
    """--instants: an integer >= 1 (more than the frames file holds draws each of them)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {value}")
    return value


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line (module doc). Exit codes: 0 ok; 1 a file that cannot be read or
    drawn (one line naming that file, and the line, column or key) or a figure that cannot
    be written (naming --out), or --animate without the sidecar or frames file; 2 a bad
    command line (argparse's usage and message)."""
    parser = argparse.ArgumentParser(prog="python -m pyccr.plot", description="Figures of a ccr run (Figs. 6-14).")
    parser.add_argument("csv", type=Path, help="the run's CSV (ccr_sim output)")
    parser.add_argument("--out", type=Path, default=Path("figures"), help="folder for the PNGs (default: figures)")
    parser.add_argument("--sidecar", type=Path, default=None, help="JSON sidecar (default: the CSV's stem + .json)")
    parser.add_argument("--frames", type=Path, default=None,
                        help="frames file (ccr_sim --frames; default: the CSV's stem + _frames.json)")
    parser.add_argument("--instants", type=_instant_count, default=5,
                        help="robot poses drawn in robot_3d.png, at most the frames file's instants (default 5)")
    parser.add_argument("--animate", action="store_true",
                        help="also write robot.gif: the robot following the run (needs pillow)")
    args = parser.parse_args(argv)
    if not args.csv.is_file():
        print(f"pyccr.plot: {args.csv}: no such file", file=sys.stderr)
        return 1
    try:
        written = plot_run(args.csv, args.out, args.sidecar, args.instants, args.frames)
        gif = animate_run(args.csv, args.out / "robot.gif", args.sidecar, args.frames) if args.animate else None
    except CcrError as e:  # its message names the file (CSV, sidecar or frames file) and what is wrong in it
        print(f"pyccr.plot: {e}", file=sys.stderr)
        return 1
    except OSError as e:  # the output folder or a file in it
        print(f"pyccr.plot: --out {args.out}: {e}", file=sys.stderr)
        return 1
    for path in written + ([gif] if gif else []):
        print(path)
    return 1 if args.animate and gif is None else 0


if __name__ == "__main__":
    sys.exit(main())
