#pragma once
/// \file paths.hpp
/// Desired tip paths as value types with analytic position x_d(t) [m] and velocity
/// xd_dot(t) [m/s] in the world frame; waypoints and samples may also carry a desired tool
/// direction or rotation per point (path_orientation.hpp), evaluate_orientation(). Evaluating
/// a built-in path allocates nothing and makes no virtual call; the paths that hold samples
/// allocate at construction only.

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "ccr/detail/sincos.hpp"
#include "ccr/model.hpp"
#include "ccr/path_orientation.hpp"
#include "ccr/types.hpp"

namespace ccr {

/// Desired tip position [m] and velocity [m/s] at one instant.
template <typename S>
struct PathPoint {
  Vec3<S> position = Vec3<S>::Zero();
  Vec3<S> velocity = Vec3<S>::Zero();
};

/// The paper's eq. (24): x = 0.6 + 0.2 sin t, y = 0.1 + 0.5 cos t, z = 0.4 - 0.1 cos t [m], t [s].
template <typename S>
struct PaperPath {
  // Inlined into the step that evaluates it three times (GCC stopped doing so by itself when
  // the step grew: 14 instructions a step, docs/benchmarks.md).
  CCR_ALWAYS_INLINE PathPoint<S> operator()(S t) const {
    S st, ct;
    detail::sincos(t, st, ct);
    return {Vec3<S>(S(0.6) + S(0.2) * st, S(0.1) + S(0.5) * ct, S(0.4) - S(0.1) * ct),
            Vec3<S>(S(0.2) * ct, S(-0.5) * st, S(0.1) * st)};
  }
};

/// A circle: centre + radius (cos(phase + omega t) e1 + sin(phase + omega t) e2),
/// e1, e2 orthonormal [m], omega [rad/s].
template <typename S>
struct CirclePath {
  Vec3<S> center = Vec3<S>::Zero();
  Vec3<S> e1 = Vec3<S>::UnitX();
  Vec3<S> e2 = Vec3<S>::UnitY();
  S radius = S(0.1);
  S omega = S(1);
  S phase = S(0);
  PathPoint<S> operator()(S t) const {
    S s, c;
    detail::sincos(phase + omega * t, s, c);
    return {center + radius * (c * e1 + s * e2), radius * omega * (-s * e1 + c * e2)};
  }
};

namespace detail {
/// Rest-to-rest quintic timing: tau in [0,1] -> (shape 10 tau^3 - 15 tau^4 + 6 tau^5, its d/dtau).
template <typename S>
void quintic(S tau, S& value, S& slope) {
  tau = std::min(std::max(tau, S(0)), S(1));
  const S t2 = tau * tau, t3 = t2 * tau;
  value = t3 * (S(10) - S(15) * tau + S(6) * t2);
  slope = S(30) * t2 * (S(1) - S(2) * tau + t2);
}

/// Index k of the segment [times[k], times[k+1]] holding t (clamped to the ends).
template <typename S>
std::size_t segment(const std::vector<S>& times, S t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times.begin());
  return k == 0 ? 0 : std::min(k - 1, times.size() - 2);
}
}  // namespace detail

/// A straight line from start to end over [t0, t0 + duration] with rest-to-rest
/// quintic timing; it holds still before and after.
template <typename S>
struct LinePath {
  Vec3<S> start = Vec3<S>::Zero();
  Vec3<S> end = Vec3<S>::Zero();
  S t0 = S(0);
  S duration = S(1);  ///< [s], > 0
  PathPoint<S> operator()(S t) const {
    S value, slope;
    detail::quintic((t - t0) / duration, value, slope);
    const bool moving = t > t0 && t < t0 + duration;
    return {start + value * (end - start), moving ? Vec3<S>((slope / duration) * (end - start)) : Vec3<S>::Zero()};
  }
};

/// Waypoints p_k reached at times t_k (strictly increasing), joined by straight
/// segments with rest-to-rest quintic timing (the tip stops at every waypoint). An
/// orientation per waypoint, if given, is slerped with the same timing (it stops too).
template <typename S>
struct WaypointPath {
  using Scalar = S;
  std::vector<S> times;           ///< t_k [s], at least 2, strictly increasing
  std::vector<Vec3<S>> points;    ///< p_k [m], one per time
  OrientationTrack<S> orientation{};  ///< none, or a direction or rotation per waypoint
  PathPoint<S> operator()(S t) const {
    const std::size_t k = detail::segment(times, t);
    LinePath<S> line{points[k], points[k + 1], times[k], times[k + 1] - times[k]};
    return line(t);
  }
  /// The desired orientation at t: slerp at u = the quintic shape of (t - t_k) / (t_{k+1} - t_k).
  /// none (out untouched) without an orientation track.
  OrientationKind orientation_at(S t, OrientationPoint<S>& out) const noexcept {
    if (orientation.empty()) return OrientationKind::none;
    const std::size_t k = detail::segment(times, t);
    const S h = times[k + 1] - times[k];
    S u, slope;
    detail::quintic((t - times[k]) / h, u, slope);
    return orientation.at(k, u, slope / h, out);
  }
};

