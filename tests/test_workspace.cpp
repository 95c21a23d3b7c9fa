// Workspace analysis (ccr/batch/workspace.hpp): the samples lie within the model's limits
// and are the (s, beta, theta) their unit points say, for every chart and both angle
// conventions; the grid, the Halton points and the seeded uniform draws; infinite limits
// refused naming the field; the voxel volume of one extensible section against the closed
// form of its solid of revolution (raw, corrected, extrapolated in the samples, and the
// saturation flag), of an inextensible one's surface; Density::volume's draws against the
// volume element by central differences; the dexterity (in the exponential charts' variables)
// and the cable travel against central differences and the single calls. One scalar
// (double), one size (Dynamic).

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "ccr/batch/workspace.hpp"
#include "ccr/ccr.hpp"
#include "support/build_model.hpp"

namespace {

using ccr::Chart;
using Model = ccr::Model<double, ccr::Dynamic>;
const double kPi = 3.14159265358979323846;

/// Sections of 0.3, 0.25, 0.35 m of the given kinds, three cables of 8 mm on each (so
/// kappa < 125 1/m), |beta| <= 1.1 rad and s in [0.8, 1.3] L0.
ccr::RobotSpec<double> limited(const std::vector<Chart>& kinds, ccr::AngleConvention angles) {
  ccr::RobotSpec<double> spec;
  const double lengths[] = {0.3, 0.25, 0.35};
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    spec.lengths.push_back(lengths[i]);
    spec.plane_angles.push_back(ccr::section_bending(kinds[i]) == ccr::Bending::fixed_plane ? 0.7 : 0.0);
    for (int k = 0; k < 3; ++k) spec.cables.push_back({int(i) + 1, 0.008, 2.0 * kPi * k / 3.0 + 0.3 * double(i)});
    ccr::SectionLimits<double> l;
    l.beta_max = 1.1;
    l.s_min = 0.8 * lengths[i];
    l.s_max = 1.3 * lengths[i];
    spec.limits.push_back(l);
  }
  spec.chart = kinds[0];
  spec.section_charts = kinds;
  spec.angles = angles;
  return spec;
}

ccr::Bending bending(Chart c) { return ccr::section_bending(c); }

/// A robot of these kinds takes relative angles when every kind does.
bool takes_relative_angles(const std::vector<Chart>& kinds) {
  for (const Chart c : kinds)
    if (!ccr::takes_relative_angles(c)) return false;
  return true;
}

/// Every registered kind appears in one of these robots (a new kind must be added to the list).
void require_every_kind(const std::vector<std::vector<Chart>>& robots) {
  for (const Chart c : ccr::kCharts) {
    bool found = false;
    for (const auto& kinds : robots)
      for (const Chart k : kinds) found = found || k == c;
    INFO("kind " << ccr::to_string(c));
    REQUIRE(found);
  }
}

ccr::WorkspaceOptions<double> options(ccr::Sampling method, long samples, double voxel, int threads) {
  ccr::WorkspaceOptions<double> o;
  o.sampling = method;
  o.samples = samples;
  o.voxel = voxel;
  o.threads = threads;
  return o;
}

/// The summary alone (every chunk accepted).
ccr::WorkspaceSummary explore(const Model& model, const ccr::WorkspaceOptions<double>& o) {
  return ccr::explore_workspace(model, o, [](const auto&) { return true; });
}

}  // namespace

