"""pyccr: kinematics, cable lengths and closed-loop inverse kinematics of cable-driven
multi-section continuum robots (Python bindings of the C++ library ccr).

Conventions: SI units (m, rad, s); sections and cables numbered from 1; joint vectors
``q`` of shape ``(m,)`` in the robot's chart (3 or 2 variables per section) and angle
convention (``robot.angles``: ``"absolute"``, the default of ``Robot(...)``, or
``"relative"``, the paper's increments, as ``paper_robot()`` uses; ``repr(robot)`` and
every result object show it); world-frame positions and rotations, torsion-free frames.
Single calls return result objects with named NumPy fields (``robot.forward(q)``,
``robot.cable_lengths(q).delta``, ``robot.configuration_from_cables(delta).q``, ...);
batch calls return arrays, their statuses as int8 codes of :class:`Status`. Every error (bad model, wrong shape,
NaN input, bad solver option, bad scenario) raises :class:`CcrError`, a ``ValueError``
carrying the C++ message.

>>> import pyccr
>>> robot = pyccr.paper_robot()
>>> robot.tip_position([2.0, 0.3, 0.1, 1.5, 0.5, 1.0, 1.0, 0.4, -0.5]).shape
(3,)

Scenario files (``load_scenario``, ``paper_scenario``, ``run_scenario``, ...) need toml++
at build time (Debian's libtomlplusplus-dev; it is not on PyPI). Without it ``HAS_SCENARIOS``
is ``False`` and those calls raise :class:`CcrError` saying so; everything else works.

Plots of a ccr_sim run: ``python -m pyccr.plot RUN.csv --out DIR`` (needs matplotlib). It
reads files only, so it runs without the compiled extension too (from a checkout with
``PYTHONPATH=python``); then ``import pyccr`` succeeds and every other name raises an
ImportError saying that ``_pyccr`` is not built.
"""

try:
    from ._pyccr import (
        HAS_SCENARIOS,
        AngleConvention,
        Cable,
        CableConfiguration,
        CableLengths,
        CableModel,
        CcrError,
        Chart,
        CirclePath,
        DampingMode,
        Disks,
        ForwardResult,
        IkResult,
        LinePath,
        PaperPath,
        Path,
        RateResult,
        Robot,
        SampledPath,
        Scenario,
        Solver,
        StaticsBatchResult,
        StaticsResult,
        StaticsStatus,
        Status,
        StepResult,
        Task,
        TensionBatchResult,
        TensionResult,
        TensionStatus,
        TipJacobians,
        WaypointPath,
        __version__,
        constant_disk_cables,
        frames_as_rows,
        load_scenario,
        motor_angles,
        paper_cables,
        paper_robot,
        paper_scenario,
        paper_scenario_toml,
        run_scenario,
        run_scenario_to_files,
        section_kinds,
        varied_disk_cables,
    )
    from ._results import RunResult

    def _status_str(self):
        """The name (ok, limit_active, ...): print(result.status) shows it, int(status) the code."""
        return self.name

    def _status_format(self, spec):
        # Numeric format specs (f"{status:d}") give the code, anything else the name.
        if spec and spec[-1] in "bcdoxXneEfFgG%":
            return format(int(self), spec)
        return format(self.name, spec)

    for _enum in (Status, StaticsStatus, TensionStatus):
        _enum.__str__ = _status_str
        _enum.__format__ = _status_format
    del _enum
except ModuleNotFoundError as _missing:
    if _missing.name != f"{__name__}._pyccr":
        raise
    _MISSING = _missing

    class CcrError(ValueError):
        """pyccr's error; the extension's CcrError takes its place when it is built (here it
        is raised by the file readers of pyccr.plot, which work without the extension)."""

    def __getattr__(name):
        """Every binding needs the extension: say so instead of a bare AttributeError."""
        if name.startswith("__") or name == "plot":  # plot: a submodule, imported on demand
            raise AttributeError(name)
        raise ImportError(f"pyccr.{name} needs the compiled extension pyccr._pyccr, which is not built here "
                          f"(pip install . builds it; pyccr.plot works without it)") from _MISSING

__all__ = [
    "HAS_SCENARIOS",
    "AngleConvention",
    "Cable",
    "CableConfiguration",
    "CableLengths",
    "CableModel",
    "CcrError",
    "Chart",
    "CirclePath",
    "DampingMode",
    "Disks",
    "ForwardResult",
    "IkResult",
    "LinePath",
    "PaperPath",
    "Path",
    "RateResult",
    "Robot",
    "RunResult",
    "SampledPath",
    "Scenario",
    "Solver",
    "StaticsBatchResult",
    "StaticsResult",
    "StaticsStatus",
    "Status",
    "StepResult",
    "Task",
    "TensionBatchResult",
    "TensionResult",
    "TensionStatus",
    "TipJacobians",
    "WaypointPath",
    "__version__",
    "constant_disk_cables",
    "frames_as_rows",
    "load_scenario",
    "motor_angles",
    "paper_cables",
    "paper_robot",
    "paper_scenario",
    "paper_scenario_toml",
    "run_scenario",
    "run_scenario_to_files",
    "section_kinds",
    "varied_disk_cables",
]
