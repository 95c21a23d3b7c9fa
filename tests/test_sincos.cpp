// ccr::detail::sincos (ccr/detail/sincos.hpp): the merged sine and cosine of the hot path,
// against long double std::sin / std::cos over its whole domain, in ulp of the double result:
//   |x| <= pi/4 (kernel only: within 1 ulp), |x| <= 2 pi and |x| up to 2^19 pi/2 (the
//   four-part reduction, log-uniform), the reduction's edges (multiples of pi/4 and pi/2,
//   where sin or cos is smallest, and their neighbours): within 2 ulp (the reduced argument
//   is rounded once; measured at most 1.8); beyond, the libm fallback (within 1 ulp);
//   float against the correctly rounded value (within 1 ulp).
// Also: the SSE2 kernel (sine and cosine polynomials side by side) gives bit for bit what
// fdlibm's scalar kernel gives, and non-finite arguments give NaN as std::sin does.
//
// Seeded: std::mt19937 with a fixed seed; the environment variable CCR_TEST_SEED overrides it.
#include <catch2/catch.hpp>

#include "ccr/detail/sincos.hpp"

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

TEST_CASE("sincos: float is the double result rounded, within 1 ulp of float", "[sincos]") {
  std::mt19937 g = make_rng("float");
  std::uniform_real_distribution<float> u(-1e4f, 1e4f);
  double worst_s = 0, worst_c = 0;
  for (int k = 0; k < 200000; ++k) {
    const float x = k < 100000 ? u(g) : u(g) * 1e-4f;
    float s, c;
    ccr::detail::sincos(x, s, c);
    const long double xl = x;
    const float rs = static_cast<float>(std::sin(xl)), rc = static_cast<float>(std::cos(xl));
    auto ulps = [](float v, float r) {
      const float spacing = std::nextafter(std::abs(r), std::numeric_limits<float>::infinity()) - std::abs(r);
      return std::abs(double(v) - double(r)) / double(spacing > 0 ? spacing : std::numeric_limits<float>::denorm_min());
    };
    worst_s = std::max(worst_s, ulps(s, rs));
    worst_c = std::max(worst_c, ulps(c, rc));
  }
  std::printf("[test_sincos] float, |x| <= 1e4: sin %.3f ulp, cos %.3f ulp from the correctly rounded value\n",
              worst_s, worst_c);
  CHECK(worst_s <= 1.0);
  CHECK(worst_c <= 1.0);
}