TEST_CASE("samples lie within the limits at the (s, beta, theta) of their unit points", "[workspace]") {
  // Sampled per section: beta and theta (bending in any plane), a signed beta (in a fixed
  // plane) or nothing (straight), then s when the arc length is a variable.
  const std::vector<std::vector<Chart>> robots = {
      {Chart::paper, Chart::inextensible, Chart::planar},
      {Chart::exponential, Chart::exponential_extensible, Chart::planar_extensible},
      {Chart::prismatic, Chart::paper, Chart::prismatic}};
  require_every_kind(robots);
  for (const auto& kinds : robots)
    for (const auto angles : {ccr::AngleConvention::absolute, ccr::AngleConvention::relative}) {
      if (angles == ccr::AngleConvention::relative && !takes_relative_angles(kinds)) continue;
      INFO(ccr::to_string(kinds[0]) << "+" << ccr::to_string(kinds[1]) << "+" << ccr::to_string(kinds[2]));
      const Model model = ccr_test::build<ccr::Dynamic>(limited(kinds, angles));
      int expected_dimensions = 0;
      for (const Chart c : kinds)
        expected_dimensions += (bending(c) == ccr::Bending::any_plane ? 2 : bending(c) == ccr::Bending::fixed_plane ? 1 : 0) +
                               (ccr::is_extensible(c) ? 1 : 0);
      for (const auto method : {ccr::Sampling::uniform, ccr::Sampling::halton, ccr::Sampling::grid}) {
        const ccr::ConfigurationSampler<double, ccr::Dynamic> sampler(model, method, 700, 5);
        const int D = sampler.dimensions(), m = model.dof();
        CHECK(D == expected_dimensions);
        std::vector<double> Q(static_cast<std::size_t>(sampler.size() * m)), u(static_cast<std::size_t>(D));
        sampler.configurations(0, sampler.size(), Q.data());
        ccr::KinematicsData<double, ccr::Dynamic> kin(model);
        for (long k = 0; k < sampler.size(); ++k) {
          const Eigen::Map<const Eigen::VectorXd> q(Q.data() + k * m, m);
          REQUIRE(ccr::forward_kinematics(model, kin, q) != ccr::Status::invalid_input);
          sampler.unit_point(k, u.data());
          int d = 0;
          for (int i = 0; i < model.n; ++i) {
            const ccr::SectionState<double>& st = kin.sections[i];
            const ccr::Bending b = bending(kinds[std::size_t(i)]);
            const double a = b == ccr::Bending::none ? 0.0 : u[std::size_t(d++)];
            const double t = b == ccr::Bending::any_plane ? u[std::size_t(d++)] : 0.0;
            const double s = ccr::is_extensible(kinds[std::size_t(i)]) ? model.s_min[i] + u[std::size_t(d++)] * (model.s_max[i] - model.s_min[i])
                                                                   : model.lengths[i];
            const double hi = std::min(1.1, (1 - 1e-6) / 0.008 * s);
            CHECK(st.s == Approx(s).epsilon(1e-12));
            CHECK(st.s >= model.s_min[i] * (1 - 1e-12));
            CHECK(st.s <= model.s_max[i] * (1 + 1e-12));
            CHECK(st.beta <= hi * (1 + 1e-12));
            if (b == ccr::Bending::none) {  // straight
              CHECK(st.beta == 0.0);
            } else if (b == ccr::Bending::fixed_plane) {  // signed bend along the fixed plane
              const double bend = st.u * std::cos(0.7) + st.v * std::sin(0.7);
              CHECK(bend == Approx((2 * a - 1) * hi).margin(1e-12));
            } else {
              CHECK(st.beta == Approx(a * hi).margin(1e-12));
              const double theta = 2 * kPi * t - kPi;
              CHECK(std::remainder(std::atan2(st.v, st.u) - theta, 2 * kPi) == Approx(0).margin(1e-9));
            }
          }
        }
      }
    }
}

TEST_CASE("grid, Halton and uniform points", "[workspace]") {
  const Model model = ccr_test::build<ccr::Dynamic>(limited({Chart::inextensible}, ccr::AngleConvention::absolute));
  double u[2];
  SECTION("a grid of floor(K^(1/D)) cell midpoints per parameter") {
    const ccr::ConfigurationSampler<double, ccr::Dynamic> grid(model, ccr::Sampling::grid, 150);
    REQUIRE(grid.size() == 144);  // 12 x 12
    REQUIRE(grid.per_dimension() == 12);
    grid.unit_point(0, u);
    CHECK(u[0] == 0.5 / 12);
    CHECK(u[1] == 0.5 / 12);
    grid.unit_point(12 * 5 + 3, u);
    CHECK(u[0] == 3.5 / 12);
    CHECK(u[1] == 5.5 / 12);
  }
  SECTION("the Halton sequence in bases 2 and 3, from its second point; shifted by a seed") {
    const ccr::ConfigurationSampler<double, ccr::Dynamic> halton(model, ccr::Sampling::halton, 10);
    const double expected[][2] = {{0.5, 1.0 / 3}, {0.25, 2.0 / 3}, {0.75, 1.0 / 9}, {0.125, 4.0 / 9}};
    for (int k = 0; k < 4; ++k) {
      halton.unit_point(k, u);
      CHECK(u[0] == Approx(expected[k][0]).epsilon(1e-15));
      CHECK(u[1] == Approx(expected[k][1]).epsilon(1e-15));
    }
    const ccr::ConfigurationSampler<double, ccr::Dynamic> shifted(model, ccr::Sampling::halton, 10, 3);
    double v[2];
    shifted.unit_point(0, v);
    halton.unit_point(1, u);
    double w[2];
    shifted.unit_point(1, w);
    for (int d = 0; d < 2; ++d) {  // one shift for every point, modulo 1
      CHECK(v[d] != Approx(expected[0][d]));
      CHECK(std::remainder(w[d] - u[d] - (v[d] - expected[0][d]), 1.0) == Approx(0).margin(1e-12));
    }
  }
  SECTION("uniform: reproducible from the seed, independent of the chunking, mean 1/2") {
    const ccr::ConfigurationSampler<double, ccr::Dynamic> a(model, ccr::Sampling::uniform, 20000, 11),
        b(model, ccr::Sampling::uniform, 20000, 12);
    std::vector<double> all(20000 * 2), one(2);
    a.configurations(0, 20000, all.data());
    a.configurations(1234, 1, one.data());
    CHECK(one[0] == all[2 * 1234]);
    CHECK(one[1] == all[2 * 1234 + 1]);
    b.configurations(1234, 1, one.data());
    CHECK(one[0] != all[2 * 1234]);
    double mean[2] = {0, 0};
    for (long k = 0; k < 20000; ++k) {
      a.unit_point(k, u);
      for (int d = 0; d < 2; ++d) mean[d] += u[d] / 20000;
    }
    for (double x : mean) CHECK(std::abs(x - 0.5) < 5 * std::sqrt(1.0 / 12 / 20000));  // 5 standard errors
  }
}

