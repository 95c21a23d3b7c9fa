// Frames and elementary rotations shared by the test references
// (references.hpp, cable_reference.hpp). Plain Eigen, nothing from ccr.
#ifndef CCR_TEST_FRAMES_HPP
#define CCR_TEST_FRAMES_HPP

#include <Eigen/Core>

#include <cmath>

namespace ccr_test {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

/// A frame: rotation (world from disk) and origin [m].
struct Frame {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};

/// Rotation by a [rad] about the x axis.
inline Mat3 rot_x(double a) {
  Mat3 m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
/// Rotation by a [rad] about the y axis: the paper's T_iy (eq. 7).
inline Mat3 rot_y(double a) {
  Mat3 m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
/// Rotation by a [rad] about the z axis: the paper's T_i (eqs. 4, 6).
inline Mat3 rot_z(double a) {
  Mat3 m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

}  // namespace ccr_test

#endif  // CCR_TEST_FRAMES_HPP
