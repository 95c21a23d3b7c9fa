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
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "ccr/detail/config.hpp"
#include "ccr/detail/lanewise.hpp"
#include "ccr/detail/sincos.hpp"
#include "ccr/status.hpp"

// A baseline build's AVX2 variant (batch/isa.hpp) has packets of 32 bytes, which GCC and
// Clang warn are passed differently with and without AVX wherever a function returns one.
// Every function here is inlined into the kernel that uses it (the AVX2 kernel is always
// flattened; tests/isa/avx2_calls.py checks it), so no call passes a packet from code of one
// variant to code of the other.
#if defined(__GNUC__)  // (GCC and Clang)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace ccr {

/// Lanes per packet of the batch kernels in the build's own flags: as many doubles as one
/// SIMD register holds (2 with SSE2, the x86-64 baseline; 4 with AVX): wider packets than
/// the registers only spill. (A baseline x86-64 build also has a variant of 4 lanes for
/// AVX2, chosen at run time: batch/isa.hpp.)
#if defined(__AVX__)
inline constexpr int kBatchLanes = 4;
#else
inline constexpr int kBatchLanes = 2;
#endif

// CCR_LANES_NATIVE: the lanes are a GCC/Clang vector type, so that every operation is one
// SIMD operation per register whatever the inliner makes of the code around it (loops over
// the lanes are vectorised only where the compiler's SLP pass sees them whole, which in a
// kernel of several hundred operations it often does not). Elsewhere: plain loops.
#if defined(__GNUC__) || defined(__clang__)
#define CCR_LANES_NATIVE 1
#endif

namespace detail {
/// The alignment of a packet of `bytes`: its size, at most what Eigen's heap allocations
/// guarantee in this build (EIGEN_MAX_ALIGN_BYTES: 16 with SSE2, 32 with AVX), so that a
/// packet in a Dynamic-size Eigen matrix is as aligned as its type says. A packet of 4
/// doubles in a baseline build (the AVX2 variant, batch/isa.hpp) is so aligned to 16 in
/// the code of both variants: the two see one layout, and the AVX2 code accesses it with
/// unaligned loads and stores.
constexpr std::size_t lane_alignment(std::size_t bytes, std::size_t natural) {
  const std::size_t cap = EIGEN_MAX_ALIGN_BYTES > natural ? EIGEN_MAX_ALIGN_BYTES : natural;
  return bytes < cap ? bytes : cap;
}

/// The storage of W lanes of T and of their masks (integers of T's width).
template <typename T, int W>
struct LaneStorage {
  using Bits = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;
  static constexpr std::size_t kAlign = lane_alignment(sizeof(T) * W, alignof(T));
#if defined(CCR_LANES_NATIVE)
  typedef T Values __attribute__((vector_size(sizeof(T) * W), aligned(kAlign)));
  typedef Bits Masks __attribute__((vector_size(sizeof(T) * W), aligned(kAlign)));
#else
  struct alignas(kAlign) Values {
    T e[W];
    T& operator[](int i) { return e[i]; }
    const T& operator[](int i) const { return e[i]; }
  };
  struct alignas(kAlign) Masks {
    Bits e[W];
    Bits& operator[](int i) { return e[i]; }
    const Bits& operator[](int i) const { return e[i]; }
  };
#endif
};
}  // namespace detail

// r.field = a.field OP b.field for every lane: one vector operation, or a loop.
#if defined(CCR_LANES_NATIVE)
#define CCR_LANES_APPLY(r, a, op, b) (r) = (a)op(b)
#else
#define CCR_LANES_APPLY(r, a, op, b) \
  for (int i_ = 0; i_ < W; ++i_) (r)[i_] = (a)[i_] op (b)[i_]
#endif

/// One truth value per lane, stored as an integer of the lanes' width (all bits set or none),
/// as SIMD comparisons give them.
template <typename T, int W>
struct LaneMask {
  using Bits = typename detail::LaneStorage<T, W>::Bits;
  typename detail::LaneStorage<T, W>::Masks m;
  /// Lane i's value.
  CCR_ALWAYS_INLINE bool operator[](int i) const { return m[i] != 0; }
};

/// W values of T, one per lane.
template <typename T, int W>
struct Lanes {
  static_assert(W >= 1 && (W & (W - 1)) == 0, "the lane count is a power of two");
  using Scalar = T;
  static constexpr int kWidth = W;
  typename detail::LaneStorage<T, W>::Values v;