TEST_CASE("infinite limits are refused naming the field, unless a box is given", "[workspace]") {
  ccr::RobotSpec<double> spec;
  spec.lengths = {0.3, 0.4};
  spec.chart = Chart::inextensible;
  const Model free = ccr_test::build<ccr::Dynamic>(spec);  // no cables: no curvature limit either
  auto message = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const ccr::Error& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(message([&] { ccr::sampling_ranges(free); }), Catch::Contains("limits[1].beta_max = inf"));
  const std::vector<ccr::SampleRange<double>> box = {{1.0, 0, 0}, {0.5, 0, 0}};
  CHECK(ccr::sampling_ranges(free, box)[1].beta_max == 0.5);
  CHECK_THAT(message([&] { ccr::sampling_ranges(free, {{1.0, 0, 0}, {-1.0, 0, 0}}); }),
             Catch::Contains("box[2].beta_max = -1.000000: must be finite and > 0 rad"));
  CHECK_THAT(message([&] { ccr::sampling_ranges(free, {{1.0, 0, 0}}); }), Catch::Contains("box: give one range per section (2)"));
  spec.chart = Chart::exponential_extensible;
  spec.limits = {{1.0}, {1.0}};
  const Model stretchy = ccr_test::build<ccr::Dynamic>(spec);
  CHECK_THAT(message([&] { ccr::sampling_ranges(stretchy); }), Catch::Contains("limits[1].s_max = inf"));
  ccr::WorkspaceOptions<double> o;
  o.box = {{1.0, 0.1, 0.3}, {1.0, 0.2, 0.5}};
  o.samples = 100;
  o.cables = true;
  CHECK_THAT(message([&] { explore(stretchy, o); }),
             Catch::Contains("cables: the model has no cables"));
  o.cables = false;
  o.voxel = 1e-4;
  o.max_voxels = 50;
  CHECK_THAT(message([&] { explore(stretchy, o); }),
             Catch::Contains("max_voxels = 50: more voxels of 0.000100 m are occupied"));
  o.voxel = -1;
  CHECK_THAT(message([&] { explore(stretchy, o); }),
             Catch::Contains("voxel = -1.000000: must be > 0 and <= 1e90 m"));
  o.voxel = 1e300;  // its cube overflows: an infinite volume
  CHECK_THAT(message([&] { explore(stretchy, o); }), Catch::Contains("must be > 0 and <= 1e90 m"));
}

namespace {

/// Simpson's rule for f on [a, b] (2000 intervals).
template <typename F>
double simpson(F&& f, double a, double b) {
  const int n = 2000;
  double sum = f(a) + f(b);
  for (int j = 1; j < n; ++j) sum += (j % 2 ? 4 : 2) * f(a + (b - a) * j / n);
  return sum * (b - a) / (3 * n);
}

double sinc(double x) { return x == 0 ? 1.0 : std::sin(x) / x; }

/// One section of the given kind, L0 = s2, bend beta in [0, B], s in [s1, s2] when extensible.
Model one_section(Chart kind, double s1, double s2, double B) {
  ccr::RobotSpec<double> spec;
  spec.lengths = {s2};
  spec.chart = kind;
  ccr::SectionLimits<double> l;
  l.beta_max = B;
  if (ccr::is_extensible(kind)) {
    l.s_min = s1;
    l.s_max = s2;
  }
  spec.limits = {l};
  spec.base_position = Eigen::Vector3d(0.01, -0.02, 0.3);  // the lattice follows the base
  return ccr_test::build<ccr::Dynamic>(spec);
}

}  // namespace

