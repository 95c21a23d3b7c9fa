#pragma once
/// \file batch/workspace.hpp
/// Design-time workspace analysis on the batch kernels (batch/batch.hpp): configurations
/// sampled within the model's limits (uniform random with a seed, a Halton sequence, or a
/// grid), their tip points and statuses, the reachable volume by voxel occupancy, and per
/// sample the dexterity of the position Jacobian and the largest cable travel. Streams in
/// chunks, so memory stays bounded whatever the sample count. Set-up code: it allocates,
/// starts threads and throws ccr::Error; ccr.hpp does not include it.
///
/// What is sampled. Each section is drawn in its bending parameters, whatever its chart
/// (which ones its kind's kBending says, sections/section_kind.hpp): arc length s uniform
/// in [s_min, s_max] (extensible kinds; L0 otherwise), bending angle beta uniform in
/// [0, beta_hi(s)] with beta_hi(s) = min(beta_max, kappa_lim s) (kappa_lim: kappa_max and
/// r kappa < 1, limits.hpp's curvature_limit), bending-plane angle theta uniform in
/// [-pi, pi) (absolute, torsion-free); a planar section bends by a signed beta in
/// [-beta_hi, beta_hi] in its fixed plane; a straight one (prismatic) only stretches. The section's chart variables follow from
/// (s, beta cos theta, beta sin theta) through its kind's from_natural, in the robot's
/// angle convention. So the samples lie within the model's hard limits and are uniform in
/// (s, beta, theta), not in the chart's variables (nor in Cartesian space). With
/// Density::volume, s and beta are drawn instead with the density of each section's own
/// tip volume element (ConfigurationSampler says which), so that one section's tip is
/// uniform in its reachable solid.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "ccr/batch/batch.hpp"
#include "ccr/error.hpp"
#include "ccr/limits.hpp"

