"""Type stub of the compiled module pyccr._pyccr (the bindings of ccr)."""

import enum
import os
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str
# False when pyccr was built without toml++ (e.g. from PyPI packages alone): then the
# scenario functions below raise CcrError saying so, and Scenario cannot be made.
HAS_SCENARIOS: bool

F64 = NDArray[np.float64]
PathLike = Union["Path", Callable[[float], Tuple[ArrayLike, ArrayLike]]]

class CcrError(ValueError):
    """Every error of pyccr: the C++ message names the field or argument and the rule."""

class Status(enum.IntEnum):
    ok = 0
    limit_active = 1
    near_singular = 2
    unreachable = 3
    invalid_input = 4
    cap_reached = 5

class Chart(enum.Enum):
    paper = 0
    inextensible = 1
    exponential = 2
    exponential_extensible = 3
    planar = 4
    planar_extensible = 5
    prismatic = 6

class AngleConvention(enum.Enum):
    absolute = 0
    relative = 1

class CableModel(enum.Enum):
    continuous = 0
    discrete = 1

class Task(enum.Enum):
    position = 0
    direction = 1
    pose = 2

class DampingMode(enum.Enum):
    constant = 0
    adaptive = 1

class Cable(NamedTuple):
    section: int  # numbered from 1
    radius: float  # [m]
    angle: float  # [rad], torsion-free disk frame

class _Convention:
    # Every result object carries the chart and angle convention its numbers are written in.
    @property
    def chart(self) -> str: ...
    @property
    def angles(self) -> str: ...  # "absolute" or "relative"

class ForwardResult(_Convention):
    @property
    def tip_position(self) -> F64: ...  # (3,) [m], world
    @property
    def tip_rotation(self) -> F64: ...  # (3, 3), torsion-free (also with relative angles)
    @property
    def section_rotations(self) -> F64: ...  # (n, 3, 3), torsion-free end-disk frames (paper's: paper_frames)
    @property
    def section_positions(self) -> F64: ...  # (n, 3) [m]
    @property
    def arc_lengths(self) -> F64: ...  # (n,) [m]
    @property
    def status(self) -> Status: ...

class TipJacobians(_Convention):
    @property
    def J_x_q(self) -> F64: ...  # (3, m)
    @property
    def J_w_q(self) -> F64: ...  # (3, m)
    @property
    def status(self) -> Status: ...

class Disks(_Convention):
    @property
    def rotations(self) -> F64: ...  # (D, 3, 3), D = 1 + n disk_gaps, torsion-free
    @property
    def positions(self) -> F64: ...  # (D, 3) [m]
    @property
    def frames(self) -> F64: ...  # (D, 4, 4)
    @property
    def holes(self) -> Tuple[F64, ...]: ...  # per cable (1 + section disk_gaps, F, 3) [m], F = 2 if t > 0 else 1
    @property
    def disk_gaps(self) -> int: ...
    @property
    def disk_thickness(self) -> float: ...
    @property
    def status(self) -> Status: ...

class CableLengths(_Convention):
    @property
    def length(self) -> F64: ...  # (k,) [m]
    @property
    def delta(self) -> F64: ...  # (k,) [m], rest-referenced
    @property
    def delta_bend(self) -> F64: ...  # (k,) [m], the paper's
    @property
    def status(self) -> Status: ...
    def keys(self) -> List[str]: ...  # deprecated mapping access: result["delta"]

class CableConfiguration(_Convention):
    @property
    def q(self) -> F64: ...  # (m,)
    @property
    def arc_lengths(self) -> F64: ...  # (n,) [m]
    @property
    def status(self) -> Status: ...

# Defined in pyccr._results (a dict subclass the extension returns from runs).
class RunResult(Dict[str, NDArray[Any]]):
    q: F64  # (rows, m)
    qdot: F64  # (rows, m)
    chart: str
    angles: str
    @property
    def t(self) -> F64: ...

