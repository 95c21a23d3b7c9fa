#pragma once
/// \file batch/lanes.hpp
/// A packet of W values of one scalar type, computed lane by lane: the scalar of the batch
/// kernels (batch/batch.hpp), which run the per-step kinematics unchanged on W
/// configurations at once (one per lane, structure of arrays). Every operation is a loop
/// over the lanes that GCC and Clang vectorise at -O3; comparisons give a LaneMask, and the
/// kernels' choices (detail/lanewise.hpp) are overloaded here to act per lane. Eigen sees
/// Lanes as a real scalar (Eigen::NumTraits below), so Eigen::Matrix<Lanes<double, 4>, 4, 1>
/// holds four padded 3-vectors, one per configuration.
///
/// Lanes are independent: a NaN or an invalid configuration in one lane changes no other
/// lane's value or status.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <Eigen/Core>

#include "ccr/detail/config.hpp"
#include "ccr/detail/lanewise.hpp"
#include "ccr/detail/sincos.hpp"
#include "ccr/status.hpp"

namespace ccr {

/// Lanes per packet of the batch kernels: 4 doubles (two SSE2 registers, one AVX register).
inline constexpr int kBatchLanes = 4;

/// One truth value per lane, stored as an integer of the lanes' width (all bits set or none),
/// as SIMD comparisons give them.
template <typename T, int W>
struct LaneMask {
  using Bits = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;
  alignas(sizeof(T) * W) Bits m[W];
  /// Lane i's value.
  bool operator[](int i) const { return m[i] != 0; }
};

/// W values of T, one per lane.
template <typename T, int W>
struct Lanes {
  static_assert(W >= 1 && (W & (W - 1)) == 0, "the lane count is a power of two");
  using Scalar = T;
  static constexpr int kWidth = W;
  alignas(sizeof(T) * W) T v[W];