namespace ccr {

/// How configurations are drawn.
enum class Sampling {
  uniform,  ///< independent uniform draws from a seed (counter-based: sample k does not depend on the chunking)
  halton,   ///< the Halton sequence (one prime base per sampled parameter), shifted modulo 1 by the seed (0: unshifted)
  grid,     ///< a full grid, floor(samples^(1/D)) cell midpoints per parameter (D parameters)
};

/// The density the parameters of each section are drawn with (on top of Sampling's points).
enum class Density {
  parameters,  ///< uniform in (s, beta, theta): the tips crowd the base axis
  /// per section, proportional to the volume element |det d p / d (s, beta, theta)| of the
  /// section's own tip p (in its base frame): s^2 sin^4(beta / 2) / (beta / 2)^3, planar
  /// s sinc^2(beta / 2), straight 1; theta uniform. One section's tip is then uniform in its
  /// solid of revolution (its curvature limit aside), and each section's tip in a chain is.
  volume,
};

/// The bending range sampled in one section: an explicit box replaces the model's
/// beta_max and arc-length limits (the curvature limit r kappa < 1 still applies).
template <typename S>
struct SampleRange {
  S beta_max;  ///< |beta| <= beta_max [rad], > 0 and finite
  S s_min;     ///< arc length from s_min [m] (extensible kinds; ignored otherwise)
  S s_max;     ///< to s_max [m], finite, >= s_min > 0 (extensible kinds)
};

/// The range sampled in each section: box when given (one per section), else from the
/// model's limits. Throws ccr::Error naming the field when a range is infinite
/// (limits[i].beta_max with no finite curvature limit; limits[i].s_max of an extensible
/// section) or a box entry is not finite and positive.
template <typename S, int N>
std::vector<SampleRange<S>> sampling_ranges(const Model<S, N>& model, const std::vector<SampleRange<S>>& box = {}) {
  using detail::fixed_text;
  auto fail = [](const FieldPath& field, S value, const std::string& rule) {
    throw Error(Status::invalid_input, detail::violation(field, rule, fixed_text(double(value))).message);
  };
  if (!box.empty() && static_cast<int>(box.size()) != model.n)
    throw Error(Status::invalid_input, "box: give one range per section (" + std::to_string(model.n) + "), " +
                                           std::to_string(box.size()) + " given");
  std::vector<SampleRange<S>> ranges(static_cast<std::size_t>(model.n));
  for (int i = 0; i < model.n; ++i) {
    const bool extensible = is_extensible(model.charts[i]);
    const bool bends = section_bending(model.charts[i]) != Bending::none;
    SampleRange<S>& r = ranges[std::size_t(i)];
    if (!box.empty()) {
      r = box[std::size_t(i)];
      if (bends && !(std::isfinite(r.beta_max) && r.beta_max > S(0)))
        fail({"box", i + 1, ".beta_max"}, r.beta_max, "must be finite and > 0 rad");
      if (extensible && !(std::isfinite(r.s_min) && r.s_min > S(0)))
        fail({"box", i + 1, ".s_min"}, r.s_min, "must be finite and > 0 m");
      if (extensible && !(std::isfinite(r.s_max) && r.s_max >= r.s_min))
        fail({"box", i + 1, ".s_max"}, r.s_max, "must be finite and >= s_min");
    } else {
      r.s_min = extensible ? model.s_min[i] : model.lengths[i];
      r.s_max = extensible ? model.s_max[i] : model.lengths[i];
      if (!std::isfinite(r.s_max))
        fail({"limits", i + 1, ".s_max"}, r.s_max,
             "workspace sampling needs a finite arc-length range: give limits.s_max (or an explicit box)");
      r.beta_max = bends ? std::min(model.beta_max[i], curvature_limit(model, i) * r.s_max) : S(0);
      if (!std::isfinite(r.beta_max))
        fail({"limits", i + 1, ".beta_max"}, model.beta_max[i],
             "workspace sampling needs a finite bending range: give limits.beta_max or kappa_max (or an explicit box)");
    }
    if (!extensible) r.s_min = r.s_max = model.lengths[i];
  }
  return ranges;
}

namespace detail {

/// SplitMix64's finaliser: a bijective mix of 64 bits (Steele, Lea, Flood 2014).
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// The top 53 bits of x as a double in [0, 1).
inline double unit_double(std::uint64_t x) { return double(x >> 11) * 0x1.0p-53; }

/// The first count primes.
inline std::vector<int> first_primes(int count) {
  std::vector<int> primes;
  for (int p = 2; static_cast<int>(primes.size()) < count; ++p) {
    bool prime = true;
    for (const int d : primes) {
      if (d * d > p) break;
      if (p % d == 0) prime = false;
    }
    if (prime) primes.push_back(p);
  }
  return primes;
}

/// The radical inverse of k in base b (the van der Corput sequence), in [0, 1).
inline double radical_inverse(std::uint64_t k, int b) {
  double inv = 1.0 / b, f = inv, x = 0.0;
  for (; k > 0; k /= std::uint64_t(b), f *= inv) x += f * double(k % std::uint64_t(b));
  return x;
}

}  // namespace detail

namespace detail {

/// The kind a section's dexterity is taken in: the exponential kind of its extensibility
/// (paper -> exponential_extensible, inextensible -> exponential); the others as they are.
template <typename K>
struct DexterityKind {
  using type = K;
};
template <>
struct DexterityKind<SectionKind<Chart::paper>> {
  using type = SectionKind<Chart::exponential_extensible>;
};
template <>
struct DexterityKind<SectionKind<Chart::inextensible>> {
  using type = SectionKind<Chart::exponential>;
};

}  // namespace detail

/// The same robot (same shapes, cables, limits) with every paper section in the
/// exponential_extensible chart and every inextensible one in the exponential chart,
/// absolute angles: variables (u, v) = beta (cos theta, sin theta) [rad] (and s [m]),
/// regular at straight, in which explore_workspace takes the dexterity. Throws ccr::Error
/// when an exponential chart it needs is not compiled in (CCR_ENABLED_CHARTS).
template <typename S, int N>
Model<S, N> exponential_twin(const Model<S, N>& model) {
  Model<S, N> twin = model;
  for (int i = 0; i < model.n; ++i) {
    Mixed::visit(model, i, [&](auto kind) {
      using T = typename detail::DexterityKind<decltype(kind)>::type;
      if (!chart_enabled(T::kChart))
        throw Error(Status::invalid_input, std::string("dexterity: the ") + T::kName + " chart is not compiled in");
      twin.charts[i] = T::kChart;
    });
  }
  twin.chart = twin.charts[0];
  twin.mixed = false;
  for (int i = 1; i < model.n; ++i) twin.mixed = twin.mixed || twin.charts[i] != twin.chart;
  twin.angles = AngleConvention::absolute;
  return twin;
}

/// Configurations drawn within the model's limits (the file comment says how): sample k
/// (0 <= k < size()) is a point u_k of the unit cube [0, 1)^D, D = dimensions(), mapped to
/// a configuration in the model's charts. Sample k is the same whatever the chunking.
template <typename S, int N>
class ConfigurationSampler {
 public:
  /// samples: the count asked for (grid: rounded down to g^D); seed: the uniform draws'
  /// seed, the Halton shift (0: none); box: as sampling_ranges. Throws ccr::Error for an
  /// infinite range or samples < 1.
  ConfigurationSampler(const Model<S, N>& model, Sampling method, long samples, std::uint64_t seed = 0,
                       const std::vector<SampleRange<S>>& box = {}, Density density = Density::parameters)
      : model_(&model), method_(method), seed_(seed), ranges_(sampling_ranges(model, box)), density_(density) {
    if (samples < 1) throw Error(Status::invalid_input, "samples = " + std::to_string(samples) + ": must be >= 1");
    if (density == Density::volume)
      for (int i = 0; i < model.n; ++i)
        bend_cdf_.push_back(bending_cdf(section_bending(model.charts[i]), double(ranges_[std::size_t(i)].beta_max)));
    for (int i = 0; i < model.n; ++i)
      dims_ += sampled_bending_dimensions(section_bending(model.charts[i])) + (is_extensible(model.charts[i]) ? 1 : 0);
    size_ = samples;
    if (method == Sampling::grid) {
      per_dim_ = std::max(1L, static_cast<long>(std::floor(std::pow(double(samples), 1.0 / dims_) + 1e-9)));
      size_ = 1;
      for (int d = 0; d < dims_; ++d) size_ *= per_dim_;
    }
    if (method == Sampling::halton) {
      primes_ = detail::first_primes(dims_);
      for (int d = 0; d < dims_; ++d)
        shift_.push_back(seed == 0 ? 0.0 : detail::unit_double(detail::mix64(seed * 0x100000001B3ull + std::uint64_t(d))));
    }
  }

