#pragma once
/// \file fuzz_harness.hpp
/// The one input -> parser harness of the scenario fuzzer (tests/fuzz/fuzz_scenario.cpp)
/// and of the Catch2 test that replays the corpus and the regressions
/// (tests/test_fuzz_regressions.cpp), so both exercise exactly the same calls.
///
/// Input format (any bytes are accepted):
///   - the whole input is the scenario's TOML text;
///   - every line that starts with "#set " (a TOML comment, so the TOML is unchanged)
///     also gives one `--set` override: the rest of that line, up to '\n' (a '\r'
///     stays in it). At most kMaxOverrides are taken.
///
/// What one input does:
///   1. each override text goes through ccr::io::parse_override on its own;
///   2. the TOML with every well-formed override goes through parse_scenario_text
///      (so through parse_override, apply_override and the whole validator);
///   3. when at least one override is well formed, the compiled-in paper scenario
///      gets the same overrides (paper_scenario), so overrides reach the validator
///      from a valid base even when the fuzzed TOML is broken;
///   4. the malformed overrides are given to parse_scenario_text as well: it must
///      reject them with an OverrideError;
///   5. every scenario that parses is printed as JSON (scenario_json), gets its
///      columns, and is run for a few RK4 steps (at most kMaxRunSteps, the start
///      IK capped at kMaxIkIterations): every record whose status is not
///      invalid_input must be finite (no NaN returned silently).
/// ccr::Error is the expected outcome of bad input (its message must not be empty).
/// Anything else (another exception, a broken invariant) is reported through
/// `fail`, which the fuzzer makes abort() and the Catch2 test turns into a failure.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "ccr/io.hpp"

namespace ccr_fuzz {

constexpr std::size_t kMaxOverrides = 16;
constexpr long kMaxRunSteps = 4;
constexpr int kMaxIkIterations = 25;

/// Called with a description when an input breaks an invariant; must not return
/// normally if the caller wants to stop (the fuzzer aborts, the Catch2 test throws).
using FailFn = std::function<void(const std::string&)>;

/// The override lines of an input ("#set " at the start of a line).
inline std::vector<std::string> override_lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  const std::string_view tag = "#set ";
  while (pos < text.size() && out.size() < kMaxOverrides) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    if (line.substr(0, tag.size()) == tag) out.emplace_back(line.substr(tag.size()));
    pos = end + 1;
  }
  return out;
}

/// Checks the error message of an expected failure.
inline void check_error(const ccr::Error& e, const std::string& what, const FailFn& fail) {
  if (std::string(e.what()).empty()) fail(what + ": ccr::Error with an empty message");
}

/// Runs `f`; ccr::Error is fine (returns false), another exception is a failure.
template <typename F>
bool guarded(const std::string& what, const FailFn& fail, F&& f) {
  try {
    f();
    return true;
  } catch (const ccr::Error& e) {
    check_error(e, what, fail);
  } catch (const std::exception& e) {
    fail(what + ": unexpected exception (not ccr::Error): " + e.what());
  } catch (...) {
    fail(what + ": unexpected exception of unknown type");
  }
  return false;
}

inline bool finite_record(const ccr::io::Scenario& sc, const ccr::io::Record& rec, std::string* bad) {
  const std::vector<std::string> cols = ccr::io::trajectory_columns(sc);
  const std::vector<double> row = ccr::io::trajectory_row(sc, rec);
  for (std::size_t c = 0; c < row.size(); ++c)
    if (!std::isfinite(row[c])) {
      *bad = (c < cols.size() ? cols[c] : std::to_string(c)) + " = " + std::to_string(row[c]);
      return false;
    }
  return true;
}

/// What a parsed scenario must survive: JSON, columns and a short run.
inline void exercise(const ccr::io::Scenario& parsed, const std::string& what, const FailFn& fail) {
  guarded(what + ": scenario_json", fail, [&] {
    const std::string json = ccr::io::scenario_json(parsed);
    if (json.empty() || json.front() != '{' || json.back() != '}') fail(what + ": scenario_json is not an object");
  });
  guarded(what + ": columns", fail, [&] {
    const std::string header = ccr::io::csv_header(parsed);
    if (header.rfind("t_s,", 0) != 0) fail(what + ": the CSV header does not start with t_s");
  });
  ccr::io::Scenario sc = parsed;
  const long steps = std::min<long>(sc.steps(), kMaxRunSteps);
  sc.t_end = sc.t0 + static_cast<double>(steps) * sc.solver.dt;
  if (!(sc.t_end > sc.t0)) return;  // the span is below one step at this t0 (round-off): nothing to run
  sc.solver.ik_max_iterations = std::min(sc.solver.ik_max_iterations, kMaxIkIterations);
  guarded(what + ": run", fail, [&] {
    ccr::io::run_scenario(sc, [&](const ccr::io::Record& rec) {
      std::string bad;
      if (rec.status != ccr::Status::invalid_input && !finite_record(sc, rec, &bad))
        fail(what + ": a record with status " + ccr::to_string(rec.status) + " holds a non-finite value: " + bad);
    });
  });
}

/// One fuzz input. `base_dir` resolves relative path.file entries (samples).
inline void run_one(const std::uint8_t* data, std::size_t size, const std::string& base_dir, const FailFn& fail) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> lines = override_lines(text);
  std::vector<std::string> good, bad;
  for (const std::string& line : lines) {
    bool ok = false;
    try {
      const ccr::io::Override o = ccr::io::parse_override(line);
      if (o.keys.empty() || !o.holder.get("value")) fail("parse_override('" + line + "') returned an empty override");
      ok = true;
    } catch (const ccr::io::OverrideError& e) {
      check_error(e, "parse_override", fail);
    } catch (const std::exception& e) {
      fail("parse_override('" + line + "'): unexpected exception (not OverrideError): " + e.what());
    } catch (...) {
      fail("parse_override('" + line + "'): unexpected exception of unknown type");
    }
    (ok ? good : bad).push_back(line);
  }

  ccr::io::Scenario sc;
  if (guarded("parse_scenario_text", fail,
              [&] { sc = ccr::io::parse_scenario_text(text, "fuzz.toml", good, base_dir); }))
    exercise(sc, "fuzz.toml", fail);

  if (!good.empty()) {
    ccr::io::Scenario paper;
    if (guarded("paper_scenario", fail, [&] { paper = ccr::io::paper_scenario(good); }))
      exercise(paper, "paper.toml with the overrides", fail);
  }

  if (!bad.empty()) {
    try {
      (void)ccr::io::parse_scenario_text(text, "fuzz.toml", bad, base_dir);
      fail("parse_scenario_text accepted the malformed override '" + bad.front() + "'");
    } catch (const ccr::io::OverrideError& e) {
      check_error(e, "parse_scenario_text (malformed override)", fail);
    } catch (const ccr::Error& e) {
      fail("parse_scenario_text: a malformed override gave a ccr::Error that is not an OverrideError: " +
           std::string(e.what()));
    } catch (const std::exception& e) {
      fail("parse_scenario_text (malformed override): unexpected exception: " + std::string(e.what()));
    } catch (...) {
      fail("parse_scenario_text (malformed override): unexpected exception of unknown type");
    }
  }
}

}  // namespace ccr_fuzz
