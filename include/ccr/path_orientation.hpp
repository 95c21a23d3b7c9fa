#pragma once
/// \file path_orientation.hpp
/// A desired tool orientation per path point, for the direction and pose tasks: a unit
/// direction (the tool z axis) or a rotation (a unit quaternion) at each waypoint or
/// sample, joined by slerp (spherical linear interpolation: the shortest great-circle arc,
/// travelled at a speed proportional to du/dt). The path types (paths.hpp) hold one
/// OrientationTrack and give its interpolation parameter u and du/dt; evaluating allocates
/// nothing and throws nothing.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ccr/types.hpp"
#include "ccr/validation.hpp"

namespace ccr {

/// The desired orientation at one instant (world frame).
template <typename S>
struct OrientationPoint {
  Vec3<S> direction = Vec3<S>::UnitZ();        ///< desired tool z axis (unit), direction task
  Vec3<S> direction_rate = Vec3<S>::Zero();    ///< its time derivative [1/s]
  Mat3<S> rotation = Mat3<S>::Identity();      ///< desired tool rotation, pose task
  Vec3<S> angular_velocity = Vec3<S>::Zero();  ///< of the desired rotation [rad/s]
};

/// What a path's orientation track gives.
enum class OrientationKind {
  none,       ///< no track: the solver's fixed target holds
  direction,  ///< a direction per point: the direction task can follow it, the pose task cannot
  rotation,   ///< a rotation per point: both orientation tasks can follow it
};

/// Neighbouring directions or rotations may be at most this far apart [rad] (179 degrees):
/// slerp between antipodal ones has no unique arc.
template <typename S>
constexpr S kMaxSlerpAngle = S(179.0 * 3.14159265358979323846 / 180.0);

/// Tolerance on |direction| - 1 and |quaternion| - 1 of the stored values.
template <typename S>
constexpr S kUnitTolerance = S(1e-6);

/// Scenario files and pyccr accept typed directions and quaternions whose norm is within
/// this of 1 (e.g. [0.7071, 0, 0.7071]) and store them normalised.
inline constexpr double kTypedUnitTolerance = 1e-3;

namespace detail {

/// Slerp from unit a to unit b at u in [0, 1]: z = (sin((1 - u) W) a + sin(u W) b) / sin W,
/// W the angle between them, and its rate z_dot = W du_dt (n x z), n = a x b / |a x b|.
/// u = 0 gives a and u = 1 gives b exactly; for W below 1e-9 rad, the normalised chord.
template <typename S>
void slerp_direction(const Vec3<S>& a, const Vec3<S>& b, S u, S du_dt, Vec3<S>& z, Vec3<S>& z_dot) noexcept {
  using std::atan2;
  using std::sin;
  const Vec3<S> c = a.cross(b);
  const S sin_w = c.norm();
  const S w = atan2(sin_w, a.dot(b));
  if (!(w > S(1e-9))) {
    z = ((S(1) - u) * a + u * b).normalized();
    z_dot = du_dt * (b - a);
    return;
  }
  const S inv = S(1) / sin(w);
  z = (sin((S(1) - u) * w) * inv) * a + (sin(u * w) * inv) * b;
  z_dot = (w * du_dt / sin_w) * c.cross(z);
}

/// Slerp from unit quaternion a to b (the shorter way, b or -b) at u: R(u) = exp(u theta n) R_a
/// with exp(theta n) = R_b R_a^T, and the world angular velocity omega = theta du_dt n.
template <typename S>
void slerp_rotation(const Eigen::Quaternion<S>& a, Eigen::Quaternion<S> b, S u, S du_dt, Mat3<S>& R,
                    Vec3<S>& omega) noexcept {
  using std::atan2;
  using std::cos;
  using std::sin;
  if (a.dot(b) < S(0)) b.coeffs() = -b.coeffs();
  const Eigen::Quaternion<S> r = b * a.conjugate();  // world-frame rotation from a to b
  const S s = r.vec().norm();
  const S half = atan2(s, r.w());  // theta / 2
  if (!(half > S(5e-10))) {
    Eigen::Quaternion<S> q;
    q.coeffs() = (S(1) - u) * a.coeffs() + u * b.coeffs();
    R = q.normalized().toRotationMatrix();
    omega = (S(2) * du_dt) * r.vec();
    return;
  }
  const Vec3<S> n = r.vec() / s;
  const S uh = u * half;
  Eigen::Quaternion<S> step;
  step.w() = cos(uh);
  step.vec() = sin(uh) * n;
  R = (step * a).toRotationMatrix();
  omega = (S(2) * half * du_dt) * n;
}

}  // namespace detail

/// A desired orientation at every point of a path: none (the solver's fixed target), a
/// direction per point, or a rotation per point (not both).
template <typename S>
struct OrientationTrack {
  std::vector<Vec3<S>> directions;              ///< unit tool z axis per point (world)
  std::vector<Eigen::Quaternion<S>> rotations;  ///< unit quaternion per point (world from tool)

