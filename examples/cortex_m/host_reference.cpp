/// \file host_reference.cpp
/// The firmware's run (paper_run.hpp) on the host, in float and in double, printing the
/// same result lines: the reference scripts/check_firmware.py compares the targets with.
/// An independent build of the same source by the host's compiler and libm.

#include <cstdio>

#include "paper_run.hpp"

namespace {

void out(const char* line) { std::fputs(line, stdout); }

template <typename S>
int run(const char* name) {
  report::Line(out).text("ccr host: scalar ").text(name);
  ccr::Model<S, 3> model;
  const ccr::BuildResult built = ccr::make_model(ccr::paper_robot<S>(), model);
  if (built.status != ccr::Status::ok) {
    report::Line(out).text("setup ").text(built.message.c_str());
    return 1;
  }
  paper_run::Run<S> r(model);
  const ccr::Status ik = r.start();
  report::Line(out).text("ik ").text(ccr::to_string(ik)).text(" iterations ").integer(r.ik_iterations);
  for (long k = 0; k < paper_run::kSteps; ++k)
    if (r.step() == ccr::Status::invalid_input || r.track() == ccr::Status::invalid_input) return 1;
  paper_run::report_run(out, r);
  report::Line(out).text("done");
  return 0;
}

}  // namespace

int main() { return run<double>("double") | run<float>("float"); }
