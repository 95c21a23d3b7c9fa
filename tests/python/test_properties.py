"""Property tests of the main bindings with hypothesis (profile "ccr" in conftest.py:
derandomized, bounded examples).

Random shapes, dtypes (float32, float64, int, object, bool, lists, non-contiguous
views), NaN/Inf, huge and tiny values for Robot construction, tip_position,
tip_jacobian, cable_lengths, the batch calls, Solver construction and solve_to.
Each call either returns finite arrays of the documented shapes or raises
pyccr.CcrError (TypeError for a wrong Python type of a scalar keyword); it never
crashes and never returns NaN or Inf silently.

The former known gaps (docs/robustness.md: Jacobians at subnormal curvatures, robots
longer than ~1e307 m, bending angles |(u, v)| above ~1e154 rad in the exponential charts,
solve_to's error for targets ~1e154 m away) are closed: the strategies draw from the whole
double range, and the tests at the end pin each former gap's example.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, note, settings
from hypothesis import strategies as st

import pyccr

SPECIAL = [0.0, -0.0, math.nan, math.inf, -math.inf, 5e-324, -5e-324, 1e-300, 1e-12, 1e300, -1e300,
           1.7976931348623157e308]

#: Every kind of section the library registers (pyccr.section_kinds(): a new kind is tested here as it lands).
KINDS = {kind["name"]: kind for kind in pyccr.section_kinds()}
CHARTS = list(KINDS)
DOF_PER_SECTION = {name: len(kind["variables"]) for name, kind in KINDS.items()}


def any_float():
    """Any double, special values often."""
    return st.one_of(st.sampled_from(SPECIAL), st.floats(allow_nan=True, allow_infinity=True),
                     st.floats(-10.0, 10.0))


def bounded_float():
    """Finite doubles: subnormal, tiny, moderate and huge."""
    return st.one_of(
        st.sampled_from([0.0, -0.0, 5e-324, 1e-310, 1e-300, -1e-300, 1e-12, 1e300, -1e300, 1.0, -1.0,
                         1.7976931348623157e308]),
        st.floats(allow_nan=False, allow_infinity=False),
        st.floats(-10.0, 10.0),
    )


def as_input(values, form: str):
    """The same numbers in one of the forms a user may pass."""
    a = np.asarray(values, dtype=np.float64)
    if form == "list":
        return a.tolist()
    if form == "tuple":
        return tuple(a.tolist()) if a.ndim == 1 else tuple(map(tuple, a.tolist()))
    if form == "float32":
        with np.errstate(over="ignore"):
            return a.astype(np.float32)
    if form == "object":
        return a.astype(object)
    if form == "strided":
        # A non-contiguous view with the same values.
        wide = np.zeros(a.shape[:-1] + (2 * a.shape[-1],)) if a.ndim else np.zeros(2)
        if a.ndim == 0:
            return a
        wide[..., ::2] = a
        view = wide[..., ::2]
        assert a.size <= 1 or not view.flags.c_contiguous
        return view
    if form == "fortran":
        return np.asfortranarray(a)
    if form == "reversed":
        return a[..., ::-1][..., ::-1]
    return a


FORMS = ["float64", "list", "tuple", "float32", "object", "strided", "fortran", "reversed"]
ACCEPTED_FORMS = ["float64", "list", "tuple", "float32", "strided", "fortran", "reversed"]


def expect_finite(x, shape, what):
    x = np.asarray(x)
    assert x.shape == shape, f"{what}: shape {x.shape}, expected {shape}"
    assert x.dtype == np.float64, f"{what}: dtype {x.dtype}"
    assert np.all(np.isfinite(x)), f"{what}: non-finite values returned silently: {x}"


def outcome(call):
    """Runs call(); returns (True, result) or (False, CcrError). Anything else propagates."""
    try:
        return True, call()
    except pyccr.CcrError as e:
        assert str(e), "CcrError with an empty message"
        return False, e


# ---------------------------------------------------------------------------
# Robots

def robot_for(chart: str, n: int, angles: str = "absolute", cables: bool = True, dynamic: bool = False):
    lengths = [0.3 + 0.1 * i for i in range(n)]
    return pyccr.Robot(lengths, chart=chart, angles=angles,
                       cables=pyccr.constant_disk_cables(n, 0.01) if cables else None, dynamic=dynamic)


@st.composite
def robots(draw):
    chart = draw(st.sampled_from(CHARTS))
    n = draw(st.integers(1, 6))
    angles = draw(st.sampled_from(["absolute", "relative"])) if KINDS[chart]["relative_angles"] else "absolute"
    return robot_for(chart, n, angles, cables=draw(st.booleans()), dynamic=draw(st.booleans()))


@st.composite
def valid_q(draw, robot):
    """A configuration inside the robot's chart (finite, arc lengths > 0)."""
    q = []
    for i in range(robot.n):
        L = float(robot.lengths[i])
        beta = draw(st.floats(1e-6, 3.0)) * draw(st.sampled_from([1.0, -1.0]))
        theta = draw(st.floats(-10.0, 10.0))
        s = L * draw(st.floats(0.2, 3.0))
        # The same shape in each kind's own variables (pyccr.section_kinds() names them).
        value = {"kappa": beta / s, "beta": beta, "theta": theta, "u": beta * math.cos(theta),
                 "v": beta * math.sin(theta), "s": s}
        q += [value[name] for name in KINDS[robot.section_charts[i]]["variables"]]
    return np.array(q)