TEST_CASE("the voxel volume of one extensible section against its solid of revolution", "[workspace]") {
  // One section, arc length s in [s1, s2], bend beta in [0, B], any plane angle. Its tip
  // p = (s / beta) ((1 - cos beta) cos theta, (1 - cos beta) sin theta, sin beta) lies at
  // distance d = s sin(beta / 2) / (beta / 2) from the base, at polar angle phi = beta / 2
  // from the z axis. So the reachable set is, in spherical coordinates (d, phi, psi),
  // phi in [0, B / 2], d in [s1 sinc phi, s2 sinc phi], psi any, and its volume
  //   V = 2 pi / 3 (s2^3 - s1^3) int_0^{B/2} sin(phi) sinc(phi)^3 d phi,
  // the integral by Simpson's rule. The occupancy estimate counts every voxel a sample
  // falls in: once the samples fill the set it exceeds V by the parts outside of the voxels
  // cut by the surface, per unit of its area A on average h |n|_1 / 2 for a surface of
  // normal n through a lattice of edge h, at most h sqrt(3) / 2; A by Pappus' rule on the three
  // boundary curves of the (r, z) profile: the outer and inner arcs d = s sinc(phi) and
  // the cone phi = B / 2.
  const double s1 = 0.12, s2 = 0.2, B = 2.0;
  const double V = 2 * kPi / 3 * (s2 * s2 * s2 - s1 * s1 * s1) *
                   simpson([&](double phi) { return std::sin(phi) * std::pow(sinc(phi), 3); }, 0, B / 2);
  auto arc_area = [&](double s) {  // 2 pi r dl along d(phi) = s sinc(phi)
    return simpson(
        [&](double phi) {
          const double d = s * sinc(phi), dd = phi == 0 ? 0 : s * (std::cos(phi) / phi - std::sin(phi) / (phi * phi));
          return 2 * kPi * d * std::sin(phi) * std::sqrt(d * d + dd * dd);
        },
        0, B / 2);
  };
  const double d1 = s1 * sinc(B / 2), d2 = s2 * sinc(B / 2);
  const double A = arc_area(s1) + arc_area(s2) + kPi * std::sin(B / 2) * (d2 * d2 - d1 * d1);

  const Model model = one_section(Chart::exponential_extensible, s1, s2, B);
  const ccr::WorkspaceOptions<double> o = options(ccr::Sampling::halton, 1500000, 0.004, 2);
  const ccr::WorkspaceSummary w = explore(model, o);
  INFO("V = " << V << " m^3, estimate " << w.volume << " m^3, A = " << A << " m^2");
  CHECK(w.samples == o.samples);
  CHECK(w.status_counts[0] + w.status_counts[2] == o.samples);  // ok or near_singular (beta ~ 0)
  CHECK(w.volume > V);  // the boundary voxels count whole
  CHECK(w.volume < V + A * o.voxel * std::sqrt(3.0) / 2);
  CHECK(std::abs(w.volume - V) < 0.1 * V);
  CHECK(w.hi[2] == Approx(0.3 + s2).margin(1e-4));  // the straight tip at s2
  // The estimate grows with the samples and ends at the volume.
  REQUIRE(w.convergence.size() >= 10);
  CHECK(w.convergence.front().first == 1000);
  for (std::size_t j = 1; j < w.convergence.size(); ++j) CHECK(w.convergence[j].second >= w.convergence[j - 1].second);
  CHECK(w.convergence.back().first == o.samples);
  CHECK(w.convergence.back().second == w.volume);
  CHECK(w.convergence.front().second < 0.5 * V);  // 1000 samples fill few of its 10^5 voxels
  // The boundary excess grows like h, so the Richardson extrapolation 2 V(h) - V(2 h) of the
  // volume with voxels of 2 h (the same lattice origin: a run at 2 h occupies the same)
  // removes most of it. What remains here is mostly the voxels of 4 mm that 1.5 x 10^6
  // samples leave empty (docs/workspace.md): -4.9 % against the raw +7.7 %.
  INFO("coarse " << w.coarse_volume << " m^3, corrected " << w.corrected_volume << " m^3");
  CHECK(w.coarse_volume > w.volume);
  CHECK(w.corrected_volume == 2 * w.volume - w.coarse_volume);
  CHECK(std::abs(w.corrected_volume - V) < 0.05 * V);
  CHECK(std::abs(w.corrected_volume - V) < 0.7 * (w.volume - V));
  const ccr::WorkspaceSummary coarse = explore(model, options(ccr::Sampling::halton, 1500000, 2 * o.voxel, 2));
  CHECK(coarse.volume == w.coarse_volume);
  // The voxels of 4 mm the samples have not reached yet: the extrapolation in the samples,
  // from the corrected volume at half of them (a run of half the samples: the same points).
  const ccr::WorkspaceSummary half = explore(model, options(ccr::Sampling::halton, 750000, o.voxel, 2));
  CHECK(w.half_corrected_volume == half.corrected_volume);
  CHECK(w.extrapolated_volume == Approx(w.corrected_volume + (w.corrected_volume - half.corrected_volume) / (std::cbrt(2.0) - 1)));
  INFO("extrapolated " << w.extrapolated_volume << " m^3, needed " << w.samples_needed);
  CHECK(w.saturated);
  CHECK(w.samples_needed == o.samples);
  CHECK(std::abs(w.extrapolated_volume - V) < 0.01 * V);
  // The same with the sections' volume element as the density: within 1 % as well.
  ccr::WorkspaceOptions<double> even = o;
  even.density = ccr::Density::volume;
  const ccr::WorkspaceSummary e = explore(model, even);
  INFO("volume density: raw " << e.volume << ", corrected " << e.corrected_volume << ", extrapolated " << e.extrapolated_volume);
  CHECK(e.saturated);
  CHECK(std::abs(e.extrapolated_volume - V) < 0.01 * V);
  // Too few samples: the voxels are not filled, the extrapolation is far off, and the
  // summary says so with the samples it would need.
  const ccr::WorkspaceSummary few = explore(model, options(ccr::Sampling::halton, 20000, o.voxel, 2));
  INFO("20000 samples: corrected " << few.corrected_volume << ", extrapolated " << few.extrapolated_volume << ", needed "
                                   << few.samples_needed);
  CHECK(std::abs(few.corrected_volume - V) > 0.3 * V);
  CHECK_FALSE(few.saturated);
  CHECK(few.samples_needed >= 2 * few.samples);
  CHECK(few.samples_needed >= 20 * few.coarse_volume / std::pow(o.voxel, 3));  // 20 per voxel under the coarse ones
  CHECK(few.samples_needed <= w.samples);  // which 1.5 x 10^6 samples are enough for
  ccr::WorkspaceOptions<double> few_even = even;
  few_even.samples = 20000;  // here the corrected volume at 10,000 and 20,000 samples is as far below 0
  const ccr::WorkspaceSummary fe = explore(model, few_even);
  INFO("20000 samples, volume density: corrected " << fe.corrected_volume << ", half " << fe.half_corrected_volume);
  CHECK(fe.corrected_volume < -0.3 * V);
  CHECK_FALSE(fe.saturated);
}

