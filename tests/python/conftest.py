"""Shared fixtures and NumPy reference implementations of the closed forms (written
here, independent of the C++ code) for the pyccr tests."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

import pyccr

# Hypothesis (tests/python/test_properties.py): one fixed profile, the same examples on
# every run (derandomize) and a bounded count, so the suite stays well under 60 s.
settings.register_profile("ccr", derandomize=True, max_examples=60, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("CCR_HYPOTHESIS_PROFILE", "ccr"))

ROOT = Path(__file__).resolve().parents[2]


def pytest_configure(config):
    # pytest-xdist registers it; without xdist (a plain `pytest`) the mark is a no-op.
    config.addinivalue_line("markers", "xdist_group(name): run these tests on one xdist worker (--dist loadgroup)")


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def arc_tip(s: float, beta: float, theta: float) -> np.ndarray:
    """Eq. (2) turned by Rz(theta), written with s: s [(1 - cos b)/b cos th, (1 - cos b)/b sin th, sin b / b]."""
    if beta == 0.0:
        return np.array([0.0, 0.0, s])
    g = 2.0 * math.sin(beta / 2.0) ** 2 / beta  # (1 - cos b) / b without cancellation near b = 0
    return s * np.array([g * math.cos(theta), g * math.sin(theta), math.sin(beta) / beta])


def arc_rotation(beta: float, theta: float) -> np.ndarray:
    """Torsion-free end frame of one section: Rz(theta) Ry(beta) Rz(-theta)."""
    return rot_z(theta) @ rot_y(beta) @ rot_z(-theta)


def chain(sections):
    """Tip position and rotation of a chain of (s, beta, theta_absolute) sections."""
    R = np.eye(3)
    p = np.zeros(3)
    for s, beta, theta in sections:
        p = p + R @ arc_tip(s, beta, theta)
        R = R @ arc_rotation(beta, theta)
    return p, R


def paper_sections(q, angles="absolute"):
    """(s, beta, theta_absolute) per section from a paper-chart q (kappa, beta, theta)."""
    q = np.asarray(q, dtype=float).reshape(-1, 3)
    thetas = np.cumsum(q[:, 2]) if angles == "relative" else q[:, 2]
    return [(b / k, b, th) for (k, b, _), th in zip(q, thetas)]


def random_paper_q(rng, n, lengths=None):
    """A random paper-chart configuration with arc lengths within [0.5, 1.5] L0."""
    lengths = np.full(n, 0.4) if lengths is None else np.asarray(lengths)
    q = np.empty((n, 3))
    for i in range(n):
        s = lengths[i] * rng.uniform(0.5, 1.5)
        beta = rng.uniform(0.05, 1.5) * rng.choice([-1.0, 1.0])
        q[i] = (beta / s, beta, rng.uniform(-math.pi, math.pi))
    return q.ravel()


@pytest.fixture
def rng():
    return np.random.default_rng(20240611)


@pytest.fixture
def paper_robot():
    return pyccr.paper_robot()


@pytest.fixture
def q_paper():
    """A configuration of the paper robot (kappa, beta, theta per section, relative angles)."""
    return np.array([2.0, 0.3, 0.1, 1.5, 0.5, 1.0, 1.0, 0.4, -0.5])


def ccr_sim_binary():
    """build/release/apps/ccr_sim (scripts/run.sh and test.sh build it), or $CCR_SIM; None if absent."""
    exe = Path(os.environ["CCR_SIM"]) if os.environ.get("CCR_SIM") else ROOT / "build" / "release" / "apps" / "ccr_sim"
    return exe if exe.is_file() else None


# Scenario files need toml++ at build time (not on PyPI): a PyPI-only build has
# HAS_SCENARIOS False, and its scenario tests are skipped with this reason
# (test_scenarios.py checks the CcrError such a build raises instead).
NO_SCENARIOS_REASON = "pyccr was built without toml++ (libtomlplusplus-dev), so without scenario support"
requires_scenarios = pytest.mark.skipif(not pyccr.HAS_SCENARIOS, reason=NO_SCENARIOS_REASON)