@given(
    lengths=st.one_of(
        st.lists(any_float(), min_size=0, max_size=6),
        st.lists(st.floats(1e-6, 10.0), min_size=1, max_size=6),
    ),
    form=st.sampled_from(FORMS),
    chart=st.sampled_from(CHARTS + ["banana"]),
    angles=st.sampled_from(["absolute", "relative"]),
    dynamic=st.booleans(),
)
def test_robot_construction(lengths, form, chart, angles, dynamic):
    ok, r = outcome(lambda: pyccr.Robot(as_input(lengths, form), chart=chart, angles=angles, dynamic=dynamic))
    finite_positive = len(lengths) > 0 and all(math.isfinite(x) and x > 0 for x in np.asarray(lengths, np.float64)
                                               .astype(np.float32 if form == "float32" else np.float64))
    valid = (finite_positive and form != "object" and chart != "banana"
             and not (angles == "relative" and not KINDS[chart]["relative_angles"]))
    note(f"ok={ok} valid={valid} result={r}")
    assert ok == valid, f"Robot({lengths!r}, form={form}, chart={chart}, angles={angles}): {r}"
    if ok:
        assert r.n == len(lengths)
        assert r.dof == r.n * DOF_PER_SECTION[chart]
        expect_finite(r.lengths, (r.n,), "Robot.lengths")


@given(
    shape=st.sampled_from([(), (0,), (3,), (2, 3), (3, 1), (1, 3, 3)]),
    values=st.lists(any_float(), min_size=9, max_size=9),
    dtype=st.sampled_from(["float64", "float32", "int64", "int8", "uint8", "bool", "complex", "object", "str"]),
)
def test_robot_lengths_any_array(shape, values, dtype):
    """Any array as lengths: a robot of finite positive lengths, or CcrError."""
    size = int(np.prod(shape)) if shape else 1
    raw = np.array(values[:size], dtype=np.float64).reshape(shape)
    with np.errstate(all="ignore"):
        arr = raw.astype(str) if dtype == "str" else raw.astype(dtype) if dtype != "int64" and dtype != "int8" \
            and dtype != "uint8" else np.nan_to_num(raw, nan=0.0, posinf=1.0, neginf=-1.0).astype(dtype)
    ok, r = outcome(lambda: pyccr.Robot(arr))
    if ok:
        assert arr.ndim == 1 and arr.size >= 1 and arr.dtype.kind in "fiu"
        expect_finite(r.lengths, (arr.size,), "lengths")
        assert np.all(r.lengths > 0)


# ---------------------------------------------------------------------------
# Kinematics and cables at any input

def check_kinematics_result(robot, name, result):
    m, k = robot.dof, robot.cable_count
    if name == "tip_position":
        expect_finite(result, (3,), name)
    elif name == "tip_jacobian":
        expect_finite(result, (3, m), name)
    elif name == "tip_jacobians":
        expect_finite(result.J_x_q, (3, m), "J_x_q")
        expect_finite(result.J_w_q, (3, m), "J_w_q")
    elif name == "forward":
        expect_finite(result.tip_position, (3,), "forward.tip_position")
        expect_finite(result.tip_rotation, (3, 3), "forward.tip_rotation")
        expect_finite(result.section_rotations, (robot.n, 3, 3), "forward.section_rotations")
        expect_finite(result.arc_lengths, (robot.n,), "forward.arc_lengths")
        assert np.all(result.arc_lengths > 0)
        assert result.status in (pyccr.Status.ok, pyccr.Status.near_singular)
    elif name == "cable_lengths":
        for key in ("length", "delta", "delta_bend"):
            expect_finite(getattr(result, key), (k,), f"cable_lengths.{key}")
        assert isinstance(result.status, pyccr.Status)
    elif name == "cable_jacobian":
        expect_finite(result, (k, m), name)