/// Sampled positions p_k at times t_k (strictly increasing, at least 2), interpolated by
/// a C1 cubic Hermite spline with finite-difference (Catmull-Rom) tangents; clamped at the ends.
/// An orientation per sample, if given, is slerped linearly in time (constant angular speed
/// within each interval).
template <typename S>
struct SampledPath {
  using Scalar = S;
  std::vector<S> times;         ///< t_k [s]
  std::vector<Vec3<S>> points;  ///< p_k [m]
  OrientationTrack<S> orientation{};  ///< none, or a direction or rotation per sample
  /// The desired orientation at t: slerp at u = (t - t_k) / (t_{k+1} - t_k), clamped at the
  /// ends (rate 0 there). none (out untouched) without an orientation track.
  OrientationKind orientation_at(S t, OrientationPoint<S>& out) const noexcept {
    if (orientation.empty()) return OrientationKind::none;
    const std::size_t k = detail::segment(times, t);
    const S h = times[k + 1] - times[k];
    const bool inside = t > times.front() && t < times.back();
    const S u = std::min(std::max((t - times[k]) / h, S(0)), S(1));
    return orientation.at(k, u, inside ? S(1) / h : S(0), out);
  }
  PathPoint<S> operator()(S t) const {
    const std::size_t k = detail::segment(times, t);
    const S h = times[k + 1] - times[k];
    if (t <= times.front()) return {points.front(), Vec3<S>::Zero()};
    if (t >= times.back()) return {points.back(), Vec3<S>::Zero()};
    const Vec3<S> m0 = tangent(k), m1 = tangent(k + 1);
    const S x = (t - times[k]) / h, x2 = x * x, x3 = x2 * x;
    const Vec3<S> p = (S(2) * x3 - S(3) * x2 + S(1)) * points[k] + (x3 - S(2) * x2 + x) * h * m0 +
                      (S(-2) * x3 + S(3) * x2) * points[k + 1] + (x3 - x2) * h * m1;
    const Vec3<S> dp = ((S(6) * x2 - S(6) * x) * points[k] + (S(3) * x2 - S(4) * x + S(1)) * h * m0 +
                        (S(-6) * x2 + S(6) * x) * points[k + 1] + (S(3) * x2 - S(2) * x) * h * m1) /
                       h;
    return {p, dp};
  }

 private:
  /// Tangent at sample k [m/s]: central difference inside, one-sided at the ends.
  Vec3<S> tangent(std::size_t k) const {
    const std::size_t a = k == 0 ? 0 : k - 1;
    const std::size_t b = std::min(k + 1, times.size() - 1);
    return (points[b] - points[a]) / (times[b] - times[a]);
  }
};

/// Any built-in path, chosen at run time (scenario files, Python): dispatch by std::visit, no virtual call.
template <typename S>
using AnyPath = std::variant<PaperPath<S>, CirclePath<S>, LinePath<S>, WaypointPath<S>, SampledPath<S>>;

/// Evaluates a path: a callable returning PathPoint, or an AnyPath.
template <typename S, typename Path>
CCR_ALWAYS_INLINE PathPoint<S> evaluate_path(const Path& path, S t) {
  return path(t);
}
template <typename S>
PathPoint<S> evaluate_path(const AnyPath<S>& path, S t) {
  return std::visit([t](const auto& p) { return p(t); }, path);
}

namespace detail {
/// Whether a path type has orientation_at(t, OrientationPoint&) (waypoints, samples, or a
/// user's path type that gives an orientation).
template <typename Path, typename = void>
struct has_orientation_track : std::false_type {};
template <typename Path>
struct has_orientation_track<
    Path, std::void_t<decltype(std::declval<const Path&>().orientation_at(
              std::declval<typename Path::Scalar>(), std::declval<OrientationPoint<typename Path::Scalar>&>()))>>
    : std::true_type {};
}  // namespace detail

/// The desired orientation of a path at t into out, and what it gave: none for a path
/// without an orientation track (out untouched: the caller's fixed target holds), direction
/// or rotation for a waypoint or sampled path that carries one. Allocates nothing, throws nothing.
template <typename S, typename Path>
OrientationKind evaluate_orientation(const Path& path, S t, OrientationPoint<S>& out) noexcept {
  if constexpr (detail::has_orientation_track<Path>::value) {
    return path.orientation_at(t, out);
  } else {
    return OrientationKind::none;
  }
}
template <typename S>
OrientationKind evaluate_orientation(const AnyPath<S>& path, S t, OrientationPoint<S>& out) noexcept {
  return std::visit([&](const auto& p) { return evaluate_orientation(p, t, out); }, path);
}

