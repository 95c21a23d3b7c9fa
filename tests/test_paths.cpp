// Desired paths (ccr/paths.hpp): velocity is the derivative of position, waypoints and
// samples are passed, the paper's path is eq. (24), and check_path rejects bad parameters.
//
// Seeded: std::mt19937 with a fixed seed; the environment variable CCR_TEST_SEED overrides it.
#include <catch2/catch.hpp>

#include "ccr/ccr.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_seed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using ccr::Status;
using Vec3 = Eigen::Vector3d;

std::mt19937 make_rng(const char* what) { return ccr_test::make_rng("test_paths", what, 20240917u); }

double uniform(std::mt19937& g, double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }

Vec3 random_vec(std::mt19937& g, double a) { return Vec3(uniform(g, -a, a), uniform(g, -a, a), uniform(g, -a, a)); }

/// Largest |velocity - central difference of position| / max(1, |velocity|) over the given times,
/// skipping times within `guard` of a knot (where only C1 is promised).
template <typename Path>
double velocity_deviation(const Path& path, const std::vector<double>& ts, const std::vector<double>& knots = {},
                          double guard = 0) {
  double worst = 0;
  // Truncation h^2 |x'''| / 6: the steepest quintic here (|b - a| ~ 3 m over 0.2 s) has
  // |x'''| <= 60 |b - a| / T^3 ~ 2e4 m/s^3, so 4e-9; round-off ~ 2e-16 * 2 m / h ~ 2e-10.
  const double h = 1e-6;
  for (double t : ts) {
    bool near_knot = false;
    for (double k : knots) near_knot = near_knot || std::abs(t - k) < guard;
    if (near_knot) continue;
    const ccr::PathPoint<double> p = ccr::evaluate_path(path, t);
    const Vec3 fd = (ccr::evaluate_path(path, t + h).position - ccr::evaluate_path(path, t - h).position) / (2 * h);
    worst = std::max(worst, (fd - p.velocity).norm() / std::max(1.0, p.velocity.norm()));
  }
  return worst;
}

std::vector<double> random_times(std::mt19937& g, double a, double b, int n) {
  std::vector<double> ts;
  for (int k = 0; k < n; ++k) ts.push_back(uniform(g, a, b));
  return ts;
}

std::vector<double> increasing_times(std::mt19937& g, int n, double t0) {
  std::vector<double> ts = {t0};
  for (int k = 1; k < n; ++k) ts.push_back(ts.back() + uniform(g, 0.2, 1.5));
  return ts;
}

bool mentions(const ccr::BuildResult& r, const std::string& what) {
  return r.status == Status::invalid_input && r.message.find(what) != std::string::npos;
}

}  // namespace

TEST_CASE("paper path is eq. (24) literally, with its derivative as velocity", "[paths]") {
  const ccr::PaperPath<double> path;
  double worst = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = -10.0 + 0.02 * k;
    const ccr::PathPoint<double> p = path(t);
    const Vec3 x(0.6 + 0.2 * std::sin(t), 0.1 + 0.5 * std::cos(t), 0.4 - 0.1 * std::cos(t));
    const Vec3 v(0.2 * std::cos(t), -0.5 * std::sin(t), 0.1 * std::sin(t));
    worst = std::max({worst, (p.position - x).cwiseAbs().maxCoeff(), (p.velocity - v).cwiseAbs().maxCoeff()});
  }
  std::printf("[test_paths] paper path vs eq. (24): largest deviation %.2e m\n", worst);
  CHECK(worst <= 4e-16);
  // A few values written out.
  CHECK(path(0).position.isApprox(Vec3(0.6, 0.6, 0.3), 1e-15));
  CHECK(path(0).velocity.isApprox(Vec3(0.2, 0.0, 0.0), 1e-15));
  const double half_pi = 1.5707963267948966;
  CHECK((path(half_pi).position - Vec3(0.8, 0.1, 0.4)).norm() < 1e-15);
  CHECK((path(half_pi).velocity - Vec3(0.0, -0.5, 0.1)).norm() < 1e-15);
  // float instantiation agrees to float precision
  const ccr::PaperPath<float> pf;
  CHECK((pf(1.25f).position.cast<double>() - path(1.25).position).norm() < 1e-6);
  std::mt19937 g = make_rng("paper path");
  const double dev = velocity_deviation(path, random_times(g, -20, 20, 500));
  std::printf("[test_paths] paper path: |velocity - FD(position)| <= %.2e\n", dev);
  CHECK(dev < 1e-9);
}