KIN_CALLS = ["tip_position", "tip_jacobian", "tip_jacobians", "forward", "cable_lengths", "cable_jacobian"]


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(robot=robots(), data=st.data(), name=st.sampled_from(KIN_CALLS), form=st.sampled_from(FORMS))
def test_kinematics_at_any_q(robot, data, name, form):
    """Random q (any doubles, wrong sizes): finite results of the documented shapes, or CcrError."""
    size = data.draw(st.sampled_from([robot.dof, robot.dof, robot.dof, 0, robot.dof - 1, robot.dof + 1]))
    q = np.array(data.draw(st.lists(any_float(), min_size=size, max_size=size)), dtype=np.float64)
    ok, result = outcome(lambda: getattr(robot, name)(as_input(q, form)))
    note(f"q={q!r} ok={ok} result={result}")
    if not np.all(np.isfinite(q)) or size != robot.dof or form == "object":
        assert not ok, f"{name} accepted q={q!r} ({form})"
    if ok:
        check_kinematics_result(robot, name, result)


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(robot=robots(), data=st.data(), name=st.sampled_from(KIN_CALLS), form=st.sampled_from(ACCEPTED_FORMS))
def test_kinematics_inside_the_chart(robot, data, name, form):
    """Valid configurations in every accepted form: always a finite result, equal to float64's."""
    q = data.draw(valid_q(robot))
    x = as_input(q, form)
    ok, result = outcome(lambda: getattr(robot, name)(x))
    assert ok, f"{name} rejected a configuration inside the {robot.chart} chart: {q!r} ({form}): {result}"
    check_kinematics_result(robot, name, result)
    if form != "float32":
        reference = getattr(robot, name)(q)
        if name in ("tip_position", "tip_jacobian"):
            np.testing.assert_array_equal(result, reference)


@given(n=st.integers(1, 5), chart=st.sampled_from(["inextensible", "exponential"]),
       dtype=st.sampled_from([np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint64]),
       values=st.lists(st.integers(0, 3), min_size=15, max_size=15))
def test_integer_configurations(n, chart, dtype, values):
    """Integer arrays are read as numbers (charts where integers are inside the chart)."""
    robot = robot_for(chart, n)
    q = np.array(values[: robot.dof], dtype=dtype)
    expect_finite(robot.tip_position(q), (3,), "tip_position(int)")
    np.testing.assert_array_equal(robot.tip_position(q), robot.tip_position(q.astype(np.float64)))
    expect_finite(robot.tip_jacobian(q), (3, robot.dof), "tip_jacobian(int)")


# ---------------------------------------------------------------------------
# Batches

BATCH_CALLS = {"tip_positions": "tip_position", "tip_jacobian_batch": "tip_jacobian",
               "cable_lengths_batch": "cable_lengths"}


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(robot=robots(), data=st.data(), name=st.sampled_from(sorted(BATCH_CALLS)), form=st.sampled_from(FORMS),
       rows=st.integers(0, 5), spoil=st.one_of(st.none(), st.sampled_from([math.nan, math.inf, -math.inf, 0.0])))