class Robot:
    def __init__(
        self,
        lengths: ArrayLike,
        chart: Union[str, Chart] = "paper",
        angles: Union[str, AngleConvention] = "absolute",
        cables: Optional[ArrayLike] = None,
        cable_model: Union[str, CableModel] = "continuous",
        disk_gaps: int = 10,
        disk_thickness: float = 0.0,
        shared_holes: bool = False,
        base_rotation: Optional[ArrayLike] = None,
        base_position: Optional[ArrayLike] = None,
        tool_rotation: Optional[ArrayLike] = None,
        tool_offset: Optional[ArrayLike] = None,
        limits: Optional[Dict[str, ArrayLike]] = None,
        cable_travel: float = ...,
        dynamic: bool = False,
        section_charts: Optional[Sequence[Union[str, Chart]]] = None,
        plane_angles: Optional[ArrayLike] = None,
        spacers: Optional[Sequence[Tuple[int, float]]] = None,
        spool_radius: Optional[Union[float, ArrayLike]] = None,
        mechanics: Optional[Dict[str, Any]] = None,
    ) -> None: ...
    @property
    def mechanics(self) -> Optional[Dict[str, Any]]: ...  # the statics' mechanics (docs/statics.md), or None
    # statics (order 0)
    def statics(self, tau: ArrayLike, *, wrench: Optional[ArrayLike] = None, gravity: Optional[ArrayLike] = None,
                x0: Optional[ArrayLike] = None) -> StaticsResult: ...
    def tensions(self, q: ArrayLike, *, wrench: Optional[ArrayLike] = None,
                 gravity: Optional[ArrayLike] = None) -> TensionResult: ...
    def statics_batch(self, tau: ArrayLike, *, wrenches: Optional[ArrayLike] = None,
                      gravity: Optional[ArrayLike] = None, warm_start: bool = True) -> StaticsBatchResult: ...
    def tensions_batch(self, q: ArrayLike, *, wrenches: Optional[ArrayLike] = None,
                       gravity: Optional[ArrayLike] = None) -> TensionBatchResult: ...
    @property
    def spool_radius(self) -> Optional[F64]: ...  # (k,) [m], or None
    @property
    def section_charts(self) -> Tuple[str, ...]: ...
    @property
    def section_dofs(self) -> Tuple[int, ...]: ...
    def columns(self, task: Union[str, Task] = ...) -> List[str]: ...  # names of its runs' columns, in order
    @property
    def plane_angles(self) -> NDArray[np.float64]: ...
    @property
    def spacers(self) -> List[Tuple[int, float]]: ...
    @property
    def n(self) -> int: ...
    @property
    def dof(self) -> int: ...
    @property
    def dof_per_section(self) -> int: ...
    @property
    def chart(self) -> str: ...
    @property
    def angles(self) -> str: ...
    @property
    def lengths(self) -> F64: ...  # (n,) [m]
    @property
    def cables(self) -> List[Cable]: ...  # (section: int, radius [m], angle [rad]) per cable
    @property
    def cable_count(self) -> int: ...
    @property
    def cable_numbers(self) -> List[int]: ...
    @property
    def cable_rest_lengths(self) -> F64: ...  # (k,) [m]
    @property
    def cable_model(self) -> str: ...
    @property
    def disk_gaps(self) -> int: ...
    @property
    def disk_thickness(self) -> float: ...
    @property
    def shared_holes(self) -> bool: ...
    @property
    def base_rotation(self) -> F64: ...
    @property
    def base_position(self) -> F64: ...
    @property
    def tool_rotation(self) -> F64: ...
    @property
    def tool_offset(self) -> F64: ...
    @property
    def limits(self) -> Dict[str, F64]: ...
    @property
    def cable_travel(self) -> float: ...
    @property
    def is_dynamic(self) -> bool: ...
    def replace(self, **changes: Any) -> "Robot": ...  # a copy with the given fields changed
    # kinematics
    def forward(self, q: ArrayLike) -> ForwardResult: ...
    def tip_position(self, q: ArrayLike) -> F64: ...  # (3,)
    def tip_jacobian(self, q: ArrayLike) -> F64: ...  # (3, m)
    def tip_jacobians(self, q: ArrayLike) -> TipJacobians: ...
    def tip_positions(self, Q: ArrayLike, *, threads: Optional[int] = None) -> F64: ...  # (K, m) -> (K, 3)
    def tip_jacobian_batch(self, Q: ArrayLike, *, threads: Optional[int] = None) -> F64: ...  # (K, m) -> (K, 3, m)
    def backbone(self, q: ArrayLike, per_section: int = 10) -> F64: ...  # (1 + n per_section, 4, 4)
    def disks(self, q: ArrayLike) -> Disks: ...  # every disk frame and hole (docs/cables.md)
    def write_frames(self, path: str, Q: ArrayLike, t: ArrayLike) -> None: ...  # CRVisToolkit frames file (docs/crvis.md)
    def write_mjcf(self, path: str, q: ArrayLike, model_name: str = "ccr", disk_radius: float = 0.0) -> None: ...  # docs/mujoco.md
    def paper_frames(self, q: ArrayLike) -> F64: ...  # (n, 4, 4)
    # cables
    def cable_lengths(self, q: ArrayLike) -> CableLengths: ...
    def cable_jacobian(self, q: ArrayLike) -> F64: ...  # (k, m)
    def cable_length_rates(self, q: ArrayLike, qdot: ArrayLike) -> F64: ...  # (k,) [m/s]
    def cable_jacobian_transpose_times(self, q: ArrayLike, y: ArrayLike) -> F64: ...  # (m,)
    def configuration_from_cables(self, delta: ArrayLike) -> CableConfiguration: ...
    def cable_lengths_batch(self, Q: ArrayLike, *, threads: Optional[int] = None) -> Dict[str, NDArray[Any]]: ...  # (K, k) each, status (K,) int8 Status codes
    def workspace(
        self,
        samples: int,
        *,
        sampling: str = "halton",  # "halton", "uniform" or "grid"
        seed: int = 0,
        box: Optional[ArrayLike] = None,  # (n, 3): beta_max [rad], s_min [m], s_max [m] per section
        voxel: Optional[float] = None,  # [m]
        max_voxels: int = 1 << 24,
        dexterity: bool = False,
        cables: bool = False,
        configurations: bool = False,
        keep: Optional[int] = None,
        chunk: int = 1 << 16,
        threads: Optional[int] = None,
        progress: Any = None,  # True, or callable(done, total) -> Optional[bool]
    ) -> Dict[str, Any]: ...  # points (K, 3), status (K,), q, sigma_min, manipulability, travel; box (n, 3) sampled; volume, convergence