TEST_CASE("circle, line, waypoint and sampled paths: velocity is the derivative of position", "[paths]") {
  std::mt19937 g = make_rng("path velocities");
  double worst_circle = 0, worst_line = 0, worst_wp = 0, worst_sampled = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // Circle with random orthonormal axes.
    const Eigen::Vector4d qv(uniform(g, -1, 1), uniform(g, -1, 1), uniform(g, -1, 1), uniform(g, -1, 1));
    const Eigen::Matrix3d R = Eigen::Quaterniond(qv.normalized()).toRotationMatrix();
    ccr::CirclePath<double> c;
    c.center = random_vec(g, 1.0);
    c.e1 = R.col(0);
    c.e2 = R.col(1);
    c.radius = uniform(g, 0.01, 0.5);
    c.omega = uniform(g, -3, 3);
    c.phase = uniform(g, -3, 3);
    REQUIRE(ccr::check_path(ccr::AnyPath<double>(c)).status == Status::ok);
    worst_circle = std::max(worst_circle, velocity_deviation(c, random_times(g, -5, 5, 50)));
    for (double t : random_times(g, -5, 5, 20)) {
      const Vec3 d = c(t).position - c.center;
      CHECK(d.norm() == Approx(c.radius).epsilon(1e-12));
      CHECK(std::abs(d.dot(R.col(2))) < 1e-12);
    }
    // Line with quintic timing, holding still outside [t0, t0 + duration].
    ccr::LinePath<double> l{random_vec(g, 1.0), random_vec(g, 1.0), uniform(g, -1, 1), uniform(g, 0.2, 3)};
    REQUIRE(ccr::check_path(ccr::AnyPath<double>(l)).status == Status::ok);
    worst_line = std::max(worst_line, velocity_deviation(l, random_times(g, l.t0 - 1, l.t0 + l.duration + 1, 100),
                                                         {l.t0, l.t0 + l.duration}, 2e-5));
    CHECK((l(l.t0 - 0.5).position - l.start).norm() == 0.0);
    CHECK(l(l.t0 - 0.5).velocity.norm() == 0.0);
    CHECK((l(l.t0 + l.duration + 0.5).position - l.end).norm() < 1e-15);
    CHECK(l(l.t0 + l.duration + 0.5).velocity.norm() == 0.0);
    CHECK((l(l.t0 + 0.5 * l.duration).position - 0.5 * (l.start + l.end)).norm() < 1e-15);
    // Peak speed of the quintic: 15/8 |end - start| / duration at mid-time.
    CHECK(l(l.t0 + 0.5 * l.duration).velocity.norm() ==
          Approx(15.0 / 8.0 * (l.end - l.start).norm() / l.duration).epsilon(1e-12));
    // Waypoints.
    ccr::WaypointPath<double> w;
    w.times = increasing_times(g, 5, uniform(g, -1, 1));
    for (int k = 0; k < 5; ++k) w.points.push_back(random_vec(g, 1.0));
    REQUIRE(ccr::check_path(ccr::AnyPath<double>(w)).status == Status::ok);
    worst_wp = std::max(worst_wp, velocity_deviation(w, random_times(g, w.times.front() - 1, w.times.back() + 1, 200),
                                                     w.times, 2e-5));
    // Samples.
    ccr::SampledPath<double> s;
    s.times = increasing_times(g, 8, uniform(g, -1, 1));
    for (int k = 0; k < 8; ++k) s.points.push_back(random_vec(g, 1.0));
    REQUIRE(ccr::check_path(ccr::AnyPath<double>(s)).status == Status::ok);
    worst_sampled = std::max(
        worst_sampled, velocity_deviation(s, random_times(g, s.times.front() - 1, s.times.back() + 1, 200), s.times, 2e-5));
  }
  std::printf("[test_paths] |velocity - FD(position)| (relative) <= circle %.2e, line %.2e, waypoints %.2e, samples %.2e\n",
              worst_circle, worst_line, worst_wp, worst_sampled);
  CHECK(worst_circle < 1e-8);
  CHECK(worst_line < 1e-8);
  CHECK(worst_wp < 1e-8);
  CHECK(worst_sampled < 1e-8);
}