  Lanes() = default;
  /// Every lane x (implicit, so that S(0) and mixed expressions read as for a scalar).
  CCR_ALWAYS_INLINE Lanes(T x) {  // NOLINT(google-explicit-constructor)
#if defined(CCR_LANES_NATIVE)
    v = x - typename detail::LaneStorage<T, W>::Values{};  // broadcast
#else
    for (int i = 0; i < W; ++i) v[i] = x;
#endif
  }
  /// Lane i (a vector type's elements may be accessed through a pointer to its element type).
  CCR_ALWAYS_INLINE T& operator[](int i) { return reinterpret_cast<T*>(&v)[i]; }
  CCR_ALWAYS_INLINE const T& operator[](int i) const { return reinterpret_cast<const T*>(&v)[i]; }

#define CCR_LANES_ASSIGN(op)                                 \
  CCR_ALWAYS_INLINE Lanes& operator op##=(const Lanes& o) {  \
    CCR_LANES_APPLY(v, v, op, o.v);                          \
    return *this;                                            \
  }
  CCR_LANES_ASSIGN(+)
  CCR_LANES_ASSIGN(-)
  CCR_LANES_ASSIGN(*)
  CCR_LANES_ASSIGN(/)
#undef CCR_LANES_ASSIGN
};

// a op b lane by lane, into the member `member` of a Result<T, W> with APPLY, and a op x for
// a scalar x (broadcast).
#define CCR_LANES_OPERATOR(op, Result, member, APPLY)                                     \
  template <typename T, int W>                                                            \
  CCR_ALWAYS_INLINE Result<T, W> operator op(const Lanes<T, W>& a, const Lanes<T, W>& b) { \
    Result<T, W> r;                                                                       \
    APPLY(r.member, a.v, op, b.v);                                                        \
    return r;                                                                             \
  }                                                                                       \
  template <typename T, int W>                                                            \
  CCR_ALWAYS_INLINE Result<T, W> operator op(const Lanes<T, W>& a, const T& b) {          \
    return a op Lanes<T, W>(b);                                                           \
  }
// Arithmetic: also x op b for a scalar x.
#define CCR_LANES_BINARY(op)                                                    \
  CCR_LANES_OPERATOR(op, Lanes, v, CCR_LANES_APPLY)                             \
  template <typename T, int W>                                                  \
  CCR_ALWAYS_INLINE Lanes<T, W> operator op(const T& a, const Lanes<T, W>& b) { \
    return Lanes<T, W>(a) op b;                                                 \
  }
CCR_LANES_BINARY(+)
CCR_LANES_BINARY(-)
CCR_LANES_BINARY(*)
CCR_LANES_BINARY(/)
#undef CCR_LANES_BINARY

template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> operator-(const Lanes<T, W>& a) {
  Lanes<T, W> r;
#if defined(CCR_LANES_NATIVE)
  r.v = -a.v;
#else
  for (int i = 0; i < W; ++i) r.v[i] = -a.v[i];
#endif
  return r;
}

// Comparisons: a vector comparison gives all bits set or none per lane, as LaneMask stores them.
#if defined(CCR_LANES_NATIVE)
#define CCR_LANES_COMPARE_APPLY(r, a, op, b) (r) = (a)op(b)
#else
#define CCR_LANES_COMPARE_APPLY(r, a, op, b) \
  for (int i_ = 0; i_ < W; ++i_) (r)[i_] = (a)[i_] op (b)[i_] ? -1 : 0
#endif
#define CCR_LANES_COMPARE(op) CCR_LANES_OPERATOR(op, LaneMask, m, CCR_LANES_COMPARE_APPLY)
CCR_LANES_COMPARE(<)
CCR_LANES_COMPARE(<=)
CCR_LANES_COMPARE(>)
CCR_LANES_COMPARE(>=)
CCR_LANES_COMPARE(==)
CCR_LANES_COMPARE(!=)
#undef CCR_LANES_COMPARE
#undef CCR_LANES_COMPARE_APPLY
#undef CCR_LANES_OPERATOR

/// Lane-wise and, or, exclusive or, not of masks (both sides are evaluated).
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator&&(const LaneMask<T, W>& a, const LaneMask<T, W>& b) {
  LaneMask<T, W> r;
  CCR_LANES_APPLY(r.m, a.m, &, b.m);
  return r;
}
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator||(const LaneMask<T, W>& a, const LaneMask<T, W>& b) {
  LaneMask<T, W> r;
  CCR_LANES_APPLY(r.m, a.m, |, b.m);
  return r;
}
/// Lanes where exactly one of a, b holds.
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator!=(const LaneMask<T, W>& a, const LaneMask<T, W>& b) {
  LaneMask<T, W> r;
  CCR_LANES_APPLY(r.m, a.m, ^, b.m);
  return r;
}
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> operator!(const LaneMask<T, W>& a) {
  LaneMask<T, W> all;
  for (int i = 0; i < W; ++i) all.m[i] = -1;
  LaneMask<T, W> r;
  CCR_LANES_APPLY(r.m, a.m, ^, all.m);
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
#if defined(CCR_LANES_NATIVE)
  using M = typename detail::LaneStorage<T, W>::Masks;
  using V = typename detail::LaneStorage<T, W>::Values;
  r.v = (V)(((M)a.v & c.m) | ((M)b.v & ~c.m));
#else
  for (int i = 0; i < W; ++i) r.v[i] = c.m[i] ? a.v[i] : b.v[i];
#endif
  return r;
}

