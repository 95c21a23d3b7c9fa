// CCR_CABLE_TRAVEL = 0 (built with -DCCR_CABLE_TRAVEL=0): make_model refuses a finite cable
// travel with a message naming the switch, a model given one by hand is not travel-limited
// (the solver's bounds are those of no travel: its projection is never reached), and the
// paper robot without a travel builds and steps as before. Plain main (no Catch2): exit
// code 0 on success.
#include <ccr/ccr.hpp>

#include "plain_check.hpp"

#include <cmath>
#include <string>

namespace {

static_assert(!ccr::kCableTravel, "tests/realtime/travel_switch.cpp is built with -DCCR_CABLE_TRAVEL=0");

using plain_check::check;

using ccr::Status;

}  // namespace

int main() {
  plain_check::program = "travel_switch";
  ccr::RobotSpec<double> spec = ccr::paper_robot<double>();
  ccr::Model<double, 3> model;
  check(ccr::make_model(spec, model).status == Status::ok, "make_model builds the paper robot (no cable travel)");
  check(std::isinf(model.cable_travel), "its cable travel is infinite");

  ccr::RobotSpec<double> limited = spec;
  limited.cable_travel = 0.1;
  ccr::Model<double, 3> unused;
  const ccr::BuildResult refused = ccr::make_model(limited, unused);
  check(refused.status == Status::invalid_input && refused.field.text() == "limits.cable_travel" &&
            refused.message.find("CCR_CABLE_TRAVEL") != std::string::npos,
        "make_model refuses a finite cable travel, naming limits.cable_travel and CCR_CABLE_TRAVEL");

  // A travel set by hand (make_model refuses it) is not enforced: no travel limit, and the
  // solver's per-step bounds are those of a model without one (4 evaluations; 4 (1 + m)
  // solves with the limits enforced, m = 9 joints).
  ccr::Model<double, 3> by_hand = model;
  by_hand.cable_travel = 0.1;
  check(model.cable_count > 0 && !ccr::travel_limited(by_hand), "a finite travel set by hand is not travel-limited");
  ccr::SolverOptions<double> options;
  options.enforce_limits = true;
  ccr::ClikSolver<double, 3> solver(by_hand, options);
  check(solver.max_evaluations_per_step() == 4 && solver.max_solves_per_step() == 4 * (1 + 9),
        "the solver's bounds are those of no travel");

  // The step runs on the paper path and leaves the robot near it.
  ccr::JointVector<double, 3> q(9);
  q << 1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5;
  const ccr::PaperPath<double> path;
  const ccr::IkResult<double> ik = ccr::solve_to(solver, path(0.0).position, q);
  check(ik.status == Status::ok, "the IK reaches the path's start");
  double t = 0.0;
  bool stepped = true;
  for (int k = 0; k < 100; ++k, t += options.dt) stepped = stepped && solver.step(path, t, q) != Status::invalid_input;
  ccr::KinematicsData<double, 3> kin(by_hand);
  check(stepped && ccr::forward_kinematics(by_hand, kin, q) != Status::invalid_input &&
            (kin.tip_position() - path(t).position).norm() < 1e-4,
        "100 steps track the path to 0.1 mm");
  check(solver.last_step().binding_cable == -1, "no cable binds");

  return plain_check::finish();
}
