// ccr::detail::sincos (ccr/detail/sincos.hpp): the merged sine and cosine of the hot path,
// against long double std::sin / std::cos over its whole domain, in ulp of the double result:
//   |x| <= pi/4 (kernel only: within 1 ulp), |x| <= 2 pi and |x| up to 2^19 pi/2 (the
//   four-part reduction, log-uniform), the reduction's edges (multiples of pi/4 and pi/2,
//   where sin or cos is smallest, and their neighbours): within 2 ulp (the reduced argument
//   is rounded once; measured at most 1.8); beyond, the libm fallback (within 1 ulp);
//   float, its own single-precision kernel, against the correctly rounded value (within
//   1 ulp on the kernel's interval, 2 ulp after the reduction).
// Also: the SSE2 kernel (sine and cosine polynomials side by side) gives bit for bit what
// fdlibm's scalar kernel gives, and non-finite arguments give NaN as std::sin does.
//
// Seeded: std::mt19937 with a fixed seed; the environment variable CCR_TEST_SEED overrides it.
#include <catch2/catch.hpp>

#include "ccr/detail/sincos.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "support/test_seed.hpp"

namespace {

std::mt19937 make_rng(const char* what) { return ccr_test::make_rng("test_sincos", what, 20240917u); }

/// |value - ref| in units of the spacing of doubles at ref (an ulp of the double result).
double ulp_error(double value, long double ref) {
  const double r = static_cast<double>(ref);
  const double spacing = r == 0.0 ? std::numeric_limits<double>::denorm_min()
                                  : std::nextafter(std::abs(r), std::numeric_limits<double>::infinity()) - std::abs(r);
  return static_cast<double>(std::abs(static_cast<long double>(value) - ref) / spacing);
}

struct Worst {
  double ulp = 0;
  double at = 0;
  void add(double x, double e) {
    if (e > ulp) {
      ulp = e;
      at = x;
    }
  }
};

/// Worst sin and cos errors over xs.
void measure(const std::vector<double>& xs, Worst& ws, Worst& wc) {
  for (const double x : xs) {
    double s, c;
    ccr::detail::sincos(x, s, c);
    const long double xl = x;
    ws.add(x, ulp_error(s, std::sin(xl)));
    wc.add(x, ulp_error(c, std::cos(xl)));
  }
}

void report(const char* domain, const Worst& ws, const Worst& wc) {
  std::printf("[test_sincos] %-44s sin %.3f ulp (at %.17g), cos %.3f ulp (at %.17g)\n", domain, ws.ulp, ws.at,
              wc.ulp, wc.at);
}

/// fdlibm's __kernel_sin / __kernel_cos as scalar code: what the kernel must equal bit for bit.
ccr::detail::SinCos fdlibm_kernel(double r) {
  using namespace ccr::detail::sincos_constants;
  const double z = r * r;
  const double ps = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  const double pc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return {r + r * z * (S1 + z * ps), w + (((1.0 - w) - hz) + z * pc)};
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

constexpr double kPi = 3.14159265358979323846;

}  // namespace

TEST_CASE("sincos: within 1 ulp (kernel) and 2 ulp (reduced) of long double sin and cos", "[sincos]") {
  std::mt19937 g = make_rng("domain");
  const double limit = ccr::detail::sincos_constants::kLimit;
  struct Domain {
    const char* name;
    std::vector<double> xs;
    double bound;  ///< [ulp]
  };
  std::vector<Domain> domains;
  auto uniform = [&g](double a, double b, int count) {
    std::uniform_real_distribution<double> u(a, b);
    std::vector<double> xs(static_cast<std::size_t>(count));
    for (double& x : xs) x = u(g);
    return xs;
  };
  domains.push_back({"|x| <= pi/4 (kernel only)", uniform(-kPi / 4, kPi / 4, 200000), 1.0});
  domains.push_back({"|x| <= 2 pi", uniform(-2 * kPi, 2 * kPi, 200000), 2.0});
  {
    // Log-uniform magnitudes from 1e-300 to the reduction limit, both signs.
    std::vector<double> xs = uniform(std::log(1e-300), std::log(limit), 200000);
    std::uniform_int_distribution<int> sign(0, 1);
    for (double& x : xs) x = (sign(g) ? 1.0 : -1.0) * std::exp(x);
    domains.push_back({"1e-300 <= |x| <= 2^19 pi/2 (log-uniform)", xs, 2.0});
  }
  {
    // The edges of the reduction: k pi/4 (quadrant and fast-path boundaries) and k pi/2 (zeros
    // of sin or cos, where the reduced argument is smallest), each with 8 neighbours per side.
    std::vector<double> xs;
    for (long k = -4000; k <= 4000; ++k) {
      for (const double base : {k * (kPi / 4), k * 1048.0 * (kPi / 2)}) {
        if (std::abs(base) > limit) continue;
        double lo = base, hi = base;
        xs.push_back(base);
        for (int j = 0; j < 8; ++j) {
          lo = std::nextafter(lo, -1e300);
          hi = std::nextafter(hi, 1e300);
          xs.push_back(lo);
          xs.push_back(hi);
        }
      }
    }
    for (const double x : {0.0, -0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                           ccr::detail::sincos_constants::kPiOver4, limit, -limit, std::nextafter(limit, 0.0)})
      xs.push_back(x);
    domains.push_back({"k pi/4 and k 1048 pi/2, 8 neighbours each side", xs, 2.0});
  }
  domains.push_back({"2^19 pi/2 < |x| <= 1e6 (libm fallback)", uniform(limit * 1.0000001, 1e6, 20000), 1.0});

  for (const Domain& d : domains) {
    Worst ws, wc;
    measure(d.xs, ws, wc);
    report(d.name, ws, wc);
    INFO(d.name << ": sin " << ws.ulp << " ulp at " << ws.at << ", cos " << wc.ulp << " ulp at " << wc.at);
    CHECK(ws.ulp <= d.bound);
    CHECK(wc.ulp <= d.bound);
  }
}

TEST_CASE("sincos: exact values and symmetries", "[sincos]") {
  double s, c;
  ccr::detail::sincos(0.0, s, c);
  CHECK(same_bits(s, 0.0));
  CHECK(c == 1.0);
  ccr::detail::sincos(-0.0, s, c);
  CHECK(s == 0.0);  // the sign of sin(-0) is not kept (std::sin gives -0)
  CHECK(c == 1.0);
  const double tiny = 1e-200;
  ccr::detail::sincos(tiny, s, c);
  CHECK(s == tiny);
  CHECK(c == 1.0);
  std::mt19937 g = make_rng("symmetry");
  std::uniform_real_distribution<double> u(0.0, 1e4);
  for (int k = 0; k < 10000; ++k) {
    const double x = u(g);
    double sp, cp, sm, cm;
    ccr::detail::sincos(x, sp, cp);
    ccr::detail::sincos(-x, sm, cm);
    INFO("x = " << x);
    CHECK(sm == -sp);  // odd
    CHECK(cm == cp);   // even
  }
}

TEST_CASE("sincos: non-finite arguments give NaN", "[sincos]") {
  for (const double x : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()}) {
    double s = 0, c = 0;
    ccr::detail::sincos(x, s, c);
    CHECK(std::isnan(s));
    CHECK(std::isnan(c));
  }
}