  bool empty() const noexcept { return directions.empty() && rotations.empty(); }
  /// What the track holds.
  OrientationKind kind() const noexcept {
    return !directions.empty() ? OrientationKind::direction
                               : (!rotations.empty() ? OrientationKind::rotation : OrientationKind::none);
  }

  /// The orientation between points k and k + 1 at u (du_dt [1/s]), into out. A direction
  /// track fills direction and its rate; a rotation track fills rotation, angular_velocity and
  /// (its z column) direction and its rate. Returns what it filled (none: out untouched).
  OrientationKind at(std::size_t k, S u, S du_dt, OrientationPoint<S>& out) const noexcept {
    if (!directions.empty()) {
      detail::slerp_direction(directions[k], directions[k + 1], u, du_dt, out.direction, out.direction_rate);
      return OrientationKind::direction;
    }
    if (rotations.empty()) return OrientationKind::none;
    detail::slerp_rotation(rotations[k], rotations[k + 1], u, du_dt, out.rotation, out.angular_velocity);
    out.direction = out.rotation.col(2);
    out.direction_rate = out.angular_velocity.cross(out.direction);
    return OrientationKind::rotation;
  }
};

namespace detail {

/// The rules of a track on a path of `points` points ("path.directions" / "path.rotations",
/// element index from 1): one per point, unit (to kUnitTolerance), neighbours at most
/// kMaxSlerpAngle apart, not both kinds.
template <typename S>
BuildResult check_orientation_track(const OrientationTrack<S>& track, std::size_t points, const char* kind) {
  using std::abs;
  using std::atan2;
  const auto bad = [kind](const char* member, int index, const std::string& rule) {
    return violation_worded({std::string("path.") + member, index, ""}, rule, std::string("path (") + kind + "): " + rule);
  };
  if (!track.directions.empty() && !track.rotations.empty())
    return bad("rotations", 0, "give directions or rotations, not both");
  const bool dirs = !track.directions.empty();
  const char* member = dirs ? "directions" : "rotations";
  const std::size_t count = dirs ? track.directions.size() : track.rotations.size();
  if (count == 0) return {};
  if (count != points)
    return bad(member, 0, std::to_string(count) + " " + member + " but " + std::to_string(points) + " points (one per point)");
  const S max_deg = kMaxSlerpAngle<S> * S(180) / S(3.14159265358979323846);
  for (std::size_t k = 0; k < count; ++k) {
    const int at = static_cast<int>(k) + 1;
    const S norm = dirs ? track.directions[k].norm() : track.rotations[k].norm();
    const bool finite = dirs ? track.directions[k].allFinite() : track.rotations[k].coeffs().allFinite();
    if (!finite || !(abs(norm - S(1)) <= kUnitTolerance<S>))
      return bad(member, at, std::string(dirs ? "direction " : "rotation ") + std::to_string(at) +
                                 (dirs ? " must be a unit vector" : " must be a unit quaternion [w, x, y, z]") +
                                 " (norm " + num(norm) + ")");
    if (k == 0) continue;
    S angle;
    if (dirs) {
      const Vec3<S>& a = track.directions[k - 1];
      const Vec3<S>& b = track.directions[k];
      angle = atan2(a.cross(b).norm(), a.dot(b));
    } else {
      const Eigen::Quaternion<S> r = track.rotations[k] * track.rotations[k - 1].conjugate();
      angle = S(2) * atan2(r.vec().norm(), abs(r.w()));
    }
    if (!(angle <= kMaxSlerpAngle<S>))
      return bad(member, at,
                 std::string(dirs ? "directions " : "rotations ") + std::to_string(at - 1) + " and " +
                     std::to_string(at) + " are " + num(angle * S(180) / S(3.14159265358979323846)) +
                     " degrees apart; neighbours must be at most " + num(max_deg) +
                     " degrees apart (slerp between antipodal " + (dirs ? "directions" : "rotations") +
                     " has no unique arc): add a point between them");
  }
  return {};
}

}  // namespace detail

}  // namespace ccr