/// far() everywhere, then near() blended in where c holds, computed only if some lane needs it.
template <typename T, int W, typename Near, typename Far>
CCR_ALWAYS_INLINE auto blend_where(const LaneMask<T, W>& c, Near&& near, Far&& far) {
  auto r = far();
  if (any_lane(c)) r = select(c, near(), r);
  return r;
}

template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> abs(const Lanes<T, W>& a) {
  return select(a < T(0), -a, a);
}

template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> sqrt(const Lanes<T, W>& a) {
  using std::sqrt;
  Lanes<T, W> r;
  for (int i = 0; i < W; ++i) r[i] = sqrt(a[i]);
  return r;
}

/// Finite lanes (x - x is 0 for a finite x and NaN otherwise).
template <typename T, int W>
CCR_ALWAYS_INLINE LaneMask<T, W> isfinite(const Lanes<T, W>& a) {
  return (a - a) == Lanes<T, W>(T(0));
}

namespace detail {
/// The lanes' bits as integers of their width.
template <typename T, int W>
CCR_ALWAYS_INLINE typename LaneStorage<T, W>::Masks lane_bits(const Lanes<T, W>& a) {
  typename LaneStorage<T, W>::Masks r;
  std::memcpy(&r, &a.v, sizeof r);
  return r;
}
#if defined(CCR_LANES_NATIVE)
/// The lanes of a with their bits XORed with `bits`.
template <typename T, int W>
CCR_ALWAYS_INLINE Lanes<T, W> xor_bits(const Lanes<T, W>& a, const typename LaneStorage<T, W>::Masks& bits) {
  Lanes<T, W> out;
  out.v = (typename LaneStorage<T, W>::Values)(lane_bits(a) ^ bits);
  return out;
}
#endif
}  // namespace detail

namespace detail {
#if defined(CCR_LANES_NATIVE)
/// x in every lane, as a constant expression.
template <typename T, int W, int... I>
constexpr typename LaneStorage<T, W>::Values splat(T x, std::integer_sequence<int, I...>) {
  return typename LaneStorage<T, W>::Values{((void)I, x)...};
}
template <typename T, int W>
constexpr typename LaneStorage<T, W>::Values splat(T x) {
  return splat<T, W>(x, std::make_integer_sequence<int, W>{});
}

/// The constants of sincos on lanes, each in every lane (sincos_constants).
template <int W>
struct SincosLaneConstants {
  using V = typename LaneStorage<double, W>::Values;
  V two_over_pi, round, pio2_1, pio2_2, pio2_3, pio2_3t, s1, s2, s3, s4, s5, s6, c1, c2, c3, c4, c5, c6, half, one;
};
template <int W>
inline constexpr SincosLaneConstants<W> kSincosLaneConstants = [] {
  using namespace sincos_constants;
  return SincosLaneConstants<W>{splat<double, W>(kTwoOverPi), splat<double, W>(kRound), splat<double, W>(kPio2_1),
                                splat<double, W>(kPio2_2),    splat<double, W>(kPio2_3), splat<double, W>(kPio2_3t),
                                splat<double, W>(S1),         splat<double, W>(S2),      splat<double, W>(S3),
                                splat<double, W>(S4),         splat<double, W>(S5),      splat<double, W>(S6),
                                splat<double, W>(C1),         splat<double, W>(C2),      splat<double, W>(C3),
                                splat<double, W>(C4),         splat<double, W>(C5),      splat<double, W>(C6),
                                splat<double, W>(0.5),        splat<double, W>(1.0)};
}();

/// The table above, through a pointer the compiler cannot see into: each constant is then
/// read where it is used (an operand of the arithmetic), not built from a scalar by a shuffle
/// (SSE2 has no broadcast load), kept, and spilled for want of registers, which GCC does
/// with a known constant (docs/benchmarks.md, the batch kernels).
template <int W>
CCR_ALWAYS_INLINE const SincosLaneConstants<W>& sincos_lane_constants() {
  const SincosLaneConstants<W>* table = &kSincosLaneConstants<W>;
  __asm__("" : "+r"(table));
  return *table;
}
#endif
}  // namespace detail

