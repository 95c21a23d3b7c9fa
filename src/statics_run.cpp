// The statics of a scenario's run, row by row (ccr/io/statics_run.hpp).

#include "ccr/io/statics_run.hpp"

#include <limits>
#include <utility>

#include "ccr/io/trajectory.hpp"
#include "ccr/statics/forward.hpp"
#include "ccr/statics/inverse.hpp"
#include "ccr/statics/strains_from_configuration.hpp"

namespace ccr::io {

struct StaticsRecorder::Impl {
  using Model = ccr::Model<double, Dynamic>;
  using Mechanics = statics::Mechanics<double, Dynamic>;

  Impl(const Scenario& sc, Model built, Mechanics mechanics)
      : load(sc.load),
        model(std::move(built)),
        loaded(std::move(mechanics)),
        unloaded(loaded),
        kinematics(model),
        inverse(model, unloaded),
        forward(model, loaded),
        shape(statics::StrainVector<double, Dynamic>::Zero(loaded.size())),
        x(statics::StrainVector<double, Dynamic>::Zero(loaded.size())),
        tau(CableVector<double, Dynamic>::Zero(model.cable_count)) {
    unloaded.gravity.setZero();
    row.tensions.assign(static_cast<std::size_t>(model.cable_count), 0.0);
  }

  LoadSchedule load;
  Model model;
  Mechanics loaded;    ///< the robot's mechanics, gravity set per row from the load
  Mechanics unloaded;  ///< the same without gravity (the tensions of the kinematic shape)
  KinematicsData<double, Dynamic> kinematics;
  statics::InverseStatics<double, Dynamic> inverse;
  statics::StaticsSolver<double, Dynamic> forward;
  statics::StrainVector<double, Dynamic> shape, x;  ///< q's strains; the loaded equilibrium (warm start)
  CableVector<double, Dynamic> tau;
  StaticsRow row;
};

namespace {

Model<double, Dynamic> model_of(const Scenario& sc) {
  Model<double, Dynamic> model;
  const BuildResult built = make_model(sc.robot, model);
  if (built.status != Status::ok) throw RunError(built.status, sc.source + ": " + built.message);
  return model;
}

statics::Mechanics<double, Dynamic> mechanics_of(const Scenario& sc, const Model<double, Dynamic>& model) {
  statics::Mechanics<double, Dynamic> mech;
  const BuildResult built = statics::make_mechanics(model, sc.robot.mechanics, mech);
  if (built.status != Status::ok) throw RunError(built.status, sc.source + ": " + built.message);
  return mech;
}

}  // namespace

StaticsRecorder::StaticsRecorder(const Scenario& sc) {
  Model<double, Dynamic> model = model_of(sc);
  statics::Mechanics<double, Dynamic> mech = mechanics_of(sc, model);
  impl_ = std::make_unique<Impl>(sc, std::move(model), std::move(mech));
}

StaticsRecorder::~StaticsRecorder() = default;

const StaticsRow& StaticsRecorder::record(const StepRecord<double, Dynamic>& rec) {
  Impl& s = *impl_;
  StaticsRow& row = s.row;
  statics::strains_from_configuration(s.model, s.loaded, rec.q, s.kinematics, s.shape);
  const statics::TensionStatus held = s.inverse.solve(s.shape, statics::TipWrench<double>{}, s.tau);
  Vec3<double> gravity;
  statics::TipWrench<double> wrench;
  s.load.at(rec.t, wrench.force, wrench.moment, gravity);
  s.loaded.gravity = gravity;  // the solvers read the mechanics by reference
  const statics::StaticsStatus status = s.forward.solve(s.tau, wrench, s.x);
  for (int k = 0; k < s.model.cable_count; ++k) row.tensions[static_cast<std::size_t>(k)] = s.tau[k];
  row.tip = s.model.base_position + s.model.base_rotation * s.forward.data().tip.p;
  switch (status) {
    case statics::StaticsStatus::converged: row.status = held == statics::TensionStatus::ok ? 0 : 1; break;
    case statics::StaticsStatus::cap_reached: row.status = 2; break;
    case statics::StaticsStatus::unstable: row.status = 3; break;
    case statics::StaticsStatus::invalid_input:
      row.status = 4;
      row.tip.setConstant(std::numeric_limits<double>::quiet_NaN());
      break;
  }
  return row;
}

}  // namespace ccr::io
