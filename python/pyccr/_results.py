"""RunResult: the result of Solver.run and run_scenario (made by the extension)."""

from __future__ import annotations

import numpy as np


class RunResult(dict):
    """A run: a dict of the CSV's columns, one 1-D array per column (one value per row),
    named and ordered exactly like ccr_sim's CSV (``run["ex_m"]``; ``status`` as int8
    codes of :class:`pyccr.Status`: 0 ok, 1 limit_active, 2 near_singular,
    3 unreachable, 4 invalid_input, 5 cap_reached), and as attributes:

    - ``q``: the configurations, shape (rows, m), in the robot's chart and angle convention;
    - ``qdot``: their rates (eq. 17), shape (rows, m) [units of q per s];
    - ``chart``, ``angles``: the robot's chart and angle convention (``"relative"``: each
      theta is the paper's increment, the absolute angle being the prefix sum);
    - ``t``: the times, ``run["t_s"]`` [s].
    """

    def __init__(self, columns, q, qdot, chart, angles):
        super().__init__(columns)
        self.q = q
        self.qdot = qdot
        self.chart = chart
        self.angles = angles

    @property
    def t(self) -> np.ndarray:
        return self["t_s"]

    def __repr__(self) -> str:
        rows = len(self["t_s"]) if "t_s" in self else 0
        return (f"RunResult(rows={rows}, columns={len(self)}, q: {self.q.shape}, chart={self.chart!r}, "
                f"angles={self.angles!r})")

    def __reduce__(self):  # pickling keeps the attributes
        return (RunResult, (dict(self), self.q, self.qdot, self.chart, self.angles))
