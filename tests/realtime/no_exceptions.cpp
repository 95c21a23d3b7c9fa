// The real-time core without exceptions and RTTI, for float and double.
//
// Built with -fno-exceptions -fno-rtti and CCR_TEST_SCALAR=float or double (default double):
// builds the paper's robot with the non-throwing factory into a fixed-size Model<S, 3> and a
// Model<S, Dynamic>, runs forward_kinematics, tip_jacobians, cable_lengths, cable_jacobian (and
// the O(n) cable products), disk_frames with the hole positions, and checks that every result is
// finite and that known values hold:
// the straight robot's tip is at (0, 0, 1.5) in the exponential chart, and a bent paper-chart tip
// equals the paper's chain (eqs. 8-9) evaluated here with plain rotation matrices. The statics
// (ccr/statics: forward by Newton, the no-load closed form, the inverse with cables that only
// pull) on tdcr-modeling's two-section benchmark robot: the Newton answer without a tip load
// equals the closed form, and the inverse's tensions give back the loaded shape.
// Exit code 0 on success; otherwise non-zero with the reason printed.
// Plain main (no Catch2); includes only <ccr/ccr.hpp>, the statics headers and standard headers.
#include <ccr/ccr.hpp>
#include <ccr/statics/forward.hpp>
#include <ccr/statics/inverse.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#ifndef CCR_TEST_SCALAR
#define CCR_TEST_SCALAR double
#endif

#if defined(__GNUC__) && (defined(__cpp_exceptions) || defined(__EXCEPTIONS))
#error "realtime/no_exceptions.cpp must be compiled with -fno-exceptions"
#endif
#if defined(__GNUC__) && defined(__GXX_RTTI)
#error "realtime/no_exceptions.cpp must be compiled with -fno-rtti"
#endif

namespace {

using S = CCR_TEST_SCALAR;
constexpr bool kFloat = sizeof(S) == sizeof(float);
/// Tolerance on positions of order 1 m.
constexpr S kTol = kFloat ? S(2e-5) : S(1e-12);
constexpr const char* kScalarName = kFloat ? "float" : "double";

int failures = 0;

void fail(const char* what, const std::string& detail = std::string()) {
  std::printf("realtime_no_exceptions (%s): FAILED: %s%s%s\n", kScalarName, what, detail.empty() ? "" : ": ",
              detail.c_str());
  ++failures;
}

template <typename Derived>
bool finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

std::string vec(const ccr::Vec3<S>& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", static_cast<double>(p.x()), static_cast<double>(p.y()),
                static_cast<double>(p.z()));
  return buf;
}

/// The paper's chain, eqs. (8)-(9): T1 r1 + T1 T1y T2 r2 + ..., relative angles, plain rotations.
ccr::Vec3<S> paper_chain_tip(const S* kappa, const S* beta, const S* theta, int n) {
  ccr::Mat3<S> M = ccr::Mat3<S>::Identity();
  ccr::Vec3<S> r0 = ccr::Vec3<S>::Zero();
  for (int i = 0; i < n; ++i) {
    ccr::Mat3<S> Tz, Ty;
    Tz << std::cos(theta[i]), -std::sin(theta[i]), 0, std::sin(theta[i]), std::cos(theta[i]), 0, 0, 0, 1;
    Ty << std::cos(beta[i]), 0, std::sin(beta[i]), 0, 1, 0, -std::sin(beta[i]), 0, std::cos(beta[i]);
    M = (M * Tz).eval();
    r0 += M * ccr::Vec3<S>((1 - std::cos(beta[i])) / kappa[i], 0, std::sin(beta[i]) / kappa[i]);
    M = (M * Ty).eval();
  }
  return r0;
}