  /// Samples in the set (grid: per_dimension()^D).
  long size() const { return size_; }
  /// D: parameters sampled (per section: beta and theta, a signed beta (planar) or none
  /// (straight), then s if extensible).
  int dimensions() const { return dims_; }
  /// Grid points per parameter (grid only; 0 otherwise).
  long per_dimension() const { return method_ == Sampling::grid ? per_dim_ : 0; }
  /// The sampled range of each section.
  const std::vector<SampleRange<S>>& ranges() const { return ranges_; }
  /// The density the parameters are drawn with.
  Density density() const { return density_; }

  /// u_k in [0, 1)^D into u (D values).
  void unit_point(long k, double* u) const {
    switch (method_) {
      case Sampling::uniform:
        for (int d = 0; d < dims_; ++d)
          u[d] = detail::unit_double(detail::mix64(seed_ ^ detail::mix64(std::uint64_t(k) * std::uint64_t(dims_) + std::uint64_t(d))));
        break;
      case Sampling::halton:
        for (int d = 0; d < dims_; ++d) {
          const double x = detail::radical_inverse(std::uint64_t(k) + 1, primes_[std::size_t(d)]) + shift_[std::size_t(d)];
          u[d] = x - std::floor(x);
        }
        break;
      case Sampling::grid: {
        long rest = k;
        for (int d = 0; d < dims_; ++d, rest /= per_dim_) u[d] = (double(rest % per_dim_) + 0.5) / double(per_dim_);
        break;
      }
    }
  }

  /// Configurations begin .. begin + count - 1 into Q (count x m, row-major), and the same
  /// shapes in the variables of exponential_twin(model) into twin (when not null), with the
  /// status forward_kinematics gives each in the model into status (when not null).
  void configurations(long begin, long count, S* Q, S* twin = nullptr, Status* status = nullptr) const {
    std::vector<double> u(static_cast<std::size_t>(dims_));
    for (long k = 0; k < count; ++k) {
      unit_point(begin + k, u.data());
      configuration(u.data(), Q + k * model_->dof(), twin ? twin + k * model_->dof() : nullptr, status ? status + k : nullptr);
    }
  }

  /// The configuration (m values into q) of a point u of [0, 1)^D, and in the variables of
  /// exponential_twin(model) into twin (when not null). status (when not null): the status
  /// forward_kinematics gives q in the model, from each section's own check (its kind's
  /// calc; the chain of frames adds none), so that a pass in the twin's variables alone
  /// (explore_workspace's dexterity) still reports the model's.
  void configuration(const double* u, S* q, S* twin = nullptr, Status* status = nullptr) const {
    const Model<S, N>& model = *model_;
    const S pi = S(EIGEN_PI);
    S theta_prev = S(0);  // absolute plane angle of the previous section
    int d = 0;
    if (status) *status = Status::ok;
    for (int i = 0; i < model.n; ++i) {
      Mixed::visit(model, i, [&](auto kind) {
        using K = decltype(kind);
        const SampleRange<S>& r = ranges_[std::size_t(i)];
        constexpr bool fixed_plane = K::kBending == Bending::fixed_plane, bends = K::kBending != Bending::none;
        const S a = bends ? S(u[d++]) : S(0);
        const S t = K::kBending == Bending::any_plane ? S(u[d++]) : S(0);
        const S s = K::kExtensible ? arc_length(K::kBending, r, u[d++]) : model.lengths[i];
        const S hi = bends ? std::min(r.beta_max, curvature_limit(model, i) * s) : S(0);
        const S beta = density_ == Density::parameters ? (fixed_plane ? (S(2) * a - S(1)) * hi : a * hi)
                       : fixed_plane ? (a < S(0.5) ? -S(1) : S(1)) * S(bend(i, std::abs(2 * double(a) - 1), double(hi)))
                                     : S(bend(i, double(a), double(hi)));
        // A straight section passes the previous plane angle on (relative angles count from it).
        const S theta = fixed_plane ? model.plane_angle[i] : bends ? S(2) * pi * t - pi : theta_prev;
        const bool relative = model.angles == AngleConvention::relative && K::kThetaColumn >= 0;
        const S bu = beta * std::cos(theta), bv = beta * std::sin(theta);
        K::from_natural(s, bu, bv, relative ? theta - theta_prev : theta, q + model.offset(i));
        if (twin) detail::DexterityKind<K>::type::from_natural(s, bu, bv, theta, twin + model.offset(i));
        if (status) {
          SectionState<S> state;
          *status = worst(*status, K::calc(q + model.offset(i), theta, model.lengths[i], state));
        }
        theta_prev = theta;
      });
    }
  }