  Lanes() = default;
  /// Every lane x (implicit, so that S(0) and mixed expressions read as for a scalar).
  CCR_ALWAYS_INLINE Lanes(T x) {  // NOLINT(google-explicit-constructor)
    for (int i = 0; i < W; ++i) v[i] = x;
  }
  CCR_ALWAYS_INLINE T& operator[](int i) { return v[i]; }
  CCR_ALWAYS_INLINE const T& operator[](int i) const { return v[i]; }

#define CCR_LANES_ASSIGN(op)                                          \
  CCR_ALWAYS_INLINE Lanes& operator op(const Lanes& o) {              \
    for (int i = 0; i < W; ++i) v[i] op o.v[i];                        \
    return *this;                                                     \
  }
  CCR_LANES_ASSIGN(+=)
  CCR_LANES_ASSIGN(-=)
  CCR_LANES_ASSIGN(*=)
  CCR_LANES_ASSIGN(/=)
#undef CCR_LANES_ASSIGN
};

#define CCR_LANES_BINARY(op)                                                                     \
  template <typename T, int W>                                                                   \
  CCR_ALWAYS_INLINE Lanes<T, W> operator op(const Lanes<T, W>& a, const Lanes<T, W>& b) {        \
    Lanes<T, W> r;                                                                               \
    for (int i = 0; i < W; ++i) r.v[i] = a.v[i] op b.v[i];                                       \
    return r;                                                                                    \
  }                                                                                              \
  template <typename T, int W>                                                                   \
  CCR_ALWAYS_INLINE Lanes<T, W> operator op(const Lanes<T, W>& a, const T& b) {                  \
    return a op Lanes<T, W>(b);                                                                  \
  }                                                                                              \
  template <typename T, int W>                                                                   \
  CCR_ALWAYS_INLINE Lanes<T, W> operator op(const T& a, const Lanes<T, W>& b) {                  \
    return Lanes<T, W>(a) op b;                                                                  \
  }
CCR_LANES_BINARY(+)
CCR_LANES_BINARY(-)
CCR_LANES_BINARY(*)
CCR_LANES_BINARY(/)
#undef CCR_LANES_BINARY

template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> operator-(const Lanes<T, W>& a) {
  Lanes<T, W> r;
  for (int i = 0; i < W; ++i) r.v[i] = -a.v[i];
  return r;
}

#define CCR_LANES_COMPARE(op)                                                                     \
  template <typename T, int W>                                                                    \
  CCR_ALWAYS_INLINE LaneMask<T, W> operator op(const Lanes<T, W>& a, const Lanes<T, W>& b) {      \
    LaneMask<T, W> r;                                                                             \
    for (int i = 0; i < W; ++i) r.m[i] = a.v[i] op b.v[i] ? -1 : 0;                               \
    return r;                                                                                     \
  }                                                                                               \
  template <typename T, int W>                                                                    \
  CCR_ALWAYS_INLINE LaneMask<T, W> operator op(const Lanes<T, W>& a, const T& b) {                \
    return a op Lanes<T, W>(b);                                                                   \
  }
CCR_LANES_COMPARE(<)
CCR_LANES_COMPARE(<=)
CCR_LANES_COMPARE(>)
CCR_LANES_COMPARE(>=)
CCR_LANES_COMPARE(==)
CCR_LANES_COMPARE(!=)
#undef CCR_LANES_COMPARE

/// Lane-wise and, or, not of masks (both sides are evaluated).
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator&&(const LaneMask<T, W>& a, const LaneMask<T, W>& b) {
  LaneMask<T, W> r;
  for (int i = 0; i < W; ++i) r.m[i] = a.m[i] & b.m[i];
  return r;
}
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator||(const LaneMask<T, W>& a, const LaneMask<T, W>& b) {
  LaneMask<T, W> r;
  for (int i = 0; i < W; ++i) r.m[i] = a.m[i] | b.m[i];
  return r;
}
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator!(const LaneMask<T, W>& a) {
  LaneMask<T, W> r;
  for (int i = 0; i < W; ++i) r.m[i] = ~a.m[i];
  return r;
}

/// True if the mask holds in some lane / in every lane.
template <typename T, int W>
CCR_ALWAYS_INLINE bool any_lane(const LaneMask<T, W>& c) {
  typename LaneMask<T, W>::Bits acc = 0;
  for (int i = 0; i < W; ++i) acc |= c.m[i];
  return acc != 0;
}
template <typename T, int W>
CCR_ALWAYS_INLINE bool all_lanes(const LaneMask<T, W>& c) {
  typename LaneMask<T, W>::Bits acc = -1;
  for (int i = 0; i < W; ++i) acc &= c.m[i];
  return acc != 0;
}

/// a where c holds, else b, per lane.
template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> select(const LaneMask<T, W>& c, const Lanes<T, W>& a, const Lanes<T, W>& b) {
  Lanes<T, W> r;
  for (int i = 0; i < W; ++i) r.v[i] = c.m[i] ? a.v[i] : b.v[i];
  return r;
}

/// far() everywhere, then near() blended in where c holds, computed only if some lane needs it.
template <typename T, int W, typename Near, typename Far>
CCR_ALWAYS_INLINE auto blend_where(const LaneMask<T, W>& c, Near&& near, Far&& far) {
  auto r = far();
  if (any_lane(c)) r = select(c, near(), r);
  return r;
}

#define CCR_LANES_UNARY(name, expr)                             \
  template <typename T, int W>                                  \
  CCR_ALWAYS_INLINE Lanes<T, W> name(const Lanes<T, W>& a) {    \
    using std::name;                                            \
    Lanes<T, W> r;                                              \
    for (int i = 0; i < W; ++i) r.v[i] = expr;                  \
    return r;                                                   \
  }
CCR_LANES_UNARY(abs, a.v[i] < T(0) ? -a.v[i] : a.v[i])
CCR_LANES_UNARY(sqrt, sqrt(a.v[i]))
#undef CCR_LANES_UNARY

/// Finite lanes (x - x is 0 for a finite x and NaN otherwise).
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> isfinite(const Lanes<T, W>& a) {
  return (a - a) == Lanes<T, W>(T(0));
}

/// sin and cos of every lane. double: the kernel of detail/sincos.hpp on all lanes at once
/// (every lane reduced by pi/2, which is exact where |x| <= pi/4; the quadrant chosen per
/// lane by selects), lanes beyond its range by the library; other T: lane by lane.
template <typename T, int W>
CCR_ALWAYS_INLINE void sincos(const Lanes<T, W>& x, Lanes<T, W>& s, Lanes<T, W>& c) {
  if constexpr (std::is_same<T, double>::value) {
    using namespace detail::sincos_constants;
    bool beyond = false;
    for (int i = 0; i < W; ++i) {
      const double xi = x.v[i];
      beyond |= !(std::abs(xi) <= kLimit);
      // n = round(x 2/pi) by the 1.5 * 2^52 trick; the low bits of the rounded sum are n mod 4.
      const double shifted = xi * kTwoOverPi + kRound;
      const double n = shifted - kRound;
      std::int64_t bits;
      std::memcpy(&bits, &shifted, sizeof bits);
      const double r = (((xi - n * kPio2_1) - n * kPio2_2) - n * kPio2_3) - n * kPio2_3t;
      double ps, pc;
      const double z = r * r;
      detail::sincos_polynomials_scalar(z, ps, pc);
      const double hz = 0.5 * z;
      const double w = 1.0 - hz;
      const double ks = r + r * z * ps, kc = w + (((1.0 - w) - hz) + z * pc);
      // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for q = 0, 1, 2, 3.
      const std::int64_t q = bits & 3;
      const double sin_q = (q & 1) ? kc : ks, cos_q = (q & 1) ? ks : kc;
      s.v[i] = (q & 2) ? -sin_q : sin_q;
      c.v[i] = ((q + 1) & 2) ? -cos_q : cos_q;
    }
    if (beyond)
      for (int i = 0; i < W; ++i)
        if (!(std::abs(x.v[i]) <= kLimit)) {
          const detail::SinCos r = detail::sincos_libm(x.v[i]);
          s.v[i] = r.s;
          c.v[i] = r.c;
        }
  } else {
    for (int i = 0; i < W; ++i) detail::sincos(x.v[i], s.v[i], c.v[i]);
  }
}

template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> cos(const Lanes<T, W>& x) {
  Lanes<T, W> s, c;
  sincos(x, s, c);
  return c;
}

/// One Status per lane.
template <int W>
struct LaneStatus {
  Status s[W];
  LaneStatus() = default;
  /// Every lane `status`.
  CCR_ALWAYS_INLINE LaneStatus(Status status) {  // NOLINT(google-explicit-constructor)
    for (int i = 0; i < W; ++i) s[i] = status;
  }
  CCR_ALWAYS_INLINE Status operator[](int i) const { return s[i]; }
};

template <typename T, int W>
struct status_of<Lanes<T, W>> {
  using type = LaneStatus<W>;
};

/// The more severe status of each lane.
template <int W>
CCR_ALWAYS_INLINE LaneStatus<W> worst(const LaneStatus<W>& a, const LaneStatus<W>& b) {
  LaneStatus<W> r;
  for (int i = 0; i < W; ++i) r.s[i] = worst(a.s[i], b.s[i]);
  return r;
}

template <typename T, int W>
CCR_ALWAYS_INLINE LaneStatus<W> section_status(const LaneMask<T, W>& valid) {
  LaneStatus<W> r;
  for (int i = 0; i < W; ++i) r.s[i] = section_status(valid[i]);
  return r;
}
template <typename T, int W>
CCR_ALWAYS_INLINE LaneStatus<W> section_status(const LaneMask<T, W>& valid, const LaneMask<T, W>& near) {
  LaneStatus<W> r;
  for (int i = 0; i < W; ++i) r.s[i] = section_status(valid[i], near[i]);
  return r;
}

template <typename T, int W>
CCR_ALWAYS_INLINE LaneStatus<W> worst_where(const LaneStatus<W>& status, const LaneMask<T, W>& cond, Status flag) {
  LaneStatus<W> r;
  for (int i = 0; i < W; ++i) r.s[i] = worst_where(status.s[i], cond[i], flag);
  return r;
}

template <int W>
CCR_ALWAYS_INLINE bool all_invalid(const LaneStatus<W>& status) {
  bool all = true;
  for (int i = 0; i < W; ++i) all = all && status.s[i] == Status::invalid_input;
  return all;
}

}  // namespace ccr

namespace Eigen {

/// Lanes as a real scalar for Eigen (its precision is the lanes' scalar's).
template <typename T, int W>
struct NumTraits<ccr::Lanes<T, W>> : NumTraits<T> {
  using Real = ccr::Lanes<T, W>;
  using NonInteger = ccr::Lanes<T, W>;
  using Literal = ccr::Lanes<T, W>;
  using Nested = ccr::Lanes<T, W>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = W,
    AddCost = W,
    MulCost = W,
  };
  static Real epsilon() { return Real(NumTraits<T>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<T>::dummy_precision()); }
  static Real highest() { return Real(NumTraits<T>::highest()); }
  static Real lowest() { return Real(NumTraits<T>::lowest()); }
  static Real infinity() { return Real(NumTraits<T>::infinity()); }
  static Real quiet_NaN() { return Real(NumTraits<T>::quiet_NaN()); }
};

}  // namespace Eigen
