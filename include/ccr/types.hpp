#pragma once
/// \file types.hpp
/// Size helpers and the small Eigen types shared by the library.
///
/// Every chain type is templated on the scalar S and the number of sections N;
/// N = ccr::Dynamic (Eigen::Dynamic) means "set at run time". For fixed N all
/// storage is inline (no heap); the joint count, which depends on the chart
/// (2 or 3 variables per section), is a run-time size inside fixed capacity.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <type_traits>
#include <vector>

#include "ccr/detail/config.hpp"

namespace ccr {

/// Marks a size chosen at run time.
inline constexpr int Dynamic = Eigen::Dynamic;

/// k * n, staying Dynamic when n is.
constexpr int times(int k, int n) { return n == Dynamic ? Dynamic : k * n; }

/// Cables a fixed-N model can hold, per section on average (use N = Dynamic for more).
inline constexpr int kMaxCablesPerSection = 4;

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S>
using Mat4 = Eigen::Matrix<S, 4, 4>;
/// A 3-vector padded with a fourth component 0, so that it fills whole SIMD registers.
template <typename S>
using Vec4 = Eigen::Matrix<S, 4, 1>;
/// Dynamic column vector (inputs are taken as Eigen::Ref of this).
template <typename S>
using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
/// Dynamic matrix.
template <typename S>
using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// One value per section.
template <typename S, int N>
using SectionVector = Eigen::Matrix<S, N, 1>;
/// Joint vector q of a chain: 2 or 3 entries per section, capacity 3 N.
template <typename S, int N>
using JointVector = Eigen::Matrix<S, Eigen::Dynamic, 1, Eigen::ColMajor, times(3, N), 1>;
/// 3 x m Jacobian of a tip quantity with respect to q.
template <typename S, int N>
using TipJacobian = Eigen::Matrix<S, 3, Eigen::Dynamic, Eigen::ColMajor, 3, times(3, N)>;
/// One value per cable.
template <typename S, int N>
using CableVector = Eigen::Matrix<S, Eigen::Dynamic, 1, Eigen::ColMajor, times(kMaxCablesPerSection, N), 1>;
/// Cable Jacobian J_l_q: cables x m.
template <typename S, int N>
using CableJacobian = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                    times(kMaxCablesPerSection, N), times(3, N)>;

/// Per-section records: std::array for fixed N, std::vector (sized at construction) for Dynamic.
template <typename T, int N>
using SectionArray = std::conditional_t<N == Dynamic, std::vector<T>, std::array<T, (N == Dynamic ? 1 : N)>>;

namespace detail {
/// Sizes a SectionArray: a no-op for std::array.
template <typename T, std::size_t K>
void resize(std::array<T, K>&, int) {}
template <typename T>
void resize(std::vector<T>& v, int n) {
  v.resize(static_cast<std::size_t>(n));
}

/// True when every entry of x is finite, with no branch per entry: x * 0 is 0 for a
/// finite entry and NaN for an infinite or NaN one.
template <typename Derived>
CCR_ALWAYS_INLINE bool all_finite(const Eigen::DenseBase<Derived>& x) {
  using Scalar = typename Derived::Scalar;
  return (x.derived().array() * Scalar(0)).sum() == Scalar(0);
}
}  // namespace detail

}  // namespace ccr