/// What a built-in path's orientation track holds (none for the paths without one). Set-up:
/// to check that a task can follow it (a pose task needs rotations).
template <typename S>
OrientationKind orientation_kind(const AnyPath<S>& path) noexcept {
  return std::visit(
      [](const auto& p) {
        if constexpr (std::is_same_v<std::decay_t<decltype(p)>, WaypointPath<S>> ||
                      std::is_same_v<std::decay_t<decltype(p)>, SampledPath<S>>) {
          return p.orientation.kind();
        } else {
          return OrientationKind::none;
        }
      },
      path);
}

namespace detail {
/// A path rule broken: field path.<member> (element index from 1, or 0), the message
/// "path (<kind>): <rule>".
inline BuildResult path_violation(const char* kind, const char* member, int index, const std::string& rule) {
  return violation_worded({std::string("path.") + member, index, ""}, rule,
                          std::string("path (") + kind + "): " + rule);
}

template <typename S>
BuildResult check_samples(const std::vector<S>& times, std::size_t points, const char* kind) {
  if (times.size() < 2) return path_violation(kind, "times", 0, "at least 2 samples are required");
  if (times.size() != points)
    return path_violation(kind, "points", 0,
                          std::to_string(times.size()) + " times but " + std::to_string(points) + " points");
  for (std::size_t k = 0; k < times.size(); ++k) {
    const int at = static_cast<int>(k) + 1;
    if (!std::isfinite(times[k])) return path_violation(kind, "times", at, "time " + std::to_string(at) + " is not finite");
    if (k > 0 && !(times[k] > times[k - 1]))
      return path_violation(kind, "times", at, "times must increase strictly (time " + std::to_string(at) + ")");
  }
  return {};
}
}  // namespace detail

/// Set-up check of a path's parameters (finite values, orthonormal circle axes,
/// positive durations, strictly increasing sample times, the orientation track's rules:
/// detail::check_orientation_track). Never throws.
template <typename S>
BuildResult check_path(const AnyPath<S>& path) {
  using detail::path_violation;
  struct Visitor {
    BuildResult operator()(const PaperPath<S>&) const { return {}; }
    BuildResult operator()(const CirclePath<S>& c) const {
      if (!c.center.allFinite() || !std::isfinite(c.radius) || !std::isfinite(c.omega) || !std::isfinite(c.phase))
        return path_violation("circle", "center", 0, "center, radius, omega and phase must be finite");
      if (!(c.radius > S(0))) return path_violation("circle", "radius", 0, "radius must be > 0 m");
      const S tol = S(1e-6);
      if (!c.e1.allFinite() || !c.e2.allFinite() || std::abs(c.e1.norm() - S(1)) > tol ||
          std::abs(c.e2.norm() - S(1)) > tol || std::abs(c.e1.dot(c.e2)) > tol)
        return path_violation("circle", "e1", 0, "axes e1 and e2 must be orthonormal");
      return {};
    }
    BuildResult operator()(const LinePath<S>& l) const {
      if (!l.start.allFinite() || !l.end.allFinite() || !std::isfinite(l.t0))
        return path_violation("line", "start", 0, "start, end and t0 must be finite");
      if (!std::isfinite(l.duration) || !(l.duration > S(0)))
        return path_violation("line", "duration", 0, "duration must be > 0 s");
      return {};
    }
    BuildResult operator()(const WaypointPath<S>& w) const {
      for (std::size_t k = 0; k < w.points.size(); ++k)
        if (!w.points[k].allFinite())
          return path_violation("waypoints", "points", static_cast<int>(k) + 1, "points must be finite");
      const BuildResult r = detail::check_samples(w.times, w.points.size(), "waypoints");
      return r.status != Status::ok ? r : detail::check_orientation_track(w.orientation, w.points.size(), "waypoints");
    }
    BuildResult operator()(const SampledPath<S>& w) const {
      for (std::size_t k = 0; k < w.points.size(); ++k)
        if (!w.points[k].allFinite())
          return path_violation("samples", "points", static_cast<int>(k) + 1, "points must be finite");
      const BuildResult r = detail::check_samples(w.times, w.points.size(), "samples");
      return r.status != Status::ok ? r : detail::check_orientation_track(w.orientation, w.points.size(), "samples");
    }
  };
  return std::visit(Visitor{}, path);
}

}  // namespace ccr