/// sin and cos of every lane. double: the kernel of detail/sincos.hpp on all lanes at once
/// (every lane reduced by pi/2, which is exact where |x| <= pi/4, where n = 0; the quadrant
/// chosen per lane by selects), lanes beyond its range by the library; other T: lane by lane.
template <typename T, int W>
CCR_ALWAYS_INLINE void sincos(const Lanes<T, W>& x, Lanes<T, W>& s, Lanes<T, W>& c) {
  if constexpr (std::is_same<T, double>::value) {
    using L = Lanes<double, W>;
#if defined(CCR_LANES_NATIVE)
    const detail::SincosLaneConstants<W>& table = detail::sincos_lane_constants<W>();
    const auto k = [](const typename detail::LaneStorage<double, W>::Values& v) {
      L r;
      r.v = v;
      return r;
    };
#define CCR_SINCOS_CONSTANT(lanes_name, name) k(table.lanes_name)
#else
#define CCR_SINCOS_CONSTANT(lanes_name, name) L(detail::sincos_constants::name)
#endif
    const L kTwoOverPi = CCR_SINCOS_CONSTANT(two_over_pi, kTwoOverPi), kRound = CCR_SINCOS_CONSTANT(round, kRound);
    const L kPio2_1 = CCR_SINCOS_CONSTANT(pio2_1, kPio2_1), kPio2_2 = CCR_SINCOS_CONSTANT(pio2_2, kPio2_2),
            kPio2_3 = CCR_SINCOS_CONSTANT(pio2_3, kPio2_3), kPio2_3t = CCR_SINCOS_CONSTANT(pio2_3t, kPio2_3t);
    const L S1 = CCR_SINCOS_CONSTANT(s1, S1), S2 = CCR_SINCOS_CONSTANT(s2, S2), S3 = CCR_SINCOS_CONSTANT(s3, S3),
            S4 = CCR_SINCOS_CONSTANT(s4, S4), S5 = CCR_SINCOS_CONSTANT(s5, S5), S6 = CCR_SINCOS_CONSTANT(s6, S6);
    const L C1 = CCR_SINCOS_CONSTANT(c1, C1), C2 = CCR_SINCOS_CONSTANT(c2, C2), C3 = CCR_SINCOS_CONSTANT(c3, C3),
            C4 = CCR_SINCOS_CONSTANT(c4, C4), C5 = CCR_SINCOS_CONSTANT(c5, C5), C6 = CCR_SINCOS_CONSTANT(c6, C6);
#if defined(CCR_LANES_NATIVE)
    const L half = k(table.half), one = k(table.one);
#else
    const L half(0.5), one(1.0);
#endif
#undef CCR_SINCOS_CONSTANT
    // n = round(x 2/pi) by the 1.5 * 2^52 trick; the low bits of the rounded sum are n mod 4.
    const L shifted = x * kTwoOverPi + kRound;
    const L n = shifted - kRound;
    const L r = (((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_3) - n * kPio2_3t;
    const L z = r * r;
    const L ps = S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6))));
    const L pc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    const L hz = half * z;
    const L w = one - hz;
    const L ks = r + r * z * ps, kc = w + (((one - w) - hz) + z * pc);
    // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for q = 0, 1, 2, 3: swapped
    // where q is odd (a mask of all bits: 0 - (q & 1)), signs flipped by q's bits moved to
    // the sign bit (sin by bit 1; cos by bit 0 XOR bit 1, i.e. bit 1 of q + 1).
#if defined(CCR_LANES_NATIVE)
    using Bits = typename detail::LaneStorage<double, W>::Masks;
    const Bits q = detail::lane_bits(shifted);
    const Bits bit0 = q - q + 1, bit1 = bit0 + bit0;
    LaneMask<double, W> odd;
    odd.m = (q - q) - (q & bit0);
    const L sin_q = select(odd, kc, ks), cos_q = select(odd, ks, kc);
    s = detail::xor_bits(sin_q, (q & bit1) << 62);
    c = detail::xor_bits(cos_q, ((q + bit0) & bit1) << 62);
#else
    const auto q = detail::lane_bits(shifted);
    for (int i = 0; i < W; ++i) {
      const bool odd = (q[i] & 1) != 0;
      const double sin_q = odd ? kc[i] : ks[i], cos_q = odd ? ks[i] : kc[i];
      s[i] = (q[i] & 2) ? -sin_q : sin_q;
      c[i] = ((q[i] + 1) & 2) ? -cos_q : cos_q;
    }
#endif
    const LaneMask<double, W> beyond = !(abs(x) <= detail::sincos_constants::kLimit);
    if (any_lane(beyond))
      for (int i = 0; i < W; ++i)
        if (beyond[i]) {
          const detail::SinCos libm = detail::sincos_libm(x[i]);
          s[i] = libm.s;
          c[i] = libm.c;
        }
  } else {
    for (int i = 0; i < W; ++i) detail::sincos(x[i], s[i], c[i]);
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

#undef CCR_LANES_APPLY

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

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