def paper_robot(dynamic: bool = False) -> Robot: ...
def paper_cables(sections: int, radius: float) -> F64: ...
def constant_disk_cables(sections: int, radius: float) -> F64: ...
def varied_disk_cables(radii: ArrayLike) -> F64: ...
def frames_as_rows(frames: ArrayLike) -> F64: ...  # (K, 4, 4) -> (K, 16)
def motor_angles(delta: ArrayLike, spool_radius: float) -> F64: ...
def section_kinds() -> Tuple[Dict[str, Any], ...]: ...  # name, variables, units, extensible, bending, relative_angles, summary

class Path:
    def __call__(self, t: float) -> Tuple[F64, F64]: ...  # (position (3,) [m], velocity (3,) [m/s])
    def sample(self, times: ArrayLike) -> Tuple[F64, F64]: ...  # (K, 3), (K, 3)

class PaperPath(Path):
    def __init__(self) -> None: ...

class CirclePath(Path):
    def __init__(
        self,
        center: ArrayLike = (0.0, 0.0, 0.0),
        e1: ArrayLike = (1.0, 0.0, 0.0),
        e2: ArrayLike = (0.0, 1.0, 0.0),
        radius: float = 0.1,
        omega: float = 1.0,
        phase: float = 0.0,
    ) -> None: ...
    center: F64
    e1: F64
    e2: F64
    radius: float
    omega: float
    phase: float

class LinePath(Path):
    def __init__(self, start: ArrayLike, end: ArrayLike, t0: float = 0.0, duration: float = 1.0) -> None: ...
    start: F64
    end: F64
    t0: float
    duration: float

class WaypointPath(Path):
    def __init__(
        self,
        times: ArrayLike,
        points: ArrayLike,
        *,
        directions: Optional[ArrayLike] = None,
        rotations: Optional[ArrayLike] = None,
    ) -> None: ...
    times: F64
    points: F64
    directions: Optional[F64]  # (K, 3) unit tool z axes, or None
    rotations: Optional[F64]  # (K, 4) unit quaternions [w, x, y, z], or None
    def orientation(self, t: float) -> Optional[Tuple[F64, F64, F64, F64]]: ...

class SampledPath(Path):
    def __init__(
        self,
        times: ArrayLike,
        points: ArrayLike,
        *,
        directions: Optional[ArrayLike] = None,
        rotations: Optional[ArrayLike] = None,
    ) -> None: ...
    times: F64
    points: F64
    directions: Optional[F64]  # (K, 3) unit tool z axes, or None
    rotations: Optional[F64]  # (K, 4) unit quaternions [w, x, y, z], or None
    def orientation(self, t: float) -> Optional[Tuple[F64, F64, F64, F64]]: ...

class RateResult(_Convention):
    @property
    def qdot(self) -> F64: ...  # (m,)
    @property
    def status(self) -> Status: ...

class StaticsStatus(enum.IntEnum):
    converged = 0
    cap_reached = 1
    unstable = 2
    invalid_input = 3