TEST_CASE("the corrected volume of an inextensible section's surface goes to zero", "[workspace]") {
  // s = L0 = 0.2 m fixed: the tips lie on the surface d = L0 sinc(phi), phi in [0, 1], of
  // volume zero. Its occupancy volume is about (its area) x h x (a constant), the same
  // constant at 2 h, so the extrapolation cancels it: at 4 and 2 mm at most 1 % of the
  // extensible solid's volume above (s in [0.12, 0.2] m: 4.763e-3 m^3), where the raw
  // estimate is 13 % and 6 % of it and halves with h.
  const double V_solid = 2 * kPi / 3 * (0.2 * 0.2 * 0.2 - 0.12 * 0.12 * 0.12) *
                         simpson([&](double phi) { return std::sin(phi) * std::pow(sinc(phi), 3); }, 0, 1);
  const Model model = one_section(Chart::inextensible, 0.2, 0.2, 2.0);
  const ccr::WorkspaceSummary at4 = explore(model, options(ccr::Sampling::halton, 1000000, 0.004, 2)),
                              at2 = explore(model, options(ccr::Sampling::halton, 1000000, 0.002, 2));
  INFO("V(4 mm) = " << at4.volume << ", corrected " << at4.corrected_volume << "; V(2 mm) = " << at2.volume
                    << ", corrected " << at2.corrected_volume << " m^3; solid " << V_solid);
  CHECK(at4.volume > 0.1 * V_solid);  // the uncorrected estimate is far from 0
  CHECK(std::abs(at4.corrected_volume) <= 0.01 * V_solid);
  CHECK(std::abs(at2.corrected_volume) <= 0.01 * V_solid);
  CHECK(at2.volume < 0.6 * at4.volume);  // the raw estimate halves with h
  // The extrapolation in the samples as well: still at most 1 % of the solid's volume.
  INFO("extrapolated " << at4.extrapolated_volume << " (4 mm), " << at2.extrapolated_volume << " (2 mm)");
  CHECK(std::abs(at4.extrapolated_volume) <= 0.01 * V_solid);
  CHECK(std::abs(at2.extrapolated_volume) <= 0.01 * V_solid);
  CHECK(std::abs(at2.extrapolated_volume) < 0.5 * std::abs(at4.extrapolated_volume));  // going to 0 with h
  CHECK(at4.saturated);
}

