// What the core does the same way on every target (docs/embedded.md):
//  - the sincos kernel's two versions, the SSE2 one (x86) and the portable scalar one (every
//    other target, and x86 with CCR_SINCOS_PORTABLE): the same results bit for bit where the
//    compiler does not fuse the scalar version's multiply-adds (x86-64 without FMA), within
//    1 ulp where it may (ccr_test::kMayContract: -mfma, -march=native);
//  - the numbers in set-up messages, written without printf (ccr::detail::fixed_text), as
//    the host's printf "%f" writes them (std::to_string), bit patterns of every exponent and
//    values next to a rounding tie.
// Seeded: std::mt19937 with a fixed seed; CCR_TEST_SEED overrides it.
#include <catch2/catch.hpp>

#include <ccr/ccr.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "support/platform.hpp"
#include "support/test_seed.hpp"

namespace {

std::mt19937 make_rng(const char* what) { return ccr_test::make_rng("test_portability", what, 20261217u); }

#if defined(CCR_SINCOS_HAVE_SSE2)
/// |a - b| in ulp of b (0 when both are the same double).
double ulps(double a, double b) {
  if (a == b) return 0;
  const double spacing = std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / spacing;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST_CASE("sincos: the portable kernel equals the SSE2 kernel", "[portability][sincos]") {
  // Bit for bit with separate roundings; a fused multiply-add in the scalar Horner steps
  // rounds once instead of twice: then within 1 ulp.
  const double bound = ccr_test::kMayContract ? 1.0 : 0.0;
  std::mt19937 g = make_rng("kernel");
  const double q = ccr::detail::sincos_constants::kPiOver4;
  std::uniform_real_distribution<double> kernel(-q, q), reduced(-1e4, 1e4);
  long mismatches = 0;
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    // The kernel on |r| <= pi/4, and the whole sin_cos (reduction included) on |x| <= 1e4.
    const double r = kernel(g), x = reduced(g);
    const ccr::detail::SinCos a[2] = {ccr::detail::sincos_kernel<false>(r), ccr::detail::sin_cos<false>(x)};
    const ccr::detail::SinCos b[2] = {ccr::detail::sincos_kernel<true>(r), ccr::detail::sin_cos<true>(x)};
    for (int j = 0; j < 2; ++j) {
      if (!same_bits(a[j].s, b[j].s) || !same_bits(a[j].c, b[j].c)) ++mismatches;
      worst = std::max({worst, ulps(a[j].s, b[j].s), ulps(a[j].c, b[j].c)});
    }
  }
  INFO("mismatches " << mismatches << " of 400000, worst " << worst << " ulp");
  CHECK(worst <= bound);
  if (!ccr_test::kMayContract) CHECK(mismatches == 0);
}
#endif

TEST_CASE("set-up messages: numbers as printf's %f writes them, without printf", "[portability][validation]") {
  std::vector<double> xs = {0.0, -0.0, 0.5, -0.5, 1e-7, 5e-7, 4.9999999e-7, 0.0078125, 1.0000005, 2.5e-6, 1.5e-6,
                            0.9999995, 999999.9999995, 1e15, 9007199254740993.0, 1e16, 1e22, 4294967296.0,
                            18446744073709551616.0, 1e300, std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::mt19937_64 g(ccr_test::test_seed(20261217u));
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int k = 0; k < 50000; ++k) {
    const std::uint64_t bits = g();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isnan(x)) xs.push_back(x);             // every exponent
    xs.push_back(u(g));                               // ordinary values
    xs.push_back(std::round(u(g) * 1e6) / 1e6 + 5e-7);  // next to a tie of the sixth decimal
  }
  long mismatches = 0;
  for (const double x : xs) {
    const std::string ours = ccr::detail::fixed_text(x), printf_f = std::to_string(x);
    if (ours != printf_f && ++mismatches <= 5) {
      INFO("x = " << x);
      CHECK(ours == printf_f);
    }
  }
  CHECK(mismatches == 0);
  CHECK(ccr::detail::fixed_text(std::numeric_limits<double>::quiet_NaN()).find("nan") != std::string::npos);
  CHECK(ccr::detail::num(-0.5f) == "-0.500000");
}

}  // namespace
