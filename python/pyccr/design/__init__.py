"""pyccr.design: which robot does the task. A design space (numbers of sections, their
lengths, hole radius, disk count, bending limit, spacers) and targets (points with a
tolerance, a region as a box or point cloud, approach directions, an entry port, a
sigma_min floor, a cable-travel ceiling, the workspace volume when asked) as data; the evaluation of one design by IK from seeded starts; a seeded, resumable
NSGA-II search (optuna) for the Pareto front of cost against coverage, evaluated on Dask
distributed (docs/design.md).

    python -m pyccr.design scenarios/design_endoscope.toml --out DIR

Needs the optional extra ``pip install 'pyccr[design]'`` (optuna, dask, distributed) for
the search only; the problem, a design and its evaluation need pyccr alone. ``import pyccr``
imports none of this.
"""

from .candidate import Design
from .evaluate import Evaluation, evaluate, evaluate_batch
from .problem import DesignError, DesignSpace, Problem, Region, SearchSettings, Targets, load_design
from .search import Record, pareto_front, run_in_process, search

__all__ = ["Design", "DesignError", "DesignSpace", "Evaluation", "Problem", "Record", "Region", "SearchSettings", "Targets",
           "evaluate", "evaluate_batch", "load_design", "pareto_front", "run_in_process", "search"]