TEST_CASE("waypoint path passes its points at their times with zero velocity, on straight segments", "[paths]") {
  std::mt19937 g = make_rng("waypoints");
  for (int trial = 0; trial < 20; ++trial) {
    ccr::WaypointPath<double> w;
    const int n = 2 + trial % 6;
    w.times = increasing_times(g, n, uniform(g, -2, 2));
    for (int k = 0; k < n; ++k) w.points.push_back(random_vec(g, 1.0));
    for (int k = 0; k < n; ++k) {
      const ccr::PathPoint<double> p = w(w.times[k]);
      CHECK((p.position - w.points[k]).norm() < 1e-15);
      CHECK(p.velocity.norm() == 0.0);
      // Velocity tends to zero at the waypoint from both sides: the quintic's speed is
      // 30 tau^2 (1 - tau)^2 |b - a| / T <= 30 (eps / T)^2 |b - a| / T at eps from an end.
      const double eps = 1e-4;
      if (k > 0) {
        const double T = w.times[k] - w.times[k - 1];
        CHECK(w(w.times[k] - eps).velocity.norm() <=
              30 * (eps / T) * (eps / T) * (w.points[k] - w.points[k - 1]).norm() / T);
      }
      if (k + 1 < n) {
        const double T = w.times[k + 1] - w.times[k];
        CHECK(w(w.times[k] + eps).velocity.norm() <=
              30 * (eps / T) * (eps / T) * (w.points[k + 1] - w.points[k]).norm() / T);
      }
    }
    // Between waypoints the tip stays on the segment, moving monotonically toward the next point.
    for (int k = 0; k + 1 < n; ++k) {
      const Vec3 a = w.points[k], b = w.points[k + 1];
      double last = -1;
      for (int j = 1; j < 20; ++j) {
        const double t = w.times[k] + (w.times[k + 1] - w.times[k]) * j / 20.0;
        const Vec3 x = w(t).position;
        const double along = (x - a).dot(b - a) / (b - a).squaredNorm();
        CHECK(((x - a) - along * (b - a)).norm() < 1e-14);
        CHECK(along > last);
        last = along;
      }
    }
    // Clamped outside its time span.
    CHECK((w(w.times.front() - 1).position - w.points.front()).norm() == 0.0);
    CHECK((w(w.times.back() + 1).position - w.points.back()).norm() < 1e-15);
    CHECK(w(w.times.back() + 1).velocity.norm() == 0.0);
  }
}