TEST_CASE("Density::volume draws s and beta by each section's volume element", "[workspace]") {
  // The density of (s, beta) is |det dp / d(s, beta, theta)| of the section's own tip
  // p = (s / beta) ((1 - cos beta) cos theta, (1 - cos beta) sin theta, sin beta), here by
  // central differences (planar: the in-plane (x, z) by (s, beta)); its s part is s^2 (s),
  // so its beta part is det / s^2 (det / s) at s = 1. The unit point's coordinate must be
  // the cumulative of that density at the sampled value, over its range.
  auto tip = [](double s, double beta, double theta) {
    const double b = std::abs(beta) < 1e-12 ? 1e-12 : beta;
    return Eigen::Vector3d(s / b * (1 - std::cos(b)) * std::cos(theta), s / b * (1 - std::cos(b)) * std::sin(theta),
                           s / b * std::sin(b));
  };
  auto density = [&](double beta, bool planar) {  // |det| at s = 1, theta = 0.3
    const double e = 1e-6;
    Eigen::Matrix3d J;
    J.col(0) = (tip(1 + e, beta, 0.3) - tip(1 - e, beta, 0.3)) / (2 * e);
    J.col(1) = (tip(1, beta + e, 0.3) - tip(1, beta - e, 0.3)) / (2 * e);
    J.col(2) = (tip(1, beta, 0.3 + e) - tip(1, beta, 0.3 - e)) / (2 * e);
    if (!planar) return std::abs(J.determinant());
    const Eigen::Vector3d r(std::cos(0.3), std::sin(0.3), 0);  // in-plane: radial and z
    Eigen::Matrix2d P;
    P << r.dot(J.col(0)), r.dot(J.col(1)), J(2, 0), J(2, 1);
    return std::abs(P.determinant());
  };
  auto cumulative = [&](double beta, bool planar) {
    return simpson([&](double b) { return density(b, planar); }, 0, std::abs(beta));
  };
  const Model model = ccr_test::build<ccr::Dynamic>(
      limited({Chart::exponential_extensible, Chart::planar_extensible, Chart::prismatic}, ccr::AngleConvention::absolute));
  const ccr::ConfigurationSampler<double, ccr::Dynamic> sampler(model, ccr::Sampling::halton, 60, 3, {}, ccr::Density::volume);
  CHECK(sampler.density() == ccr::Density::volume);
  const int D = sampler.dimensions(), m = model.dof();
  std::vector<double> Q(static_cast<std::size_t>(sampler.size() * m)), u(static_cast<std::size_t>(D));
  sampler.configurations(0, sampler.size(), Q.data());
  ccr::KinematicsData<double, ccr::Dynamic> kin(model);
  for (long k = 0; k < sampler.size(); ++k) {
    REQUIRE(ccr::forward_kinematics(model, kin, Eigen::Map<const Eigen::VectorXd>(Q.data() + k * m, m)) !=
            ccr::Status::invalid_input);
    sampler.unit_point(k, u.data());
    const double s1 = model.s_min[0], s2 = model.s_max[0], t1 = model.s_min[1], t2 = model.s_max[1];
    // Section 1 (any plane): u = (a, t, c).
    const ccr::SectionState<double>& a = kin.sections[0];
    const double hi1 = std::min(1.1, (1 - 1e-6) / 0.008 * a.s);
    CHECK((std::pow(a.s, 3) - std::pow(s1, 3)) / (std::pow(s2, 3) - std::pow(s1, 3)) == Approx(u[2]).margin(1e-9));
    CHECK(cumulative(a.beta, false) / cumulative(hi1, false) == Approx(u[0]).margin(1e-4));
    // Section 2 (a fixed plane at 0.7 rad): u = (a, c), the sign from a < 1/2.
    const ccr::SectionState<double>& b = kin.sections[1];
    const double bend = b.u * std::cos(0.7) + b.v * std::sin(0.7), hi2 = std::min(1.1, (1 - 1e-6) / 0.008 * b.s);
    CHECK((b.s * b.s - t1 * t1) / (t2 * t2 - t1 * t1) == Approx(u[4]).margin(1e-9));
    CHECK((bend < 0) == (u[3] < 0.5));
    CHECK(cumulative(bend, true) / cumulative(hi2, true) == Approx(std::abs(2 * u[3] - 1)).margin(1e-4));
    // Section 3 (straight): s uniform, as a line's length element.
    CHECK(kin.sections[2].s == Approx(model.s_min[2] + u[5] * (model.s_max[2] - model.s_min[2])).epsilon(1e-12));
  }
  // So one section's tip is uniform in its solid of revolution (the test above): the share
  // of the tips at polar angle below 1/2 is that of the solid's volume there.
  const Model one = one_section(Chart::exponential_extensible, 0.12, 0.2, 2.0);
  const long K = 100000;
  const ccr::ConfigurationSampler<double, ccr::Dynamic> even(one, ccr::Sampling::halton, K, 0, {}, ccr::Density::volume);
  std::vector<double> q(static_cast<std::size_t>(K * one.dof()));
  even.configurations(0, K, q.data());
  long below = 0;
  ccr::KinematicsData<double, ccr::Dynamic> k1(one);
  for (long k = 0; k < K; ++k) {
    ccr::forward_kinematics(one, k1, Eigen::Map<const Eigen::VectorXd>(q.data() + k * one.dof(), one.dof()));
    const Eigen::Vector3d p = k1.tip_position() - one.base_position;
    below += std::atan2(std::hypot(p.x(), p.y()), p.z()) < 0.5 ? 1 : 0;
  }
  auto shell = [&](double phi_max) {
    return simpson([&](double phi) { return std::sin(phi) * std::pow(sinc(phi), 3); }, 0, phi_max);
  };
  CHECK(double(below) / K == Approx(shell(0.5) / shell(1.0)).margin(0.003));
}