 private:
  /// Intervals of the tabulated bending density (Density::volume).
  static constexpr int kCdfIntervals = 1024;

  /// The cumulative bending density of Density::volume, g = sin^4(beta / 2) / (beta / 2)^3
  /// (any plane) or sinc^2(beta / 2) (a fixed plane, of |beta|), by the trapezoidal rule at
  /// kCdfIntervals + 1 equally spaced beta in [0, beta_max] (empty for a straight section).
  static std::vector<double> bending_cdf(Bending bending, double beta_max) {
    std::vector<double> G;
    if (bending == Bending::none) return G;
    auto g = [&](double b) {
      const double x = b / 2, sinc = x == 0 ? 1.0 : std::sin(x) / x;
      return bending == Bending::any_plane ? sinc * sinc * sinc * std::sin(x) : sinc * sinc;
    };
    const double step = beta_max / kCdfIntervals;
    G.assign(kCdfIntervals + 1, 0.0);
    for (int j = 1; j <= kCdfIntervals; ++j)
      G[std::size_t(j)] = G[std::size_t(j - 1)] + step * (g(step * (j - 1)) + g(step * j)) / 2;
    return G;
  }

  /// The arc length at unit coordinate c: uniform in [s_min, s_max] (Density::parameters),
  /// or with density s^2 (any plane), s (a fixed plane) or 1 (straight) (Density::volume).
  S arc_length(Bending bending, const SampleRange<S>& r, double c) const {
    const double lo = double(r.s_min), hi = double(r.s_max);
    if (density_ == Density::parameters || bending == Bending::none) return S(lo + c * (hi - lo));
    if (bending == Bending::fixed_plane) return S(std::sqrt(lo * lo + c * (hi * hi - lo * lo)));
    return S(std::cbrt(lo * lo * lo + c * (hi * hi * hi - lo * lo * lo)));
  }

  /// The |beta| in [0, hi] of section i at unit coordinate a of its tabulated density
  /// (Density::volume): the piecewise-linear cumulative G inverted at a G(hi).
  double bend(int i, double a, double hi) const {
    const std::vector<double>& G = bend_cdf_[std::size_t(i)];
    const double step = double(ranges_[std::size_t(i)].beta_max) / kCdfIntervals;
    if (!(step > 0) || !(hi > 0)) return 0.0;
    auto at = [&](double b) {  // G at b in [0, beta_max], linear between the nodes
      const int j = std::min(kCdfIntervals - 1, int(b / step));
      return G[std::size_t(j)] + (b - step * j) / step * (G[std::size_t(j + 1)] - G[std::size_t(j)]);
    };
    const double target = a * at(std::min(hi, step * kCdfIntervals));
    const long j = std::max(0L, long(std::upper_bound(G.begin(), G.end(), target) - G.begin()) - 1);
    if (j >= kCdfIntervals) return std::min(hi, step * kCdfIntervals);
    const double dG = G[std::size_t(j + 1)] - G[std::size_t(j)];
    return std::min(hi, step * (double(j) + (dG > 0 ? (target - G[std::size_t(j)]) / dG : 0.0)));
  }

  const Model<S, N>* model_;
  Sampling method_;
  std::uint64_t seed_;
  std::vector<SampleRange<S>> ranges_;
  Density density_;
  std::vector<std::vector<double>> bend_cdf_;  // per section (Density::volume)
  int dims_ = 0;
  long size_ = 0;
  long per_dim_ = 0;
  std::vector<int> primes_;
  std::vector<double> shift_;
};

/// The occupied voxels of a point set: cubes of edge `voxel` [m] on a lattice anchored at
/// `origin` (world frame), kept as a hash set of their integer coordinates, so that memory
/// grows with the occupied voxels only (16 to 32 bytes each, 48 for a moment while the
/// table doubles: at most 0.8 GB at WorkspaceOptions' default cap of 2^24).
class VoxelSet {
 public:
  /// The largest voxel edge [m]: a voxel of 2 kMaxVoxel (the coarse lattice) still has a
  /// finite volume, and so do 2^63 of them.
  static constexpr double kMaxVoxel = 1e90;