TEST_CASE("sampled path interpolates its samples and is C1 at the interior samples", "[paths]") {
  std::mt19937 g = make_rng("samples");
  double worst_jump_v = 0, worst_jump_x = 0, worst_tangent = 0;
  for (int trial = 0; trial < 20; ++trial) {
    ccr::SampledPath<double> s;
    const int n = 2 + trial % 9;
    s.times = increasing_times(g, n, uniform(g, -2, 2));
    for (int k = 0; k < n; ++k) s.points.push_back(random_vec(g, 1.0));
    for (int k = 0; k < n; ++k) CHECK((s(s.times[k]).position - s.points[k]).norm() < 1e-15);
    // C1 at the interior samples: position and velocity continuous; the velocity there is the
    // Catmull-Rom tangent (p_{k+1} - p_{k-1}) / (t_{k+1} - t_{k-1}).
    for (int k = 1; k + 1 < n; ++k) {
      const double t = s.times[k], eps = 1e-9;
      const ccr::PathPoint<double> left = s(t - eps), right = s(t + eps), at = s(t);
      worst_jump_x = std::max(worst_jump_x, (left.position - right.position).norm());
      worst_jump_v = std::max(worst_jump_v, (left.velocity - right.velocity).norm() / std::max(1.0, at.velocity.norm()));
      const Vec3 tangent = (s.points[k + 1] - s.points[k - 1]) / (s.times[k + 1] - s.times[k - 1]);
      worst_tangent = std::max(worst_tangent, (at.velocity - tangent).norm() / std::max(1.0, tangent.norm()));
    }
    // Clamped at the ends: it holds the first / last sample outside its span.
    CHECK((s(s.times.front() - 1).position - s.points.front()).norm() == 0.0);
    CHECK(s(s.times.front() - 1).velocity.norm() == 0.0);
    CHECK((s(s.times.back() + 1).position - s.points.back()).norm() == 0.0);
    CHECK(s(s.times.back() + 1).velocity.norm() == 0.0);
  }
  std::printf("[test_paths] sampled path at interior samples: position jump %.2e m, velocity jump %.2e (relative, "
              "over +-1e-9 s), velocity vs Catmull-Rom tangent %.2e\n",
              worst_jump_x, worst_jump_v, worst_tangent);
  CHECK(worst_jump_x < 1e-8);
  CHECK(worst_jump_v < 1e-6);
  CHECK(worst_tangent < 1e-12);

  // Recorded behaviour at the ends (see docs/solver.md): the spline leaves the first sample with
  // the one-sided tangent (p_1 - p_0) / (t_1 - t_0), while before t_0 the path holds still, so the
  // velocity jumps there: the path is C1 inside [t_0, t_N], not across its ends.
  ccr::SampledPath<double> s;
  s.times = {0.0, 1.0, 2.0};
  s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  const Vec3 v_after = s(1e-9).velocity;
  std::printf("[test_paths] sampled path end: velocity %.3f m/s just after t_0, %.3f m/s before t_0\n", v_after.norm(),
              s(-1e-9).velocity.norm());
  CHECK((v_after - Vec3(1, 0, 0)).norm() < 1e-8);
  CHECK(s(-1e-9).velocity.norm() == 0.0);
}

TEST_CASE("AnyPath dispatches to the same values, and evaluating a path allocates nothing", "[paths]") {
  ccr::WaypointPath<double> w{{0.0, 1.0, 3.0}, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)}};
  ccr::SampledPath<double> s{{0.0, 0.5, 1.0, 2.0}, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0), Vec3(0, 0, 1)}};
  ccr::CirclePath<double> c;
  ccr::LinePath<double> l{Vec3(0, 0, 0), Vec3(1, 1, 1), 0.0, 2.0};
  const std::vector<ccr::AnyPath<double>> paths = {ccr::PaperPath<double>{}, c, l, w, s};
  const double ts[] = {-0.5, 0.0, 0.3, 0.77, 1.0, 1.9, 2.5, 4.0};
  for (double t : ts) {
    CHECK(ccr::evaluate_path(paths[0], t).position == ccr::PaperPath<double>{}(t).position);
    CHECK(ccr::evaluate_path(paths[1], t).position == c(t).position);
    CHECK(ccr::evaluate_path(paths[2], t).velocity == l(t).velocity);
    CHECK(ccr::evaluate_path(paths[3], t).position == w(t).position);
    CHECK(ccr::evaluate_path(paths[4], t).velocity == s(t).velocity);
  }
  Vec3 sum = Vec3::Zero();
  std::size_t n = 0;
  {
    ccr_test::AllocationGuard guard;
    for (const ccr::AnyPath<double>& p : paths)
      for (double t : ts) sum += ccr::evaluate_path(p, t).position + ccr::evaluate_path(p, t).velocity;
    for (double t : ts) sum += w(t).position + s(t).velocity + l(t).position + c(t).velocity;
    n = guard.count();
  }
  CHECK(sum.allFinite());
  CHECK(n == 0);
}