TEST_CASE("dexterity and cable travel against central differences and the single calls", "[workspace]") {
  // The dexterity is that of dp/dxi, xi per section (u, v) = beta (cos theta, sin theta)
  // [rad] and s / L0 when extensible (planar: the signed bend, s / L0): here by central
  // differences of the same robot built in the exponential charts, at the xi read from the
  // sampled configuration's forward kinematics.
  const std::vector<std::vector<Chart>> robots = {{Chart::paper, Chart::paper, Chart::paper},
                                                 {Chart::exponential_extensible, Chart::inextensible, Chart::planar},
                                                 {Chart::inextensible, Chart::planar_extensible},
                                                 {Chart::planar, Chart::planar},
                                                 {Chart::prismatic, Chart::exponential, Chart::prismatic}};
  require_every_kind(robots);
  for (const auto& kinds : robots) {
    for (const auto angles : {ccr::AngleConvention::absolute, ccr::AngleConvention::relative}) {
      if (angles == ccr::AngleConvention::relative && !takes_relative_angles(kinds)) continue;
      const Model model = ccr_test::build<ccr::Dynamic>(limited(kinds, angles));
      // The kind of the same bending and extensibility in (u, v) (fixed-plane and straight
      // kinds are their own).
      std::vector<Chart> exponential_kinds;
      for (const Chart c : kinds)
        exponential_kinds.push_back(bending(c) != ccr::Bending::any_plane ? c
                                    : ccr::is_extensible(c)              ? Chart::exponential_extensible
                                                                         : Chart::exponential);
      const Model twin = ccr_test::build<ccr::Dynamic>(limited(exponential_kinds, ccr::AngleConvention::absolute));
      const int m = model.dof();
      ccr::WorkspaceOptions<double> o;
      o.sampling = ccr::Sampling::uniform;
      o.samples = 40;
      o.seed = 3;
      o.dexterity = o.cables = o.configurations = true;
      o.chunk = 16;  // several chunks
      ccr::KinematicsData<double, ccr::Dynamic> kin(model), probe(twin);
      ccr::CableData<double, ccr::Dynamic> cables(model);
      auto tip = [&](const Eigen::VectorXd& x) {
        ccr::forward_kinematics(twin, probe, x);
        return Eigen::Vector3d(probe.op_tip);
      };
      long seen = 0;
      ccr::explore_workspace(model, o, [&](const ccr::WorkspaceChunk<double>& c) {
        for (long r = 0; r < c.count; ++r, ++seen) {
          const Eigen::Map<const Eigen::VectorXd> q(c.configurations + r * m, m);
          REQUIRE(c.begin + r == seen);
          const ccr::Status status = ccr::forward_kinematics(model, kin, q);
          REQUIRE(status != ccr::Status::invalid_input);
          CHECK(c.status[r] == status);  // the model's, though the one pass is the twin's
          for (int a = 0; a < 3; ++a) CHECK(c.positions[3 * r + a] == Approx(kin.op_tip[a]).margin(1e-14));
          Eigen::VectorXd xi(m), scale = Eigen::VectorXd::Ones(m);
          for (int i = 0; i < model.n; ++i) {
            const ccr::SectionState<double>& st = kin.sections[i];
            const int at = model.offset(i);
            const Chart kind = exponential_kinds[std::size_t(i)];
            if (bending(kind) == ccr::Bending::fixed_plane) {
              xi[at] = st.u * std::cos(0.7) + st.v * std::sin(0.7);
            } else if (bending(kind) == ccr::Bending::any_plane) {
              xi[at] = st.u;
              xi[at + 1] = st.v;
            }
            if (ccr::is_extensible(kind)) {
              xi[model.offset(i + 1) - 1] = st.s;
              scale[model.offset(i + 1) - 1] = model.lengths[i];
            }
          }
          CHECK((tip(xi) - kin.op_tip).norm() < 1e-12);  // the same shape
          Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, m);
          for (int v = 0; v < m; ++v) {
            const Eigen::VectorXd e = Eigen::VectorXd::Unit(m, v) * 1e-6 * std::max(1.0, std::abs(xi[v]));
            J.col(v) = (tip(xi + e) - tip(xi - e)) / (2 * e[v]) * scale[v];
          }
          const Eigen::Matrix3d JJt = J * J.transpose();
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(JJt);
          if (m >= 3) {
            CHECK(c.sigma_min[r] == Approx(std::sqrt(eig.eigenvalues()[0])).epsilon(1e-5));
            CHECK(c.manipulability[r] == Approx(std::sqrt(JJt.determinant())).epsilon(1e-5));
            CHECK(c.sigma_min[r] > 1e-3);  // none of these robots is singular at these samples
          } else {  // two variables: sigma_min of J^T J, no volume of motions
            const Eigen::MatrixXd JtJ = J.transpose() * J;
            CHECK(c.sigma_min[r] == Approx(std::sqrt(JtJ.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff())).epsilon(1e-5));
            CHECK(c.manipulability[r] == 0);
          }
          ccr::cable_lengths(model, kin, cables);
          CHECK(c.travel[r] == Approx(cables.delta.cwiseAbs().maxCoeff()).margin(1e-14));
        }
        return true;
      });
      CHECK(seen == o.samples);
    }
  }
}

TEST_CASE("the summary does not depend on the chunking or the threads, and the callback can stop", "[workspace]") {
  const Model model = ccr_test::build<ccr::Dynamic>(limited({Chart::paper, Chart::paper, Chart::paper}, ccr::AngleConvention::relative));
  ccr::WorkspaceOptions<double> o = options(ccr::Sampling::uniform, 5000, 0.02, 1);
  const ccr::WorkspaceSummary a = explore(model, o);
  o.chunk = 1333;  // enough rows for 2 threads (BatchEvaluator::useful_threads)
  o.threads = 2;
  const ccr::WorkspaceSummary b = explore(model, o);
  CHECK(a.voxels == b.voxels);
  CHECK(a.volume == b.volume);
  CHECK(a.convergence == b.convergence);
  CHECK(a.status_counts == b.status_counts);
  CHECK(a.lo == b.lo);
  CHECK(a.hi == b.hi);
  int calls = 0;
  const ccr::WorkspaceSummary c = ccr::explore_workspace(model, o, [&](const auto&) { return ++calls < 2; });
  CHECK(c.stopped);
  CHECK(c.samples == 2000);  // 1000 to the first convergence checkpoint, then 1000 to the next
}