  /// Throws ccr::Error naming `voxel` for an edge that is not in (0, kMaxVoxel] m.
  static void check_voxel(double voxel) {
    if (!(voxel > 0 && voxel <= kMaxVoxel))
      throw Error(Status::invalid_input,
                  detail::violation({"voxel"}, "must be > 0 and <= 1e90 m (so that voxel^3 is a finite volume)",
                                    detail::fixed_text(voxel))
                      .message);
  }

  /// Throws ccr::Error for a voxel edge outside check_voxel's range or max_voxels < 1.
  VoxelSet(double voxel, long max_voxels, const Vec3<double>& origin = Vec3<double>::Zero())
      : voxel_(voxel), inv_(1.0 / voxel), max_(max_voxels), origin_(origin), table_(1024, 0) {
    check_voxel(voxel);
    if (max_voxels < 1) throw Error(Status::invalid_input, "max_voxels = " + std::to_string(max_voxels) + ": must be >= 1");
  }

  /// Marks the voxel holding p [m] (world). Throws ccr::Error when this would make more than
  /// max_voxels occupied, or p lies more than 2^20 voxels from the origin.
  void insert(const double* p) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor((p[a] - origin_[a]) * inv_) + double(kHalf);
      if (!(c >= 0 && c < double(2 * kHalf)))
        throw Error(Status::invalid_input, "voxel: a tip point lies more than 2^20 voxels of " + detail::fixed_text(voxel_) +
                                               " m from the base: use a larger voxel");
      key |= std::uint64_t(c) << (21 * a);
    }
    ++key;  // 0 marks an empty slot
    const std::size_t mask = table_.size() - 1;
    for (std::size_t h = hash(key) & mask;; h = (h + 1) & mask) {
      if (table_[h] == key) return;
      if (table_[h] == 0) {
        if (count_ >= max_)
          throw Error(Status::invalid_input, "max_voxels = " + std::to_string(max_) + ": more voxels of " +
                                                 detail::fixed_text(voxel_) +
                                                 " m are occupied; use a larger voxel or raise max_voxels");
        table_[h] = key;
        if (2 * ++count_ > static_cast<long>(table_.size())) grow();
        return;
      }
    }
  }

  /// Occupied voxels.
  long size() const { return count_; }
  /// Their volume [m^3]: size() voxel^3.
  double volume() const { return double(count_) * voxel_ * voxel_ * voxel_; }
  /// The voxels of edge 2 voxel on the same lattice origin that hold a point: those with an
  /// occupied voxel among their eight (each voxel (i, j, k) lies in (floor(i / 2), ...)).
  long coarse_size() const {
    std::vector<std::uint64_t> parents;
    parents.reserve(std::size_t(count_));
    for_each([&](long i, long j, long k) {
      parents.push_back(std::uint64_t(floor_half(i) + kHalf) | std::uint64_t(floor_half(j) + kHalf) << 21 |
                        std::uint64_t(floor_half(k) + kHalf) << 42);
    });
    std::sort(parents.begin(), parents.end());
    return long(std::unique(parents.begin(), parents.end()) - parents.begin());
  }
  /// The volume by occupancy of edge-2-voxel voxels [m^3]: coarse_size() (2 voxel)^3.
  double coarse_volume() const { return double(coarse_size()) * 8 * voxel_ * voxel_ * voxel_; }
  /// The voxel edge [m].
  double voxel() const { return voxel_; }
  /// The lattice origin [m] (world): voxel (i, j, k) spans origin + voxel [i, i + 1) x ...
  const Vec3<double>& origin() const { return origin_; }

  /// Calls f(i, j, k) for each occupied voxel (any order).
  template <typename F>
  void for_each(F&& f) const {
    for (const std::uint64_t slot : table_)
      if (slot != 0) {
        const std::uint64_t key = slot - 1, m = (1ull << 21) - 1;
        f(long(key & m) - kHalf, long((key >> 21) & m) - kHalf, long((key >> 42) & m) - kHalf);
      }
  }

 private:
  static constexpr long kHalf = 1L << 20;
  static long floor_half(long i) { return i >= 0 ? i / 2 : -((1 - i) / 2); }
  static std::size_t hash(std::uint64_t key) { return std::size_t(detail::mix64(key)); }
  void grow() {
    std::vector<std::uint64_t> old(table_.size() * 2, 0);
    old.swap(table_);
    const std::size_t mask = table_.size() - 1;
    for (const std::uint64_t key : old)
      if (key != 0) {
        std::size_t h = hash(key) & mask;
        while (table_[h] != 0) h = (h + 1) & mask;
        table_[h] = key;
      }
  }

  double voxel_, inv_;
  long max_;
  Vec3<double> origin_;
  std::vector<std::uint64_t> table_;
  long count_ = 0;
};

