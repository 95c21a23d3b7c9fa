// Replays the fuzzer's inputs with the project's own compiler and sanitizer builds:
// every file of tests/fuzz/regressions (one per crash the fuzzer found, plus
// hand-written edge cases) and of the seed corpus tests/fuzz/corpus goes through
// the same harness as the libFuzzer target (tests/fuzz/fuzz_harness.hpp). The
// fuzzer build (clang, CCR_BUILD_FUZZ) replays them too (ctest fuzz_regressions,
// fuzz_corpus); this test keeps them in the Release and ASan + UBSan suites.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_harness.hpp"

namespace fs = std::filesystem;

namespace {

std::string source_dir() {
  if (const char* env = std::getenv("CCR_SOURCE_DIR")) return env;
  return CCR_TEST_SOURCE_DIR;
}

std::vector<fs::path> inputs(const std::string& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(source_dir()) / "tests" / "fuzz" / folder))
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void replay(const std::string& folder) {
  const std::vector<fs::path> files = inputs(folder);
  REQUIRE(!files.empty());
  for (const fs::path& p : files) {
    const std::string bytes = read(p);
    std::vector<std::string> failures;
    ccr_fuzz::run_one(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), source_dir() + "/scenarios",
                      [&](const std::string& what) { failures.push_back(what); });
    INFO(folder << "/" << p.filename().string());
    for (const std::string& f : failures) FAIL_CHECK(f);
    CHECK(failures.empty());
  }
}

std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)ccr::io::parse_scenario_text(toml, "x.toml", overrides);
  } catch (const ccr::Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("fuzz regressions replay without failures", "[fuzz]") { replay("regressions"); }

TEST_CASE("fuzz seed corpus replays without failures", "[fuzz]") { replay("corpus"); }

TEST_CASE("fuzz: arrays in messages are printed element by element", "[fuzz]") {
  // toml++ 3.3's formatter computed static_cast<size_t>(log10(x)) for array elements:
  // undefined for inf, nan, small magnitudes and INT64_MIN (tests/fuzz/regressions/
  // toml_formatter_inf_in_array.toml). Messages now print arrays themselves, on one line.
  CHECK_THAT(error_of("[robot]\nlengths = [0.3]\ntool_rotation_rpy_deg = [inf, 0, 0]\n"),
             Catch::Contains("robot.tool_rotation_rpy_deg: must be finite (got [inf, 0, 0])"));
  CHECK_THAT(error_of("[robot]\nlengths = [0.3]\nbase_rotation_rpy = [nan, 1e-300, -9223372036854775808]\n"),
             Catch::Contains("(got [nan, 1e-300, -9223372036854775808])"));
  const std::string nested = error_of("[robot]\nlengths = [[1e-5, -inf]]\n");
  CHECK_THAT(nested, Catch::Contains("element 1 must be a number (got an array [1"));
  CHECK_THAT(nested, Catch::Contains("e-05, -inf])"));
  std::string many = "[";
  for (int i = 0; i < 100; ++i) many += "1e-7, ";
  const std::string long_array = error_of("[robot]\nlengths = [" + many + "1]]\n");
  CHECK(long_array.find('\n') == std::string::npos);
  CHECK_THAT(long_array, Catch::Contains("..."));
}

TEST_CASE("fuzz: toml++ inputs that break its internal assertions are syntax errors", "[fuzz]") {
  // tests/fuzz/regressions/toml_assert_*.toml: with NDEBUG (as shipped) toml++ reports them.
  CHECK_THAT(error_of("x = 1979-05-27Tm.y.z=1979-05-27T07:32:00Z\n"), Catch::Contains("x.toml: line 1"));
  CHECK_THAT(error_of("x = 1979-05-27Tm.y.z=1979-05-27T07:32:00Z\n"), Catch::Contains("TOML syntax error"));
  // toml_unreachable_non_ascii_whitespace*.toml: U+FC06..U+FEFE where whitespace may stand
  // reaches __builtin_unreachable in toml++ (tests/fuzz/ubsan_ignorelist.txt); as shipped
  // the parser reports it.
  CHECK_THAT(error_of("x = 1 \xef\xb7\xbd\n"), Catch::Contains("x.toml: line 1"));
  CHECK_THAT(error_of("x = 1 \xef\xb7\xbd\n"), Catch::Contains("TOML syntax error"));
  CHECK_THAT(error_of("[robot]\nlengths = [0.3]\n", {"x=1979-05-27Tm.y.z=1979-05-27T07:32:00Z"}),
             Catch::Contains("override 'x=1979-05-27Tm.y.z=1979-05-27T07:32:00Z'"));
}