/// Kinematics and cables on one model at q; checks statuses and finiteness.
template <int N, typename Q>
void run_all(const ccr::Model<S, N>& model, const Q& q, const char* label, ccr::Vec3<S>* tip_out) {
  ccr::KinematicsData<S, N> kin(model);
  ccr::CableData<S, N> cab(model);
  const int m = model.dof();
  const int c = model.cable_count;
  ccr::TipJacobian<S, N> Jx(3, m), Jw(3, m);
  ccr::CableJacobian<S, N> Jl(c, m);
  ccr::CableVector<S, N> rates(c), y(c);
  ccr::JointVector<S, N> qdot(m), jt(m);
  y.setConstant(S(0.5));
  qdot.setConstant(S(0.1));
  const std::string where(label);

  const ccr::Status fs = ccr::forward_kinematics(model, kin, q);
  if (fs == ccr::Status::invalid_input) return fail("forward_kinematics returned invalid_input", where);
  if (!finite(kin.tip_position()) || !finite(kin.tip_rotation())) fail("non-finite tip", where);
  if (ccr::tip_jacobians(model, kin, Jx, Jw) == ccr::Status::invalid_input) fail("tip_jacobians failed", where);
  if (!finite(Jx) || !finite(Jw)) fail("non-finite tip Jacobian", where);
  if (ccr::cable_lengths(model, kin, cab) == ccr::Status::invalid_input) fail("cable_lengths failed", where);
  if (!finite(cab.length) || !finite(cab.delta) || !finite(cab.delta_bend)) fail("non-finite cable lengths", where);
  if (ccr::cable_jacobian(model, kin, cab, Jl) == ccr::Status::invalid_input) fail("cable_jacobian failed", where);
  if (!finite(Jl)) fail("non-finite cable Jacobian", where);
  if (ccr::cable_length_rates(model, kin, cab, qdot, rates) == ccr::Status::invalid_input)
    fail("cable_length_rates failed", where);
  if (ccr::cable_jacobian_transpose_times(model, kin, cab, y, jt) == ccr::Status::invalid_input)
    fail("cable_jacobian_transpose_times failed", where);
  if (!finite(rates) || !finite(jt)) fail("non-finite cable products", where);
  // Disk frames and holes into inline storage (10 gaps per section: 31 disks, 9 cables).
  ccr::DiskRotations<S, 31> disk_R(3 * ccr::disk_count(model), 3);
  ccr::DiskPositions<S, 31> disk_p(ccr::disk_count(model), 3);
  ccr::HolePositions<S, 9 * 31> holes(ccr::hole_count(model), 3);
  if (ccr::disk_frames(model, kin, disk_R, disk_p, holes) == ccr::Status::invalid_input) fail("disk_frames failed", where);
  if (!finite(disk_R) || !finite(disk_p) || !finite(holes)) fail("non-finite disk frames or holes", where);
  if ((disk_p.row(ccr::disk_count(model) - 1).transpose() - kin.ops[model.n - 1]).norm() > kTol)
    fail("the last disk is not the end of the last section", where);
  // The O(n) products agree with the explicit matrix.
  const S scale = S(1) + Jl.cwiseAbs().maxCoeff();
  if ((rates - Jl * qdot).cwiseAbs().maxCoeff() > S(10) * kTol * scale) fail("J_l_q qdot disagrees with J_l_q", where);
  if ((jt - Jl.transpose() * y).cwiseAbs().maxCoeff() > S(10) * kTol * scale)
    fail("J_l_q^T y disagrees with J_l_q", where);
  if (tip_out) *tip_out = kin.tip_position();
}

template <int N>
void check_model(const char* label) {
  // 1. The paper's robot (paper chart, relative angles, paper cable layout).
  const ccr::RobotSpec<S> paper = ccr::paper_robot<S>();
  ccr::Model<S, N> model;
  const ccr::BuildResult built = ccr::make_model(paper, model);
  if (built.status != ccr::Status::ok) return fail("make_model(paper_robot) failed", built.message);

  // Arc lengths 0.3, 0.5, 0.7 m: kappa = beta / L0.
  const S kappa[3] = {S(0.6) / S(0.3), S(0.75) / S(0.5), S(0.7) / S(0.7)};
  const S beta[3] = {S(0.6), S(0.75), S(0.7)};
  const S theta[3] = {S(0.3), S(-0.4), S(1.1)};
  ccr::JointVector<S, N> q(9);
  for (int i = 0; i < 3; ++i) q.template segment<3>(3 * i) << kappa[i], beta[i], theta[i];
  ccr::Vec3<S> tip;
  run_all(model, q, label, &tip);
  const ccr::Vec3<S> expect = paper_chain_tip(kappa, beta, theta, 3);
  if (!((tip - expect).norm() <= S(10) * kTol))
    fail("paper-chart tip differs from the chain (8)-(9)", std::string(label) + ": " + vec(tip) + " vs " + vec(expect));

  // 2. The same robot in the exponential chart (absolute angles), straight: tip at (0, 0, 1.5).
  ccr::RobotSpec<S> expo = paper;
  expo.chart = ccr::Chart::exponential;
  expo.angles = ccr::AngleConvention::absolute;
  ccr::Model<S, N> straight;
  const ccr::BuildResult b2 = ccr::make_model(expo, straight);
  if (b2.status != ccr::Status::ok) return fail("make_model(exponential) failed", b2.message);
  ccr::JointVector<S, N> zero(straight.dof());
  zero.setZero();
  run_all(straight, zero, label, &tip);
  if (!((tip - ccr::Vec3<S>(0, 0, S(1.5))).norm() <= kTol))
    fail("straight tip is not at (0, 0, 1.5)", std::string(label) + ": " + vec(tip));

  // 3. The non-throwing factory reports a bad spec with a status and a message.
  ccr::RobotSpec<S> bad = expo;
  bad.angles = ccr::AngleConvention::relative;
  const ccr::BuildResult rejected = ccr::make_model(bad, straight);
  if (rejected.status != ccr::Status::invalid_input || rejected.message.find("robot.angles") == std::string::npos)
    fail("make_model did not reject relative angles in the exponential chart", rejected.message);

  // 4. Invalid input is reported by status (kappa = 0 in the paper chart), not by an exception.
  ccr::KinematicsData<S, N> kin(model);
  ccr::JointVector<S, N> q_bad = q;
  q_bad[0] = S(0);
  if (ccr::forward_kinematics(model, kin, q_bad) != ccr::Status::invalid_input) fail("kappa = 0 was accepted", label);

  // 5. The direction task following a direction per sample (slerp in the step).
  ccr::SampledPath<S> path;
  path.times = {S(0), S(0.05)};
  kin.status = ccr::forward_kinematics(model, kin, q);
  path.points = {kin.tip_position(), kin.tip_position()};
  const ccr::Vec3<S> z = kin.tip_rotation().col(2);
  path.orientation.directions = {z, (z + S(0.05) * ccr::Vec3<S>::UnitX()).normalized()};
  if (ccr::check_path(ccr::AnyPath<S>(path)).status != ccr::Status::ok) fail("the sampled directions were refused", label);
  ccr::SolverOptions<S> options;
  options.enforce_limits = false;
  ccr::ClikSolver<S, N, ccr::Task::direction> solver(model, options);
  for (int k = 0; k < 20; ++k)
    if (solver.step(path, S(k) * options.dt, q) == ccr::Status::invalid_input) fail("a direction-task step failed", label);
  if (!finite(solver.task_error()) || !(solver.task_error().norm() < S(1e-2)))
    fail("the direction task lost its turning target", label);
}