/// Per variable of the model, the factor its Jacobian column is scaled by before the
/// dexterity is taken, so that every column is in m per rad: 1 for a variable in rad, L0
/// for one in m (the arc length, as s / L0), 1 / L0 for one in 1/m (kappa, as kappa L0).
/// explore_workspace applies it to exponential_twin(model), whose only variables in m are
/// the arc lengths.
template <typename S, int N>
std::vector<S> workspace_column_scale(const Model<S, N>& model) {
  std::vector<S> scale(std::size_t(model.dof()), S(1));
  for (int i = 0; i < model.n; ++i)
    Mixed::visit(model, i, [&](auto kind) {
      using K = decltype(kind);
      for (int c = 0; c < K::kDof; ++c) {
        const std::string unit = K::kUnits[c];
        if (unit == "m") scale[std::size_t(model.offset(i) + c)] = model.lengths[i];
        if (unit == "1/m") scale[std::size_t(model.offset(i) + c)] = S(1) / model.lengths[i];
      }
    });
  return scale;
}

/// How a workspace is explored (explore_workspace).
template <typename S>
struct WorkspaceOptions {
  Sampling sampling = Sampling::halton;  ///< how configurations are drawn
  Density density = Density::parameters;  ///< with which density each section's parameters are drawn
  long samples = 100000;                 ///< configurations (grid: rounded down to g^D)
  std::uint64_t seed = 0;                ///< uniform: the seed; halton: the shift (0: none)
  std::vector<SampleRange<S>> box;       ///< per section, or empty: the model's limits
  double voxel = 0;                      ///< voxel edge [m]; 0: no volume
  long max_voxels = 1L << 24;            ///< occupied voxels allowed (memory: 16 to 48 bytes each)
  bool dexterity = false;                ///< sigma_min and manipulability per sample
  bool cables = false;                   ///< the largest cable travel max_j |Delta L_j| per sample
  bool configurations = false;           ///< hand the configurations to the chunk callback
  long chunk = 1L << 16;                 ///< samples per streamed chunk
  int threads = 0;                       ///< threads (0: every core)
};

/// One streamed chunk: samples [begin, begin + count). Each pointer holds count rows (null
/// when not asked); they are valid during the callback only.
template <typename S>
struct WorkspaceChunk {
  long begin = 0, count = 0;
  int dof = 0;
  const S* configurations = nullptr;  ///< count x m, in the model's charts (options.configurations)
  const S* positions = nullptr;       ///< count x 3: tool point [m], world frame (NaN where invalid)
  const Status* status = nullptr;     ///< count: forward_kinematics' status (and cable_lengths' with cables)
  /// count: the smallest of the min(3, m) singular values of the position Jacobian J_x_xi
  /// in the variables xi of exponential_twin(model): per section (u, v) = beta (cos theta,
  /// sin theta) [rad] and s / L0 when extensible (planar: its signed bend [rad], s / L0), so
  /// the same for every chart of one robot and regular at straight [m per rad]
  /// (options.dexterity)
  const S* sigma_min = nullptr;
  /// count: Yoshikawa's manipulability sqrt(det(J J^T)) of the same J_x_xi, the product of
  /// its three singular values (0 when m < 3) [m^3 per rad^3] (options.dexterity)
  const S* manipulability = nullptr;
  const S* travel = nullptr;          ///< count: max over cables of |Delta L| [m] (options.cables)
};

/// What explore_workspace found.
struct WorkspaceSummary {
  long samples = 0;                                ///< samples evaluated
  std::array<long, kStatusCount> status_counts{};  ///< samples per Status code
  long voxels = 0;                                 ///< occupied voxels (voxel > 0)
  double volume = 0;                               ///< their volume [m^3]
  /// The volume by occupancy of voxels of edge 2 voxel on the same lattice [m^3] (voxel > 0).
  double coarse_volume = 0;
  /// 2 volume - coarse_volume [m^3]: the Richardson extrapolation of the two, which removes
  /// the boundary voxels' excess (proportional to the voxel edge once the samples fill the
  /// set; docs/workspace.md states what remains).
  double corrected_volume = 0;
  /// corrected_volume after the first samples / 2 samples [m^3] (voxel > 0).
  double half_corrected_volume = 0;
  /// corrected_volume + (corrected_volume - half_corrected_volume) / (2^(1/3) - 1) [m^3]:
  /// the extrapolation in the samples as well, for the voxels of edge h they have not
  /// reached yet, whose volume shrinks like samples^(-1/3) (the voxels a set's boundary
  /// cuts in a corner: docs/workspace.md, which gives its measured error). NaN when the
  /// callback stopped before the half.
  double extrapolated_volume = 0;
  /// |extrapolated_volume - corrected_volume| <= kSaturation volume, and neither
  /// corrected_volume nor half_corrected_volume below -kSaturation volume (fewer than half
  /// the voxels of edge h under the occupied ones of 2 h reached): the samples fill the
  /// voxels well enough for the extrapolation (docs/workspace.md: within about 1 % then, on
  /// the closed forms); false: too few samples, none of the volumes is to be trusted.
  bool saturated = false;
  /// A guide to the samples for saturated: samples when saturated, else the largest of
  /// 2 samples, samples |extrapolated_volume - corrected_volume| / (kSaturation volume)
  /// (the shortfall's 1 / samples decay while the voxels fill; its samples^(-1/3) tail
  /// comes later) and kSamplesPerVoxel per voxel of edge h under the occupied ones of 2 h
  /// (coarse_volume / voxel^3); a run with it may ask for more again. Infinite when no
  /// voxel is occupied.
  double samples_needed = 0;
  /// The largest extrapolation step, as a share of the raw volume, that counts as saturated.
  static constexpr double kSaturation = 0.1;
  /// Samples per voxel below which samples_needed does not go (one extensible section's
  /// solid saturates at about 20 per voxel: docs/workspace.md).
  static constexpr double kSamplesPerVoxel = 20;
  /// (samples so far, volume [m^3]) after 1000, 2000, 4000, ... samples and at the end: the
  /// estimate's convergence as samples grow (voxel > 0).
  std::vector<std::pair<long, double>> convergence;
  Vec3<double> lo = Vec3<double>::Constant(std::numeric_limits<double>::infinity());   ///< bounding box of the tips [m]
  Vec3<double> hi = Vec3<double>::Constant(-std::numeric_limits<double>::infinity());  ///< (valid samples only)
  bool stopped = false;                            ///< the callback asked to stop
};