def test_batches(robot, data, name, form, rows, spoil):
    """A batch (K, m): the per-row results stacked, or CcrError when a row is bad."""
    Q = np.array([data.draw(valid_q(robot)) for _ in range(rows)]).reshape(rows, robot.dof)
    bad_row = None
    if spoil is not None and rows > 0:
        bad_row = data.draw(st.integers(0, rows - 1))
        col = data.draw(st.integers(0, robot.dof - 1))
        if robot.chart == "paper":
            col = 3 * (col // 3)  # kappa: 0 is outside the paper chart too
        elif not math.isfinite(spoil) or robot.chart == "exponential_extensible":
            col = col if not math.isfinite(spoil) else 3 * (col // 3) + 2
        else:
            spoil = math.nan  # 0 is inside the other charts
        Q[bad_row, col] = spoil
    ok, result = outcome(lambda: getattr(robot, name)(as_input(Q, form)))
    note(f"Q={Q!r} ok={ok} result={result}")
    if form == "object" or bad_row is not None:
        assert not ok
        if bad_row is not None and form != "object":
            assert f"Q[{bad_row}]" in str(result)
        return
    assert ok, result
    m, k = robot.dof, robot.cable_count
    if name == "tip_positions":
        expect_finite(result, (rows, 3), name)
    elif name == "tip_jacobian_batch":
        expect_finite(result, (rows, 3, m), name)
    else:
        for key in ("length", "delta", "delta_bend"):
            expect_finite(result[key], (rows, k), f"{name}[{key!r}]")
        assert result["status"].shape == (rows,)
    single = getattr(robot, BATCH_CALLS[name])
    for i in range(rows):
        one = single(Q[i])
        if name == "cable_lengths_batch":
            np.testing.assert_array_equal(result["length"][i], one.length)
            assert int(result["status"][i]) == int(one.status)
        else:
            np.testing.assert_array_equal(result[i], one)


@given(robot=robots(), shape=st.sampled_from([(), (0,), (9,), (2, 2), (1, 2, 3), (0, 0)]))
def test_batches_wrong_shapes(robot, shape):
    Q = np.zeros(shape)
    assume(not (Q.ndim == 2 and Q.shape[1] == robot.dof))
    for name in BATCH_CALLS:
        with pytest.raises(pyccr.CcrError, match=r"Q: expected shape \(K, m="):
            getattr(robot, name)(Q)


# ---------------------------------------------------------------------------
# Solver construction and solve_to

SOLVER_FLOAT_OPTIONS = ["dt", "damping", "damping_max", "singular_threshold", "rest_gain", "limit_gain",
                        "limit_margin", "unreachable_error", "ik_tolerance", "ik_max_step"]


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(robot=robots(), data=st.data(), task=st.sampled_from(["position", "direction", "pose", "orientation"]),
       options=st.dictionaries(st.sampled_from(SOLVER_FLOAT_OPTIONS), any_float(), max_size=4),
       gain=st.one_of(st.none(), any_float(), st.lists(any_float(), min_size=1, max_size=6)),
       ints=st.dictionaries(st.sampled_from(["unreachable_window", "ik_max_iterations"]),
                            st.one_of(st.integers(-(2 ** 31), 2 ** 31 - 1),
                                      st.sampled_from([0, 1, -1, 2 ** 31 - 1, -(2 ** 31)]))))
def test_solver_construction(robot, data, task, options, gain, ints):
    kwargs = dict(options, **ints)
    if gain is not None:
        kwargs["gain"] = gain
    if kwargs.get("rest_gain", 0.0) > 0 and data.draw(st.booleans()):
        kwargs["q_rest"] = data.draw(valid_q(robot))
    ok, s = outcome(lambda: pyccr.Solver(robot, task, **kwargs))
    note(f"kwargs={kwargs} ok={ok} result={s}")
    if any(not math.isfinite(v) for v in options.values()):
        assert not ok, f"Solver accepted a non-finite option: {kwargs}"
    if any(v < 1 for v in ints.values()):
        assert not ok, f"Solver accepted an out-of-range integer option: {kwargs}"
    if task == "orientation":
        assert not ok
    if ok:
        assert s.task == task
        opts = s.options
        assert math.isfinite(opts["dt"]) and opts["dt"] > 0


def test_solver_option_types():
    robot = pyccr.paper_robot()
    for kwargs in (dict(dt="1e-3"), dict(dt=None), dict(ik_max_iterations=2.5), dict(enforce_limits="yes"),
                   dict(enforce_limits=1), dict(damping=[1e-3, 1e-3]), dict(task=3)):
        with pytest.raises((pyccr.CcrError, TypeError)):
            pyccr.Solver(robot, **kwargs)


@settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(robot=robots(), data=st.data(),
       target=st.lists(st.one_of(bounded_float(),
                                 st.sampled_from([math.nan, math.inf, -math.inf])),
                       min_size=3, max_size=3),
       damping=st.sampled_from([1e-3, 1e-300, 1.0, 1e300]),
       max_step=st.sampled_from([0.2, 1e-300, 1e300]),
       iterations=st.sampled_from([1, 5, 30]))
def test_solve_to(robot, data, target, damping, max_step, iterations):
    """solve_to: a finite q inside the chart with a status and a finite error, or CcrError."""
    q0 = data.draw(valid_q(robot))
    solver = pyccr.Solver(robot, damping=damping, ik_max_step=max_step, ik_max_iterations=iterations)
    ok, result = outcome(lambda: solver.solve_to(as_input(target, data.draw(st.sampled_from(ACCEPTED_FORMS))), q0))
    note(f"target={target} q0={q0!r} ok={ok} result={result}")
    if not all(math.isfinite(x) for x in target):
        assert not ok, "solve_to accepted a non-finite target"
        return
    if not ok:
        return
    ik = result
    q = ik.q
    expect_finite(q, (robot.dof,), "solve_to q")
    assert isinstance(ik.status, pyccr.Status)
    assert ik.status != pyccr.Status.invalid_input  # invalid_input raises
    assert math.isfinite(ik.error) and ik.error >= 0
    assert 0 <= ik.iterations <= iterations
    expect_finite(robot.tip_position(q), (3,), "tip_position(solve_to q)")  # q is inside the chart


@given(q0=st.lists(any_float(), min_size=0, max_size=10), form=st.sampled_from(FORMS))
def test_solve_to_bad_start(q0, form):
    robot = pyccr.paper_robot()
    solver = pyccr.Solver(robot)
    ok, result = outcome(lambda: solver.solve_to([0.6, 0.6, 0.3], as_input(q0, form)))
    if len(q0) != robot.dof or form == "object" or not all(math.isfinite(x) for x in q0):
        assert not ok
    if ok:
        expect_finite(result.q, (robot.dof,), "solve_to q")


# ---------------------------------------------------------------------------
# Former known gaps (docs/robustness.md): each example now gets CcrError or a finite answer.

def test_subnormal_kappa_jacobian_is_refused():
    """The paper chart's kappa column beta/kappa^2 would overflow at a subnormal kappa."""
    with pytest.raises(pyccr.CcrError, match=r"q: section 1 has kappa = 1e-310.*overflows"):
        pyccr.paper_robot().tip_jacobian(np.array([1e-310, 3e-311, 0.1] * 3))


def test_overflowing_lengths_are_refused():
    with pytest.raises(pyccr.CcrError, match=r"robot.lengths\[1\].*at most 1.67e299 m"):
        pyccr.Robot([1e308] * 3, chart="inextensible")
    assert np.all(np.isfinite(pyccr.Robot([1e299] * 3, chart="inextensible").tip_jacobian([0.1, 0.0] * 3)))


def test_overflowing_arc_lengths_are_refused():
    robot = pyccr.Robot([0.3, 0.3], chart="exponential_extensible")
    with pytest.raises(pyccr.CcrError, match=r"arc length s = 1e\+308 m; it must be below 1.67e299 m"):
        robot.tip_position([0.1, 0.1, 1e308] * 2)
    assert np.all(np.isfinite(robot.tip_jacobian([0.1, 0.1, 1e299] * 2)))


@pytest.mark.parametrize("chart, q", [("exponential", [0.0, 1e300]), ("exponential_extensible", [1e155, 0.0, 0.3])])
def test_exponential_huge_bend_is_refused(chart, q):
    with pytest.raises(pyccr.CcrError, match=r"s \(u\^2 \+ v\^2\), must be finite"):
        pyccr.Robot([0.3], chart=chart).tip_position(q)


def test_solve_to_far_target_error_is_finite():
    robot = pyccr.paper_robot()
    ik = pyccr.Solver(robot, ik_max_iterations=3).solve_to([0.0, 0.0, 1e300], np.array([1.0, 0.3, 0.0] * 3))
    assert ik.status == pyccr.Status.unreachable
    assert ik.error == pytest.approx(1e300, rel=1e-6)


@pytest.mark.parametrize("value", [2 ** 31, -(2 ** 31) - 1, 2 ** 64])
def test_solver_int_option_range(value):
    """Fixed gap: integer options outside the C int range raise CcrError (no longer RuntimeError)."""
    with pytest.raises(pyccr.CcrError, match="outside the range of a C int"):
        pyccr.Solver(pyccr.paper_robot(), ik_max_iterations=value)