class TensionStatus(enum.IntEnum):
    ok = 0
    infeasible = 1
    cap_reached = 2
    invalid_input = 3

class StaticsResult(_Convention):
    status: StaticsStatus
    iterations: int
    load_steps: int
    load_factor: float
    strains: F64  # (size of x,): per section u_x, u_y, u_z [1/m] (and eps)
    q: F64  # (m,)
    q_status: Status
    tip_position: F64  # (3,) [m], world
    tip_rotation: F64  # (3, 3)
    base_wrench: F64  # (6,) [N, N m], base frame

class TensionResult(_Convention):
    status: TensionStatus
    tensions: F64  # (k,) [N]
    strains: F64
    binding_cable: int  # from 0; -1 none
    at_upper: bool
    residual: float
    iterations: int

class StaticsBatchResult:
    status: NDArray[np.int8]  # (K,) StaticsStatus codes
    iterations: NDArray[np.int32]
    load_factor: F64
    strains: F64  # (K, size of x)
    tip_position: F64  # (K, 3)
    base_wrench: F64  # (K, 6)

class TensionBatchResult:
    status: NDArray[np.int8]  # (K,) TensionStatus codes
    tensions: F64  # (K, k)
    binding_cable: NDArray[np.int32]
    residual: F64

class StepResult(_Convention):
    @property
    def q(self) -> F64: ...  # (m,)
    @property
    def status(self) -> Status: ...

class IkResult(_Convention):
    @property
    def q(self) -> F64: ...  # (m,)
    @property
    def status(self) -> Status: ...
    @property
    def iterations(self) -> int: ...
    @property
    def error(self) -> float: ...

class Solver:
    def __init__(
        self,
        robot: Robot,
        task: Union[str, Task] = "position",
        *,
        dt: float = 1e-3,
        gain: ArrayLike = 10.0,
        damping: float = 1e-3,
        damping_mode: Union[str, DampingMode] = "constant",
        damping_max: float = 0.05,
        singular_threshold: float = 0.05,
        rest_gain: float = 0.0,
        q_rest: Optional[ArrayLike] = None,
        limit_gain: float = 0.0,
        limit_margin: float = 0.1,
        enforce_limits: bool = True,
        target_direction: ArrayLike = (0.0, 0.0, 1.0),
        target_rotation: Optional[ArrayLike] = None,
        unreachable_error: float = 1e-2,
        unreachable_window: int = 200,
        ik_tolerance: float = 1e-9,
        ik_max_iterations: int = 200,
        ik_max_step: float = 0.2,
    ) -> None: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def task(self) -> str: ...
    @property
    def dt(self) -> float: ...
    @property
    def options(self) -> Dict[str, Any]: ...
    def rate(self, t: float, q: ArrayLike, path: PathLike) -> RateResult: ...
    def step(self, t: float, q: ArrayLike, path: PathLike) -> StepResult: ...
    def solve_to(self, target: ArrayLike, q0: ArrayLike) -> IkResult: ...
    def run(
        self,
        path: PathLike,
        q0: ArrayLike,
        t0: float,
        t_end: float,
        record_every: int = 1,
        start_on_path: bool = True,
    ) -> RunResult: ...

# Scenario files (ccr_io): need toml++ at build time (HAS_SCENARIOS); without it every
# function below raises CcrError and Scenario is a placeholder.
class Scenario:
    """A resolved scenario (from load_scenario or paper_scenario); real only when HAS_SCENARIOS."""

    name: str
    description: str
    source: str
    overrides: List[str]
    robot: Robot
    cable_layout: str
    task: str
    solver_options: Dict[str, Any]
    path_type: str
    path_file: str
    path: Path
    t0: float
    t_end: float
    q0: F64
    start_on_path: bool
    output_file: str
    decimation: int
    steps: int
    columns: List[str]
    def to_json(self) -> str: ...

def load_scenario(
    source: Union[str, "os.PathLike[str]", Dict[str, Any]],
    overrides: Sequence[str] = ...,
    name: Optional[str] = None,
    base_dir: str = "",
) -> Scenario: ...
def paper_scenario(overrides: Sequence[str] = ...) -> Scenario: ...
def paper_scenario_toml() -> str: ...
def run_scenario(scenario: Scenario) -> Tuple[RunResult, Dict[str, Any]]: ...
def run_scenario_to_files(scenario: Scenario, csv_path: str, json_path: Optional[str] = None,
                          frames_path: Optional[str] = None, frame_count: int = 60) -> Dict[str, Any]: ...
