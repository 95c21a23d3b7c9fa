"""The design problem as data: a design space (what may vary), targets (what the robot
must do) and the cost model, read from a design file's ``[design]`` and ``[targets]``
tables (TOML, read with tomllib) or built in Python; every rule checked once, naming the
field that breaks it (docs/design.md).

Frames and units: SI (m, rad; ``*_deg`` keys in degrees); the robot's base at the world
origin with its first section leaving along +z; points and directions in the world frame.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.9 and 3.10
    import tomli as tomllib

#: The section kinds a design may use: the fixed-length charts (a real backbone does not stretch).
CHARTS = ("exponential", "inextensible")


class DesignError(ValueError):
    """A design file or design problem that breaks a rule; the message names the field."""


Range = Tuple[float, float]


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DesignError(f"{name}: expected a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise DesignError(f"{name}: must be finite, got {value!r}")
    return x


def _range(value: Any, name: str, *, positive: bool = False, minimum: Optional[float] = None) -> Range:
    """[min, max] (or one number: a fixed value) with min <= max, both finite."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value, value]
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise DesignError(f"{name}: expected [min, max] or one number, got {value!r}")
    lo, hi = _number(value[0], f"{name}[0]"), _number(value[1], f"{name}[1]")
    if lo > hi:
        raise DesignError(f"{name}: min {lo!r} > max {hi!r}")
    if positive and not lo > 0.0:
        raise DesignError(f"{name}: must be > 0, got min {lo!r}")
    if minimum is not None and lo < minimum:
        raise DesignError(f"{name}: must be >= {minimum!r}, got min {lo!r}")
    return (lo, hi)


def _int_range(value: Any, name: str, lo_bound: int, hi_bound: int) -> Tuple[int, int]:
    lo, hi = _range(value, name)
    if lo != int(lo) or hi != int(hi):
        raise DesignError(f"{name}: expected integers, got {value!r}")
    if lo < lo_bound or hi > hi_bound:
        raise DesignError(f"{name}: must lie in {lo_bound}..{hi_bound}, got {value!r}")
    return (int(lo), int(hi))


def _points(value: Any, name: str) -> np.ndarray:
    if not isinstance(value, (list, tuple, np.ndarray)) or len(value) == 0:
        raise DesignError(f"{name}: expected a non-empty array of [x, y, z], got {value!r}")
    rows = []
    for i, p in enumerate(value):
        if not isinstance(p, (list, tuple, np.ndarray)) or len(p) != 3:
            raise DesignError(f"{name}[{i}]: expected [x, y, z], got {p!r}")
        rows.append([_number(c, f"{name}[{i}]") for c in p])
    return np.array(rows, dtype=float)


