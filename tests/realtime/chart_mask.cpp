// CCR_ENABLED_CHARTS with one chart (built with -DCCR_ENABLED_CHARTS='CCR_CHART(paper)'):
// dispatch_chart never instantiates its function for another chart (a static_assert in the
// function would stop the build), make_model refuses the others with a message naming the
// switch, and a model whose chart was left out gets invalid_input from the per-step calls
// (forward_kinematics, tip_jacobians, the run-time set_section_from_chart) while the paper
// chart works as before. Plain main (no Catch2): exit code 0 on success.
#include <ccr/ccr.hpp>

#include "plain_check.hpp"

#include <string>

namespace {

static_assert(CCR_ENABLED_CHARTS == CCR_CHART(paper), "tests/realtime/chart_mask.cpp is built with -DCCR_ENABLED_CHARTS='CCR_CHART(paper)'");

using plain_check::check;

using ccr::Chart;
using ccr::Status;

static_assert(ccr::chart_enabled(Chart::paper), "paper is compiled in");
static_assert(!ccr::chart_enabled(Chart::inextensible) && !ccr::chart_enabled(Chart::exponential) &&
                  !ccr::chart_enabled(Chart::exponential_extensible),
              "the others are left out");

/// dispatch_chart's function, instantiated for the paper chart only: any other instantiation
/// fails to compile.
int paper_only(Chart chart) {
  return ccr::dispatch_chart(chart, -1, [](auto c) {
    static_assert(decltype(c)::value == Chart::paper, "dispatch_chart instantiated a chart left out");
    return 1;
  });
}

}  // namespace

int main() {
  plain_check::program = "chart_mask";
  check(paper_only(Chart::paper) == 1, "dispatch_chart calls f for the paper chart");
  for (const Chart c : {Chart::inextensible, Chart::exponential, Chart::exponential_extensible})
    check(paper_only(c) == -1, "dispatch_chart returns the fallback for a chart left out");

  const ccr::RobotSpec<double> paper = ccr::paper_robot<double>();
  ccr::Model<double, 3> model;
  check(ccr::make_model(paper, model).status == Status::ok, "make_model builds the paper chart");

  ccr::RobotSpec<double> expo = paper;
  expo.chart = Chart::exponential;
  expo.angles = ccr::AngleConvention::absolute;
  ccr::Model<double, 3> unused;
  const ccr::BuildResult refused = ccr::make_model(expo, unused);
  check(refused.status == Status::invalid_input && refused.field.text() == "robot.chart" &&
            refused.value == "exponential" && refused.message.find("CCR_ENABLED_CHARTS") != std::string::npos,
        "make_model refuses a chart left out, naming robot.chart and CCR_ENABLED_CHARTS");

  // The paper chart: forward kinematics and the Jacobians work.
  ccr::KinematicsData<double, 3> kin(model);
  ccr::JointVector<double, 3> q(9);
  q << 2.0, 0.6, 0.3, 1.5, 0.75, -0.4, 1.0, 0.7, 1.1;
  ccr::TipJacobian<double, 3> Jx(3, 9), Jw(3, 9);
  check(ccr::forward_kinematics(model, kin, q) == Status::ok, "forward_kinematics in the paper chart");
  check(ccr::tip_jacobians(model, kin, Jx, Jw) == Status::ok && Jx.allFinite(), "tip_jacobians in the paper chart");

  // A model whose chart was left out (set by hand: make_model refuses it): invalid_input.
  ccr::Model<double, 3> left_out = model;
  left_out.chart = Chart::exponential;
  ccr::KinematicsData<double, 3> kin2(left_out);
  const ccr::JointVector<double, 3> u = ccr::JointVector<double, 3>::Constant(6, 0.1);
  ccr::TipJacobian<double, 3> Jx2(3, 6), Jw2(3, 6);
  check(ccr::forward_kinematics(left_out, kin2, u) == Status::invalid_input,
        "forward_kinematics refuses a chart left out");
  check(ccr::tip_jacobians(left_out, kin2, Jx2, Jw2) == Status::invalid_input, "tip_jacobians refuses it");
  ccr::SectionState<double> st;
  check(ccr::set_section_from_chart(Chart::exponential, u.data(), 0.0, 0.3, st) == Status::invalid_input,
        "set_section_from_chart (run-time chart) refuses it");
  check(ccr::set_section_from_chart(Chart::paper, q.data(), 0.3, 0.3, st) == Status::ok,
        "set_section_from_chart (run-time chart) evaluates the paper chart");

  return plain_check::finish();
}
