// A consumer of an installed ccr: prints the version and, with the io component,
// runs the first 50 ms of the paper scenario compiled into ccr::io.
#include <ccr/ccr.hpp>
#include <ccr/version.hpp>

#include <cstdio>

#ifdef CCR_DOWNSTREAM_IO
#include <ccr/io.hpp>
#endif

int main() {
  std::printf("ccr %s\n", CCR_VERSION_STRING);
#ifdef CCR_DOWNSTREAM_IO
  const ccr::io::Scenario scenario = ccr::io::paper_scenario({"solver.duration=0.05"});
  long rows = 0;
  const ccr::io::RunSummary summary = ccr::io::run_scenario(scenario, [&rows](const ccr::io::Record&) { ++rows; });
  std::printf("paper scenario: %ld steps, %ld rows, max tracking error %.3g m, status %s\n", summary.steps, rows,
              summary.tracking_error_max, ccr::to_string(summary.worst_status));
  if (summary.steps != 50 || !(summary.tracking_error_max < 1e-5)) return 1;
#endif
  return 0;
}