/// Samples the workspace of model (WorkspaceOptions), in chunks evaluated by the batch
/// kernels on options.threads threads; the occupied voxels of every valid tip (status not
/// invalid_input) go into a VoxelSet, and on_chunk(const WorkspaceChunk<S>&) sees each
/// chunk, returning false to stop. Memory: one chunk's arrays and the voxel set, whatever
/// options.samples. Throws ccr::Error for bad options (an infinite range, cables without
/// cables, too many voxels).
template <typename S, int N, typename OnChunk>
WorkspaceSummary explore_workspace(const Model<S, N>& model, const WorkspaceOptions<S>& options, OnChunk&& on_chunk) {
  const ConfigurationSampler<S, N> sampler(model, options.sampling, options.samples, options.seed, options.box,
                                           options.density);
  if (options.cables && model.cable_count == 0) throw Error(Status::invalid_input, "cables: the model has no cables");
  if (options.chunk < 1) throw Error(Status::invalid_input, "chunk = " + std::to_string(options.chunk) + ": must be >= 1");
  const int m = model.dof(), k = model.cable_count;
  const long chunk = std::min(options.chunk, sampler.size());
  // One pass of the batch kernels per chunk. With the dexterity, it is the pass of
  // exponential_twin(model): the same shapes (so the same tips and cable changes, to
  // rounding) in the variables the dexterity is taken in, with their Jacobian; the model's
  // statuses then come from the sampler (each section's own check).
  std::unique_ptr<Model<S, N>> twin(options.dexterity ? new Model<S, N>(exponential_twin(model)) : nullptr);
  BatchEvaluator<S, N> evaluator(twin ? *twin : model, options.threads);
  std::vector<S> Q(std::size_t(chunk * m)), Qt(twin ? Q.size() : 0), P(std::size_t(chunk * 3)),
      J(twin ? std::size_t(chunk * 3 * m) : 0), D(options.cables ? std::size_t(chunk * k) : 0),
      sigma(twin ? std::size_t(chunk) : 0), w(twin ? std::size_t(chunk) : 0), travel(options.cables ? std::size_t(chunk) : 0);
  std::vector<Status> status(static_cast<std::size_t>(chunk)), twin_status(twin ? status.size() : 0);
  BatchOutput<S> out;
  out.positions = P.data();
  out.cable_deltas = options.cables ? D.data() : nullptr;
  out.position_jacobians = twin ? J.data() : nullptr;
  out.status = twin ? twin_status.data() : status.data();
  const std::vector<S> scale = twin ? workspace_column_scale(*twin) : std::vector<S>();
  using Jac = Eigen::Matrix<S, 3, Eigen::Dynamic>;
  std::vector<Jac> scaled(twin ? std::size_t(evaluator.threads()) : 0, Jac(3, m));
  std::vector<Eigen::JacobiSVD<Jac>> svd(twin ? std::size_t(evaluator.threads()) : 0, Eigen::JacobiSVD<Jac>(3, m));
  const S nan = std::numeric_limits<S>::quiet_NaN();
  // Per row, on the thread that evaluated it: the status (with the twin, the model's
  // sections' and the twin's pass's), the dexterity and the largest cable travel.
  auto finish = [&](long begin, long end, int worker) {
    for (long r = begin; r < end; ++r) {
      Status& s = status[std::size_t(r)];
      if (twin) s = worst(s, twin_status[std::size_t(r)]);  // the chain's and the cables' verdicts
      const bool invalid = s == Status::invalid_input;
      if (twin && invalid)
        for (int a = 0; a < 3; ++a) P[std::size_t(3 * r + a)] = nan;  // as the model's own pass leaves them
      if (twin) {
        S smin = nan, prod = nan;
        if (!invalid) {
          Jac& A = scaled[std::size_t(worker)];
          for (int a = 0; a < 3; ++a)
            for (int c = 0; c < m; ++c) A(a, c) = J[std::size_t((r * 3 + a) * m + c)] * scale[std::size_t(c)];
          const auto& sv = svd[std::size_t(worker)].compute(A).singularValues();
          smin = sv[std::min(3, m) - 1];
          prod = m < 3 ? S(0) : sv[0] * sv[1] * sv[2];
        }
        sigma[std::size_t(r)] = smin;
        w[std::size_t(r)] = prod;
      }
      if (options.cables) {
        S t = invalid ? nan : S(0);
        for (int j = 0; j < k && !invalid; ++j) t = std::max(t, std::abs(D[std::size_t(r * k + j)]));
        travel[std::size_t(r)] = t;
      }
    }
  };
  std::unique_ptr<VoxelSet> voxels;
  if (options.voxel != 0)
    voxels.reset(new VoxelSet(options.voxel, options.max_voxels, model.base_position.template cast<double>()));
  WorkspaceSummary summary;
  long next_checkpoint = 1000;
  const long half = sampler.size() / 2;  // where half_corrected_volume is taken
  bool half_taken = false;
  auto take_half = [&] {
    summary.half_corrected_volume = 2 * voxels->volume() - voxels->coarse_volume();
    half_taken = true;
  };
  if (voxels && half == 0) take_half();
  for (long begin = 0; begin < sampler.size();) {
    const long count = std::min({chunk, sampler.size() - begin, voxels ? next_checkpoint - begin : chunk,
                                 voxels && begin < half ? half - begin : chunk});
    sampler.configurations(begin, count, Q.data(), twin ? Qt.data() : nullptr, twin ? status.data() : nullptr);
    evaluator.evaluate(twin ? Qt.data() : Q.data(), count, out, finish);
    for (long r = 0; r < count; ++r) {
      const Status s = status[std::size_t(r)];
      ++summary.status_counts[std::size_t(static_cast<int>(s))];
      if (s == Status::invalid_input) continue;
      const double p[3] = {double(P[std::size_t(3 * r)]), double(P[std::size_t(3 * r + 1)]), double(P[std::size_t(3 * r + 2)])};
      for (int a = 0; a < 3; ++a) {
        summary.lo[a] = std::min(summary.lo[a], p[a]);
        summary.hi[a] = std::max(summary.hi[a], p[a]);
      }
      if (voxels) voxels->insert(p);
    }
    WorkspaceChunk<S> c;
    c.begin = begin;
    c.count = count;
    c.dof = m;
    c.configurations = options.configurations ? Q.data() : nullptr;
    c.positions = P.data();
    c.status = status.data();
    c.sigma_min = options.dexterity ? sigma.data() : nullptr;
    c.manipulability = options.dexterity ? w.data() : nullptr;
    c.travel = options.cables ? travel.data() : nullptr;
    begin += count;
    summary.samples = begin;
    if (voxels && begin == half) take_half();
    if (voxels && (begin == next_checkpoint || begin == sampler.size())) {
      summary.convergence.emplace_back(begin, voxels->volume());
      if (begin == next_checkpoint) next_checkpoint *= 2;
    }
    if (!on_chunk(static_cast<const WorkspaceChunk<S>&>(c))) {
      summary.stopped = true;
      break;
    }
  }
  if (voxels) {
    summary.voxels = voxels->size();
    summary.volume = voxels->volume();
    summary.coarse_volume = voxels->coarse_volume();
    summary.corrected_volume = 2 * summary.volume - summary.coarse_volume;
    const double step = (summary.corrected_volume - summary.half_corrected_volume) / (std::cbrt(2.0) - 1);
    summary.extrapolated_volume = half_taken ? summary.corrected_volume + step : std::numeric_limits<double>::quiet_NaN();
    const double allowed = WorkspaceSummary::kSaturation * summary.volume;
    summary.saturated = half_taken && summary.volume > 0 && std::abs(step) <= allowed &&
                        summary.corrected_volume >= -allowed && summary.half_corrected_volume >= -allowed;
    const double h3 = options.voxel * options.voxel * options.voxel;
    summary.samples_needed = summary.saturated || !half_taken ? double(summary.samples)
                             : summary.volume > 0
                                 ? std::max({2.0 * double(summary.samples), double(summary.samples) * std::abs(step) / allowed,
                                             WorkspaceSummary::kSamplesPerVoxel * summary.coarse_volume / h3})
                                 : std::numeric_limits<double>::infinity();
  }
  return summary;
}

}  // namespace ccr