TEST_CASE("sincos: the kernel is fdlibm's, bit for bit, on |r| <= pi/4", "[sincos]") {
  std::mt19937 g = make_rng("kernel");
  std::uniform_real_distribution<double> u(-ccr::detail::sincos_constants::kPiOver4,
                                           ccr::detail::sincos_constants::kPiOver4);
  long mismatches = 0;
  for (int k = 0; k < 200000; ++k) {
    const double r = u(g);
    const ccr::detail::SinCos a = ccr::detail::sincos_kernel(r);
    const ccr::detail::SinCos b = fdlibm_kernel(r);
    if (!same_bits(a.s, b.s) || !same_bits(a.c, b.c)) ++mismatches;
  }
  CHECK(mismatches == 0);
}

TEST_CASE("sincos: float, in single precision, within 1 ulp (kernel) and 2 ulp (reduced) of the rounded value",
          "[sincos]") {
  // The float version has its own kernel (a single-precision FPU computes it without
  // software double): against long double std::sin / std::cos rounded to float, on the
  // kernel's interval, after the four-part reduction up to its limit 8192, at the
  // reduction's edges (multiples of pi/2 and their neighbours), and beyond (libm).
  auto ulps = [](float v, float r) {
    const float spacing = std::nextafter(std::abs(r), std::numeric_limits<float>::infinity()) - std::abs(r);
    return std::abs(double(v) - double(r)) / double(spacing > 0 ? spacing : std::numeric_limits<float>::denorm_min());
  };
  double worst[2] = {0, 0};  // kernel, reduced (and beyond)
  auto check = [&](float x) {
    float s, c;
    ccr::detail::sincos(x, s, c);
    const long double xl = x;
    const float rs = static_cast<float>(std::sin(xl)), rc = static_cast<float>(std::cos(xl));
    double& w = worst[std::abs(x) <= 0.785398163f ? 0 : 1];
    w = std::max({w, ulps(s, rs), ulps(c, rc)});
  };
  std::mt19937 g = make_rng("float");
  std::uniform_real_distribution<float> kernel(-0.785398163f, 0.785398163f), wide(-1e4f, 1e4f);
  for (int k = 0; k < 100000; ++k) {
    check(kernel(g));
    check(wide(g));
    check(wide(g) * 1e-3f);
  }
  for (int k = -5215; k <= 5215; ++k) {  // |k pi/2| <= 8192
    const float edge = static_cast<float>(k * 1.57079632679489661923132169163975144L);
    float below = edge, above = edge;
    for (int d = 0; d < 8; ++d) {
      check(below);
      check(above);
      below = std::nextafter(below, -1e9f);
      above = std::nextafter(above, 1e9f);
    }
  }
  std::printf("[test_sincos] float: %.3f ulp (|x| <= pi/4), %.3f ulp (reduced, |x| <= 1e4, edges) from the "
              "correctly rounded value\n",
              worst[0], worst[1]);
  CHECK(worst[0] <= 1.0);
  CHECK(worst[1] <= 2.0);
  float s = 1, c = 1;
  ccr::detail::sincos(0.0f, s, c);
  CHECK((s == 0.0f && c == 1.0f));
  ccr::detail::sincos(std::numeric_limits<float>::quiet_NaN(), s, c);
  CHECK((std::isnan(s) && std::isnan(c)));
  ccr::detail::sincos(std::numeric_limits<float>::infinity(), s, c);
  CHECK((std::isnan(s) && std::isnan(c)));
}