TEST_CASE("check_path rejects bad path parameters with a message naming the path", "[paths]") {
  using Any = ccr::AnyPath<double>;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(ccr::check_path(Any(ccr::PaperPath<double>{})).status == Status::ok);

  // Circle: orthonormal axes, positive radius, finite values.
  ccr::CirclePath<double> c;
  CHECK(ccr::check_path(Any(c)).status == Status::ok);
  c.e2 = Vec3(0.1, 1, 0).normalized();  // unit but not orthogonal to e1
  CHECK(mentions(ccr::check_path(Any(c)), "orthonormal"));
  c = {};
  c.e1 = Vec3(2, 0, 0);  // orthogonal but not unit
  CHECK(mentions(ccr::check_path(Any(c)), "orthonormal"));
  c = {};
  c.e1 = Vec3(nan, 0, 0);
  CHECK(mentions(ccr::check_path(Any(c)), "path (circle)"));
  c = {};
  c.radius = 0;
  CHECK(mentions(ccr::check_path(Any(c)), "radius"));
  c = {};
  c.radius = -0.1;
  CHECK(mentions(ccr::check_path(Any(c)), "radius"));
  c = {};
  c.omega = nan;
  CHECK(mentions(ccr::check_path(Any(c)), "path (circle)"));

  // Line: positive, finite duration; finite points.
  ccr::LinePath<double> l{Vec3(0, 0, 0), Vec3(1, 0, 0), 0.0, 1.0};
  CHECK(ccr::check_path(Any(l)).status == Status::ok);
  for (double d : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    l.duration = d;
    CAPTURE(d);
    CHECK(mentions(ccr::check_path(Any(l)), "duration"));
  }
  l = {Vec3(0, 0, 0), Vec3(nan, 0, 0), 0.0, 1.0};
  CHECK(mentions(ccr::check_path(Any(l)), "path (line)"));

  // Waypoints and samples: at least 2, as many points as times, strictly increasing finite times.
  auto check_samples = [](auto path, const char* name) {
    using P = decltype(path);
    P p = path;
    CHECK(ccr::check_path(Any(p)).status == Status::ok);
    p.times = {0.0, 1.0, 1.0};  // repeated time
    CHECK(mentions(ccr::check_path(Any(p)), "increase strictly"));
    p.times = {0.0, 2.0, 1.0};  // decreasing
    CHECK(mentions(ccr::check_path(Any(p)), "increase strictly"));
    CHECK(mentions(ccr::check_path(Any(p)), name));
    p.times = {0.0, 1.0};  // 2 times, 3 points
    CHECK(mentions(ccr::check_path(Any(p)), "2 times but 3 points"));
    p.times = {0.0, 1.0, 2.0, 3.0};
    CHECK(mentions(ccr::check_path(Any(p)), "4 times but 3 points"));
    p.times = {0.0, std::numeric_limits<double>::quiet_NaN(), 2.0};
    CHECK(mentions(ccr::check_path(Any(p)), "not finite"));
    p = path;
    p.times = {0.0};
    p.points = {Vec3(0, 0, 0)};
    CHECK(mentions(ccr::check_path(Any(p)), "at least 2"));
    p = path;
    p.points[1] = Vec3(0, std::numeric_limits<double>::infinity(), 0);
    CHECK(mentions(ccr::check_path(Any(p)), "finite"));
  };
  const std::vector<double> times = {0.0, 1.0, 2.0};
  const std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  check_samples(ccr::WaypointPath<double>{times, points}, "path (waypoints)");
  check_samples(ccr::SampledPath<double>{times, points}, "path (samples)");
}