/// The statics on tdcr-modeling's benchmark robot (two sections of 0.2 m, NiTi rod of 0.7 mm
/// radius, three cables per section at 10 mm), Model<S, Dynamic>.
void check_statics() {
  namespace st = ccr::statics;
  const S pi = S(3.14159265358979323846);
  ccr::RobotSpec<S> spec;
  spec.lengths = {S(0.2), S(0.2)};
  spec.chart = ccr::Chart::exponential;
  spec.disk_gaps = 10;
  spec.shared_holes = true;  // each section's cables in the same holes (tdcr-modeling's robot)
  for (int j = 1; j <= 2; ++j)
    for (S deg : {S(90), S(-30), S(210)}) spec.cables.push_back({j, S(0.01), deg * pi / S(180)});
  st::SectionMechanics<S> rod;
  rod.youngs_modulus = S(54e9);
  rod.outer_radius = S(0.7e-3);
  spec.mechanics.sections = {rod, rod};
  ccr::Model<S, ccr::Dynamic> model;
  const ccr::BuildResult built = ccr::make_model(spec, model);
  if (built.status != ccr::Status::ok) return fail("make_model(benchmark robot) failed", built.message);
  st::Mechanics<S, ccr::Dynamic> mech;
  const ccr::BuildResult mb = st::make_mechanics(model, spec.mechanics, mech);
  if (mb.status != ccr::Status::ok) return fail("make_mechanics failed", mb.message);

  using X = st::StrainVector<S, ccr::Dynamic>;
  ccr::CableVector<S, ccr::Dynamic> tau(6), back(6);
  tau << S(2), S(0), S(0.5), S(1), S(0), S(0);
  st::StaticsSolver<S, ccr::Dynamic> solver(model, mech);
  // Without a tip load the shape is the closed form's (constant curvature per section).
  X x = X::Zero(mech.size()), closed(mech.size());
  if (solver.solve(tau, st::TipWrench<S>{}, x) != st::StaticsStatus::converged) fail("no-load statics did not converge");
  if (st::no_load_strains(model, mech, tau, closed) != st::StaticsStatus::converged) fail("the closed form failed");
  const S scale = S(1) + closed.cwiseAbs().maxCoeff();
  if (!finite(x) || !((x - closed).cwiseAbs().maxCoeff() <= S(1e3) * kTol * scale))
    fail("Newton without a tip load is not the closed form");
  // With a tip force: the inverse's tensions at that shape give it back.
  st::TipWrench<S> w;
  w.force = ccr::Vec3<S>(S(0.05), S(-0.02), S(0));
  if (solver.solve(tau, w, x) != st::StaticsStatus::converged || !finite(x)) return fail("loaded statics did not converge");
  st::InverseStatics<S, ccr::Dynamic> inverse(model, mech);
  if (inverse.solve(x, w, back) != st::TensionStatus::ok || !finite(back) || back.minCoeff() < S(0))
    return fail("the inverse statics found no tensions that only pull");
  X again = X::Zero(mech.size());
  if (solver.solve(back, w, again) != st::StaticsStatus::converged ||
      !((again - x).cwiseAbs().maxCoeff() <= S(1e3) * kTol * scale))
    fail("the inverse's tensions do not give the shape back");
  // Bad input is a status, not an exception.
  tau[0] = S(-1);
  if (solver.solve(tau, w, x) != st::StaticsStatus::invalid_input) fail("a negative tension was accepted");
}

}  // namespace

int main() {
  check_model<3>("Model<S, 3>");
  check_model<ccr::Dynamic>("Model<S, Dynamic>");
  check_statics();
  if (failures != 0) {
    std::printf("realtime_no_exceptions (%s): %d check(s) failed\n", kScalarName, failures);
    return 1;
  }
  std::printf("realtime_no_exceptions (%s): ok\n", kScalarName);
  return 0;
}