def _cloud_file(path: Path, name: str) -> np.ndarray:
    """The points of a CSV file: rows x, y, z [m] (commas; one header line of names allowed)."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise DesignError(f"{name}: cannot read {path}: {getattr(e, 'strerror', None) or e}") from None
    rows = []
    for number, line in enumerate(lines, start=1):
        fields = [f.strip() for f in line.split(",")]
        if not line.strip():
            continue
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if number == 1 and not rows:
                continue  # a header
            raise DesignError(f"{name}: {path}: line {number}: expected three numbers x, y, z [m], got {line!r}") from None
        if len(values) != 3:
            raise DesignError(f"{name}: {path}: line {number}: expected three numbers x, y, z [m], got {line!r}")
        rows.append(values)
    if not rows:
        raise DesignError(f"{name}: {path}: no points")
    return _points(rows, f"{name} ({path})")


def _keys(table: Mapping[str, Any], name: str, allowed: Sequence[str]) -> None:
    if not isinstance(table, Mapping):
        raise DesignError(f"{name}: expected a table, got {table!r}")
    for key in table:
        if key not in allowed:
            raise DesignError(f"{name}.{key}: unknown key (allowed: {', '.join(allowed)})")


@dataclass(frozen=True)
class DesignSpace:
    """What may vary between candidate designs; a range [min, max] with min == max is fixed.

    sections: the numbers of sections to choose from; length: each section's arc length
    [m]; hole_radius: the pitch radius of every cable hole [m] (constant disks: all 3 n holes
    on one circle); disk_gaps: gaps between disks per section (discrete cable model);
    beta_max: every section's bending limit [rad]; spacer: a rigid spacer after every
    section but the last [m] (0: none). cost_per_motor and cost_per_meter weigh the cost
    (one motor per cable, three cables per section; the length of sections and spacers).
    """

    sections: Tuple[int, ...] = (2, 3)
    length: Range = (0.04, 0.12)
    hole_radius: Range = (0.002, 0.004)
    disk_gaps: Tuple[int, int] = (10, 10)
    beta_max: Range = (math.radians(90.0), math.radians(90.0))
    spacer: Range = (0.0, 0.0)
    chart: str = "exponential"
    cost_per_motor: float = 1.0
    cost_per_meter: float = 10.0

    def __post_init__(self) -> None:
        if len(self.sections) == 0:
            raise DesignError("design.sections: empty: give at least one number of sections")
        for i, n in enumerate(self.sections):
            if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= 8:
                raise DesignError(f"design.sections[{i}]: must be an integer in 1..8, got {n!r}")
        if len(set(self.sections)) != len(self.sections):
            raise DesignError(f"design.sections: repeated values in {list(self.sections)}")
        object.__setattr__(self, "sections", tuple(int(n) for n in self.sections))
        object.__setattr__(self, "length", _range(self.length, "design.length", positive=True))
        object.__setattr__(self, "hole_radius", _range(self.hole_radius, "design.hole_radius", positive=True))
        object.__setattr__(self, "disk_gaps", _int_range(self.disk_gaps, "design.disk_gaps", 1, 1000))
        object.__setattr__(self, "beta_max", _range(self.beta_max, "design.beta_max", positive=True))
        object.__setattr__(self, "spacer", _range(self.spacer, "design.spacer", minimum=0.0))
        if self.chart not in CHARTS:
            raise DesignError(f"design.chart: must be one of {', '.join(CHARTS)}, got {self.chart!r}")
        for key in ("cost_per_motor", "cost_per_meter"):
            if _number(getattr(self, key), f"design.cost.{key[5:]}") < 0.0:
                raise DesignError(f"design.cost.{key[5:]}: must be >= 0, got {getattr(self, key)!r}")
        # r kappa < 1: the tightest bend a section of the shortest length may take.
        kappa_max = self.beta_max[1] / self.length[0]
        if self.hole_radius[1] * kappa_max >= 1.0:
            raise DesignError(f"design.hole_radius: a hole of {self.hole_radius[1]!r} m crosses the bending axis of a "
                              f"section of {self.length[0]!r} m bent by {self.beta_max[1]!r} rad (r kappa must stay < 1)")

    @property
    def max_reach(self) -> float:
        """The longest robot of the space [m]: no target farther from the base can be reached."""
        n = max(self.sections)
        return n * self.length[1] + (n - 1) * self.spacer[1]


#: The most points a region may hold: each costs one IK per seed per design.
MAX_REGION_POINTS = 10000


@dataclass(frozen=True)
class Region:
    """A region of the task, as target points without an approach direction: a box
    [lo, hi] [m] (world frame) sampled at the centres of a grid of about `count` equal
    cells (as many cells along each axis as its share of the box's extent; a flat box, lo
    = hi along an axis, gives one layer), or a point cloud (N, 3) [m]. The fraction of its
    points a design reaches estimates the fraction of the region it reaches."""

    box: Optional[Tuple[Tuple[float, float, float], Tuple[float, float, float]]] = None
    count: int = 64
    cloud: Optional[np.ndarray] = None

    def __post_init__(self) -> None:
        if (self.box is None) == (self.cloud is None):
            raise DesignError("targets.region: give a box or a cloud (one of them)")
        if self.cloud is not None:
            cloud = _points(self.cloud, "targets.region.cloud")
            if len(cloud) > MAX_REGION_POINTS:
                raise DesignError(f"targets.region.cloud: {len(cloud)} points, at most {MAX_REGION_POINTS}")
            object.__setattr__(self, "cloud", cloud)
            object.__setattr__(self, "points", cloud)
            return
        if not isinstance(self.box, (list, tuple, np.ndarray)) or len(self.box) != 2:
            raise DesignError(f"targets.region.box: expected [[x, y, z] (lo), [x, y, z] (hi)], got {self.box!r}")
        lo, hi = _points(self.box, "targets.region.box")
        for a, axis in enumerate("xyz"):
            if lo[a] > hi[a]:
                raise DesignError(f"targets.region.box: lo {axis} {float(lo[a])!r} > hi {axis} {float(hi[a])!r}")
        object.__setattr__(self, "box", (tuple(lo), tuple(hi)))
        if isinstance(self.count, bool) or not isinstance(self.count, (int, np.integer)) or \
                not 1 <= self.count <= MAX_REGION_POINTS:
            raise DesignError(f"targets.region.points: must be an integer in 1..{MAX_REGION_POINTS}, got {self.count!r}")
        extent = hi - lo
        spread = extent > 0.0
        cells = np.ones(3, dtype=int)
        if spread.any():
            # Cells of edge h with prod(extent / h) = count along the spread axes.
            h = (float(np.prod(extent[spread])) / self.count) ** (1.0 / int(spread.sum()))
            cells[spread] = np.maximum(1, np.rint(extent[spread] / h)).astype(int)
        if int(np.prod(cells)) > MAX_REGION_POINTS:
            raise DesignError(f"targets.region.points: the grid has {int(np.prod(cells))} cells, at most {MAX_REGION_POINTS}")
        axes = [lo[a] + (np.arange(cells[a]) + 0.5) / cells[a] * extent[a] for a in range(3)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        object.__setattr__(self, "points", grid)


@dataclass(frozen=True)
class Targets:
    """What the robot must do.

    points (K, 3) [m] with a position tolerance [m]; optionally directions (K, 3): the
    tool's z axis (the approach direction) at each point, within angle_tolerance [rad];
    a region (a box or a point cloud: more points, without directions; points or a region
    or both); an entry port [m] the backbone must pass within port_tolerance [m] of (a
    trocar); a floor on sigma_min of the tip position Jacobian [m/rad]; a ceiling on every
    cable's travel |Delta L| [m]; the IK seeds per point; volume_samples > 0 asks each
    evaluation for the design's workspace volume (Robot.workspace with that many samples
    and voxels of volume_voxel [m]).

    task_points (K + R, 3): the points then the region's; task_directions: None without
    directions, else (K + R, 3) with nan rows where a point has none (the region's).
    """

    points: Optional[np.ndarray] = None
    tolerance: float = 1e-3
    directions: Optional[np.ndarray] = None
    angle_tolerance: float = math.radians(10.0)
    port: Optional[np.ndarray] = None
    port_tolerance: float = 2e-3
    sigma_min_floor: float = 0.0
    cable_travel: float = math.inf
    seeds: int = 4
    region: Optional[Region] = None
    volume_samples: int = 0
    volume_voxel: float = 4e-3

    def __post_init__(self) -> None:
        if self.points is None and self.region is None:
            raise DesignError("targets.points: missing (at least one [x, y, z], or a targets.region)")
        if self.region is not None and not isinstance(self.region, Region):
            raise DesignError(f"targets.region: expected a Region, got {self.region!r}")
        points = _points(self.points, "targets.points") if self.points is not None else np.zeros((0, 3))
        object.__setattr__(self, "points", points)
        if _number(self.tolerance, "targets.tolerance") <= 0.0:
            raise DesignError(f"targets.tolerance: must be > 0, got {self.tolerance!r}")
        if self.directions is not None:
            d = _points(self.directions, "targets.directions")
            if len(d) != len(points):
                raise DesignError(f"targets.directions: one per point ({len(points)}), got {len(d)}")
            norms = np.linalg.norm(d, axis=1)
            for i, r in enumerate(norms):
                if abs(r - 1.0) > 1e-3:
                    raise DesignError(f"targets.directions[{i}]: must be a unit vector (norm 1 within 1e-3), norm {r:.6g}")
            object.__setattr__(self, "directions", d / norms[:, None])
        a = _number(self.angle_tolerance, "targets.angle_tolerance")
        if not 0.0 < a <= math.pi:
            raise DesignError(f"targets.angle_tolerance: must be in (0, pi] rad, got {a!r}")
        if self.port is not None:
            port = _points([self.port], "targets.port")[0]
            object.__setattr__(self, "port", port)
            if _number(self.port_tolerance, "targets.port_tolerance") <= 0.0:
                raise DesignError(f"targets.port_tolerance: must be > 0, got {self.port_tolerance!r}")
        if _number(self.sigma_min_floor, "targets.sigma_min") < 0.0:
            raise DesignError(f"targets.sigma_min: must be >= 0, got {self.sigma_min_floor!r}")
        if isinstance(self.cable_travel, bool) or not isinstance(self.cable_travel, (int, float)) or \
                math.isnan(self.cable_travel) or not self.cable_travel > 0.0:
            raise DesignError(f"targets.cable_travel: must be > 0 (or inf), got {self.cable_travel!r}")
        if isinstance(self.seeds, bool) or not isinstance(self.seeds, int) or not 1 <= self.seeds <= 100:
            raise DesignError(f"targets.seeds: must be an integer in 1..100, got {self.seeds!r}")
        if isinstance(self.volume_samples, bool) or not isinstance(self.volume_samples, int) or \
                not 0 <= self.volume_samples <= 10**8:
            raise DesignError(f"targets.volume.samples: must be an integer in 0..10^8, got {self.volume_samples!r}")
        if not _number(self.volume_voxel, "targets.volume.voxel") > 0.0:
            raise DesignError(f"targets.volume.voxel: must be > 0 [m], got {self.volume_voxel!r}")
        region = self.region.points if self.region is not None else np.zeros((0, 3))
        object.__setattr__(self, "task_points", np.vstack([points, region]))
        directions = None
        if self.directions is not None:
            directions = np.vstack([self.directions, np.full((len(region), 3), math.nan)])
        object.__setattr__(self, "task_directions", directions)

    def direction(self, k: int) -> Optional[np.ndarray]:
        """The approach direction of task point k (a unit vector), or None."""
        if self.task_directions is None or not np.isfinite(self.task_directions[k]).all():
            return None
        return self.task_directions[k]


@dataclass(frozen=True)
class Problem:
    """A design space and its targets, checked together: every target within reach of
    the space's longest robot (a point farther than that from the base cannot be reached)."""

    space: DesignSpace
    targets: Targets
    name: str = "design"

    def __post_init__(self) -> None:
        reach = self.space.max_reach
        k = len(self.targets.points)
        for i, p in enumerate(self.targets.task_points):
            r = float(np.linalg.norm(p))
            if r > reach:
                where = f"targets.points[{i}]" if i < k else f"targets.region point {i - k} {[float(x) for x in p]}"
                raise DesignError(f"{where}: {r:.6g} m from the base, beyond the reach of every design "
                                  f"(at most {reach:.6g} m: design.sections, design.length, design.spacer)")
        if self.targets.port is not None and float(np.linalg.norm(self.targets.port)) > reach:
            raise DesignError(f"targets.port: {float(np.linalg.norm(self.targets.port)):.6g} m from the base, beyond "
                              f"the reach of every design (at most {reach:.6g} m)")


_DESIGN_KEYS = ("sections", "chart", "length", "hole_radius", "disk_gaps", "beta_max", "beta_max_deg", "spacer", "cost")
_TARGET_KEYS = ("points", "tolerance", "directions", "angle_tolerance", "angle_tolerance_deg", "port",
                "port_tolerance", "sigma_min", "cable_travel", "seeds", "region", "volume")
_SEARCH_KEYS = ("designs", "population", "seed")


@dataclass(frozen=True)
class SearchSettings:
    """The search's size and seed: designs evaluated in all, per generation (population)."""

    designs: int = 1000
    population: int = 50
    seed: int = 0

    def __post_init__(self) -> None:
        for key, lo in (("designs", 1), ("population", 2), ("seed", 0)):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise DesignError(f"search.{key}: must be an integer >= {lo}, got {v!r}")


def _degrees(table: Mapping[str, Any], key: str, name: str):
    """table[key] [rad] or table[key + '_deg'] [deg] (not both), or None."""
    if key in table and key + "_deg" in table:
        raise DesignError(f"{name}.{key}: give {key} or {key}_deg, not both")
    if key + "_deg" in table:
        value = table[key + "_deg"]
        if isinstance(value, (list, tuple)):
            return [math.radians(_number(v, f"{name}.{key}_deg[{i}]")) for i, v in enumerate(value)]
        return math.radians(_number(value, f"{name}.{key}_deg"))
    return table.get(key)


def _region(table: Any, base: Path) -> Region:
    """targets.region: {box = [lo, hi], points = N} or {cloud = [[x, y, z], ...] or "file.csv"}
    (a file relative to base, the design file's folder)."""
    _keys(table, "targets.region", ("box", "points", "cloud"))
    if "cloud" in table:
        if "box" in table or "points" in table:
            raise DesignError("targets.region: give box (and points) or cloud, not both")
        cloud = table["cloud"]
        if isinstance(cloud, str):
            cloud = _cloud_file(base / cloud, "targets.region.cloud")
        return Region(cloud=cloud)
    if "box" not in table:
        raise DesignError("targets.region: give box = [[x, y, z], [x, y, z]] (and points = N) or cloud")
    return Region(box=table["box"], count=table.get("points", Region.count))


def problem_from_dict(data: Mapping[str, Any], base: Union[str, Path] = ".") -> Tuple[Problem, SearchSettings]:
    """The problem and search settings of a design file's tables (a tomllib dict); files it
    names (a region's cloud) relative to base."""
    _keys(data, "design file", ("name", "description", "design", "targets", "search"))
    if "design" not in data:
        raise DesignError("design: missing table [design]")
    if "targets" not in data:
        raise DesignError("targets: missing table [targets]")
    d, t, s = data["design"], data["targets"], data.get("search", {})
    _keys(d, "design", _DESIGN_KEYS)
    _keys(t, "targets", _TARGET_KEYS)
    _keys(s, "search", _SEARCH_KEYS)
    cost = d.get("cost", {})
    _keys(cost, "design.cost", ("per_motor", "per_meter"))
    space_args: Dict[str, Any] = {k: d[k] for k in ("length", "hole_radius", "disk_gaps", "spacer", "chart") if k in d}
    if "sections" in d:
        sections = d["sections"]
        space_args["sections"] = tuple(sections) if isinstance(sections, list) else (sections,)
    beta = _degrees(d, "beta_max", "design")
    if beta is not None:
        space_args["beta_max"] = beta
    if "per_motor" in cost:
        space_args["cost_per_motor"] = cost["per_motor"]
    if "per_meter" in cost:
        space_args["cost_per_meter"] = cost["per_meter"]
    space = DesignSpace(**space_args)
    target_args: Dict[str, Any] = {k: t[k] for k in ("points", "tolerance", "directions", "port", "port_tolerance",
                                                    "cable_travel", "seeds") if k in t}
    if "region" in t:
        target_args["region"] = _region(t["region"], Path(base))
    if "volume" in t:
        volume = t["volume"]
        _keys(volume, "targets.volume", ("samples", "voxel"))
        if "samples" not in volume:
            raise DesignError("targets.volume.samples: missing (the workspace samples per design)")
        target_args["volume_samples"] = volume["samples"]
        if "voxel" in volume:
            target_args["volume_voxel"] = volume["voxel"]
    angle = _degrees(t, "angle_tolerance", "targets")
    if angle is not None:
        target_args["angle_tolerance"] = angle
    if "sigma_min" in t:
        target_args["sigma_min_floor"] = t["sigma_min"]
    name = data.get("name", "design")
    if not isinstance(name, str) or not name or not all(c.isalnum() or c in "_-" for c in name):
        raise DesignError(f"name: must be a non-empty word of letters, digits, _ and -, got {name!r}")
    return Problem(space, Targets(**target_args), name), SearchSettings(**s)


def load_design(source: Union[str, Path, Mapping[str, Any]]) -> Tuple[Problem, SearchSettings]:
    """The problem and search settings of a design file (a path) or of its tables (a dict).
    Raises DesignError naming the file and the field."""
    if isinstance(source, Mapping):
        return problem_from_dict(source)
    path = Path(source)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise DesignError(f"{path}: cannot read: {e.strerror or e}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise DesignError(f"{path}: not TOML: {e}") from None
    try:
        return problem_from_dict(data, path.parent)
    except DesignError as e:
        raise DesignError(f"{path}: {e}") from None
