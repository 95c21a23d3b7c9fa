// A desired orientation per path point (path_orientation.hpp): slerp of directions and of
// rotations against closed forms (the angle linear in the parameter, the endpoints exact,
// the rates against finite differences), the waypoint and sampled timing, the set-up rules,
// and the direction and pose tasks following a time-varying orientation (no allocation).

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "ccr/ccr.hpp"
#include "ccr/io.hpp"

using ccr::Status;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

namespace {

constexpr double kPi = 3.14159265358979323846;

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// Rotation angle of Ra^T Rb [rad], from the trace.
double rotation_angle(const Mat3& Ra, const Mat3& Rb) {
  const double c = std::max(-1.0, std::min(1.0, ((Ra.transpose() * Rb).trace() - 1) / 2));
  return std::acos(c);
}

/// The axis-angle vector of R (|v| < pi), from the skew part.
Vec3 log_of(const Mat3& R) {
  const double angle = std::acos(std::max(-1.0, std::min(1.0, (R.trace() - 1) / 2)));
  const Vec3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return angle < 1e-12 ? Vec3(w / 2) : Vec3(w * (angle / (2 * std::sin(angle))));
}

/// Rest-to-rest quintic 10 s^3 - 15 s^4 + 6 s^5, written here from its definition.
double quintic(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }

/// The robot of scenarios/direction_task.toml: three extensible sections of 0.2 m.
ccr::RobotSpec<double> s_robot() {
  ccr::RobotSpec<double> spec;
  spec.lengths = {0.2, 0.2, 0.2};
  spec.chart = ccr::Chart::exponential_extensible;
  spec.cables = ccr::constant_disk_cables<double>(3, 0.008);
  for (double L0 : spec.lengths) {
    ccr::SectionLimits<double> l;
    l.s_min = 0.5 * L0;
    l.s_max = 1.5 * L0;
    spec.limits.push_back(l);
  }
  return spec;
}

Vec3 tilted(double angle, double azimuth) {
  return Vec3(std::sin(angle) * std::cos(azimuth), std::sin(angle) * std::sin(azimuth), std::cos(angle));
}

std::string source_dir() {
  if (const char* env = std::getenv("CCR_SOURCE_DIR")) return env;
  return CCR_TEST_SOURCE_DIR;
}

}  // namespace

TEST_CASE("slerp of directions: the angle is linear in u, endpoints exact, rate by finite differences",
          "[orientation][slerp]") {
  const Vec3 a = Vec3(1, 2, 3).normalized(), b = Vec3(-2, 0.5, 1).normalized();
  const double W = angle_between(a, b);
  Vec3 z, z_dot;
  ccr::detail::slerp_direction(a, b, 0.0, 1.0, z, z_dot);
  CHECK(z == a);
  ccr::detail::slerp_direction(a, b, 1.0, 1.0, z, z_dot);
  CHECK(z == b);
  for (double u : {0.1, 0.25, 0.5, 0.8, 0.97}) {
    ccr::detail::slerp_direction(a, b, u, 2.0, z, z_dot);
    CHECK(z.norm() == Approx(1).margin(1e-15));
    CHECK(angle_between(a, z) == Approx(u * W).margin(1e-14));
    CHECK(angle_between(z, b) == Approx((1 - u) * W).margin(1e-14));
    CHECK(std::abs(z.dot(a.cross(b))) < 1e-15);  // on the great circle through a and b
    // z(u(t)) with du/dt = 2: central difference in t.
    const double h = 1e-6;
    Vec3 zp, zm, unused;
    ccr::detail::slerp_direction(a, b, u + 2 * h, 2.0, zp, unused);
    ccr::detail::slerp_direction(a, b, u - 2 * h, 2.0, zm, unused);
    CHECK((z_dot - (zp - zm) / (2 * h)).norm() < 1e-8);
    CHECK(z_dot.norm() == Approx(2 * W).epsilon(1e-12));  // constant angular speed W du/dt
  }
  // Equal neighbours: constant, zero rate.
  ccr::detail::slerp_direction(a, a, 0.4, 1.0, z, z_dot);
  CHECK((z - a).norm() < 1e-15);
  CHECK(z_dot.norm() < 1e-15);
}

TEST_CASE("slerp of rotations: the angle is linear in u, endpoints exact, angular velocity", "[orientation][slerp]") {
  const Quat qa = Quat(Eigen::AngleAxisd(0.7, Vec3(1, -1, 2).normalized()));
  const Quat qb = Quat(Eigen::AngleAxisd(-1.9, Vec3(0.3, 1, 0.2).normalized()));
  const Mat3 Ra = qa.toRotationMatrix(), Rb = qb.toRotationMatrix();
  const double theta = rotation_angle(Ra, Rb);
  Mat3 R;
  Vec3 w;
  ccr::detail::slerp_rotation(qa, qb, 0.0, 1.0, R, w);
  CHECK((R - Ra).norm() < 1e-15);
  ccr::detail::slerp_rotation(qa, qb, 1.0, 1.0, R, w);
  CHECK((R - Rb).norm() < 1e-14);
  // -qb is the same rotation: the same (shorter) arc.
  Quat minus_b = qb;
  minus_b.coeffs() = -qb.coeffs();
  for (double u : {0.2, 0.5, 0.9}) {
    ccr::detail::slerp_rotation(qa, qb, u, 0.5, R, w);
    CHECK(rotation_angle(Ra, R) == Approx(u * theta).margin(1e-13));
    CHECK(rotation_angle(R, Rb) == Approx((1 - u) * theta).margin(1e-13));
    Mat3 R2;
    Vec3 w2;
    ccr::detail::slerp_rotation(qa, minus_b, u, 0.5, R2, w2);
    CHECK((R2 - R).norm() < 1e-14);
    // World angular velocity: R_dot R^T = [w]x, from R(u(t) +- h) with du/dt = 0.5.
    const double h = 1e-6;
    Mat3 Rp, Rm;
    Vec3 unused;
    ccr::detail::slerp_rotation(qa, qb, u + 0.5 * h, 0.5, Rp, unused);
    ccr::detail::slerp_rotation(qa, qb, u - 0.5 * h, 0.5, Rm, unused);
    CHECK((w - log_of(Rp * Rm.transpose()) / (2 * h)).norm() < 1e-8);
    CHECK(w.norm() == Approx(0.5 * theta).epsilon(1e-12));
  }
}

TEST_CASE("sampled directions turn at constant angular speed, waypoint directions with quintic timing",
          "[orientation][paths]") {
  const std::vector<double> times = {1.0, 3.0, 4.0};
  const std::vector<Vec3> points(3, Vec3(0, 0, 0.5));
  const std::vector<Vec3> dirs = {tilted(0, 0), tilted(0.6, 0), tilted(0.6, 1.2)};
  ccr::SampledPath<double> s{times, points};
  s.orientation.directions = dirs;
  ccr::WaypointPath<double> w{times, points};
  w.orientation.directions = dirs;
  REQUIRE(ccr::check_path(ccr::AnyPath<double>(s)).status == Status::ok);
  REQUIRE(ccr::check_path(ccr::AnyPath<double>(w)).status == Status::ok);
  const double W1 = angle_between(dirs[1], dirs[2]);
  ccr::OrientationPoint<double> o;
  for (double t : {1.0, 1.5, 2.2, 2.9, 3.0}) {
    REQUIRE(ccr::evaluate_orientation(s, t, o) == ccr::OrientationKind::direction);
    CHECK(angle_between(dirs[0], o.direction) == Approx(0.6 * (t - 1) / 2).margin(1e-14));
    REQUIRE(ccr::evaluate_orientation(w, t, o) == ccr::OrientationKind::direction);
    CHECK(angle_between(dirs[0], o.direction) == Approx(0.6 * quintic((t - 1) / 2)).margin(1e-14));
  }
  for (double t : {3.25, 3.5, 3.9}) {
    ccr::evaluate_orientation(ccr::AnyPath<double>(s), t, o);
    CHECK(angle_between(dirs[1], o.direction) == Approx(W1 * (t - 3)).margin(1e-14));
    CHECK(o.direction_rate.norm() == Approx(W1).epsilon(1e-12));
  }
  // At the points exactly, and at rest outside the times.
  ccr::evaluate_orientation(s, 3.0, o);
  CHECK(o.direction == dirs[1]);
  ccr::evaluate_orientation(s, 9.0, o);
  CHECK(o.direction == dirs[2]);
  CHECK(o.direction_rate.norm() == 0);
  ccr::evaluate_orientation(w, 0.0, o);
  CHECK(o.direction == dirs[0]);
  CHECK(o.direction_rate.norm() == 0);
  // A path without a track leaves the point untouched.
  ccr::OrientationPoint<double> untouched;
  untouched.direction = Vec3(1, 0, 0);
  CHECK(ccr::evaluate_orientation(ccr::PaperPath<double>{}, 0.3, untouched) == ccr::OrientationKind::none);
  CHECK(untouched.direction == Vec3(1, 0, 0));
}

TEST_CASE("orientation tracks: the set-up rules name the field", "[orientation][validation]") {
  const std::vector<double> times = {0.0, 1.0, 2.0};
  const std::vector<Vec3> points(3, Vec3(0, 0, 0.5));
  auto check = [&](const ccr::OrientationTrack<double>& track) {
    ccr::WaypointPath<double> w{times, points};
    w.orientation = track;
    return ccr::check_path(ccr::AnyPath<double>(w));
  };
  ccr::OrientationTrack<double> t;
  t.directions = {Vec3::UnitZ(), Vec3::UnitX()};
  ccr::BuildResult r = check(t);
  CHECK(r.field.text() == "path.directions");
  CHECK_THAT(r.message, Catch::Contains("2 directions but 3 points (one per point)"));
  t.directions = {Vec3::UnitZ(), Vec3(0, 0, 1.01), Vec3::UnitX()};
  r = check(t);
  CHECK(r.field.text() == "path.directions[2]");
  CHECK_THAT(r.message, Catch::Contains("direction 2 must be a unit vector (norm 1.010000)"));
  t.directions = {Vec3::UnitZ(), Vec3::UnitX(), Vec3(-1, 0, 1e-4).normalized()};
  r = check(t);
  CHECK(r.field.text() == "path.directions[3]");
  CHECK_THAT(r.message, Catch::Contains("directions 2 and 3 are 179.994270 degrees apart; neighbours must be at most "
                                        "179.000000 degrees apart (slerp between antipodal directions has no unique arc)"));
  t.directions = {Vec3::UnitZ(), Vec3::UnitX(), -Vec3::UnitZ()};  // 90 degrees each: fine
  CHECK(check(t).status == Status::ok);
  t.rotations = {Quat::Identity(), Quat::Identity(), Quat::Identity()};
  CHECK_THAT(check(t).message, Catch::Contains("give directions or rotations, not both"));
  t.directions.clear();
  t.rotations[1] = Quat(Eigen::AngleAxisd(kPi * 179.5 / 180, Vec3::UnitY()));
  r = check(t);
  CHECK(r.field.text() == "path.rotations[2]");
  CHECK_THAT(r.message, Catch::Contains("rotations 1 and 2 are 179.500000 degrees apart"));
  t.rotations[1] = Quat(0.5, 0.5, 0.5, 0.6);
  CHECK_THAT(check(t).message, Catch::Contains("rotation 2 must be a unit quaternion [w, x, y, z]"));
}

TEST_CASE("the direction task follows a rotating direction, the pose task a rotating frame, with no allocation",
          "[orientation][clik]") {
  ccr::Model<double, 3> model;
  REQUIRE(ccr::make_model(s_robot(), model).status == Status::ok);
  ccr::SolverOptions<double> o;
  o.gain *= 1.0;  // Kp = 10
  o.limit_gain = 0.5;
  // Samples 1.5 s apart, the tip held at one point: the direction tilts 25 degrees toward +x,
  // turns toward +y, comes back upright (0.29 rad/s at most).
  const std::vector<double> times = {0.0, 1.5, 3.0, 4.5};
  const std::vector<Vec3> points(4, Vec3(0.0, 0.0, 0.57));
  ccr::SampledPath<double> path{times, points};
  const double tilt = 25 * kPi / 180;
  path.orientation.directions = {tilted(0, 0), tilted(tilt, 0), tilted(tilt, kPi / 2), tilted(0, 0)};
  REQUIRE(ccr::check_path(ccr::AnyPath<double>(path)).status == Status::ok);

  SECTION("direction") {
    ccr::ClikSolver<double, 3, ccr::Task::direction> solver(model, o);
    ccr::JointVector<double, 3> q(9);
    q << 0.2, 0.0, 0.2, -0.2, 0.0, 0.2, 0.0, 0.0, 0.2;
    REQUIRE(ccr::solve_to(solver, path, 0.0, q).status != Status::unreachable);
    double worst = 0;
    std::size_t allocated = 0;
    const double dt = o.dt;
    for (long k = 0; k < 4500; ++k) {
      ccr_test::AllocationGuard guard;
      const Status s = solver.step(path, k * dt, q);
      allocated += guard.count();
      REQUIRE(s != Status::invalid_input);
      // The error the step's last stage saw, at t = (k + 1) dt.
      const double eo = solver.task_error().tail<3>().norm();
      worst = std::max(worst, eo);
    }
    CHECK(allocated == 0);
    // With the direction's rate fed forward the lag vanishes; without it, it would be
    // |z_d_dot| / Kp = 0.29 / 10 = 0.03 rad.
    CHECK(worst < 2e-4);
    CHECK(solver.task_error().head<3>().norm() < 1e-4);
    // The tool axis ends upright, where the last sample points.
    const Vec3 z = solver.kinematics().oR_tip.col(2);
    CHECK(angle_between(z, Vec3::UnitZ()) < 1e-4);
    // Recorded: the desired direction is the slerp.
    ccr::StepRecorder<double, 3> recorder(model);
    recorder.record(solver, path, 2.25, q);
    ccr::OrientationPoint<double> expected;
    ccr::evaluate_orientation(path, 2.25, expected);
    CHECK((recorder.last().direction_d - expected.direction).norm() < 1e-15);
    CHECK(angle_between(recorder.last().direction_d, tilted(tilt, 0)) == Approx(angle_between(tilted(tilt, 0), tilted(tilt, kPi / 2)) / 2).margin(1e-12));
  }

  SECTION("pose, and a pose task refuses directions") {
    ccr::ClikSolver<double, 3, ccr::Task::pose> solver(model, o);
    ccr::JointVector<double, 3> q(9);
    q << 0.2, 0.0, 0.2, -0.2, 0.0, 0.2, 0.0, 0.0, 0.2;
    CHECK(solver.step(path, 0.0, q) == Status::invalid_input);  // a direction does not fix a rotation
    CHECK(ccr::solve_to(solver, path, 0.0, q).status == Status::invalid_input);
    ccr::SampledPath<double> frames{times, points};
    for (const Vec3& d : path.orientation.directions)
      frames.orientation.rotations.push_back(Quat::FromTwoVectors(Vec3::UnitZ(), d));
    REQUIRE(ccr::check_path(ccr::AnyPath<double>(frames)).status == Status::ok);
    REQUIRE(ccr::solve_to(solver, frames, 0.0, q).status != Status::unreachable);
    double worst = 0;
    for (long k = 0; k < 4500; ++k) {
      REQUIRE(solver.step(frames, k * o.dt, q) != Status::invalid_input);
      worst = std::max(worst, solver.task_error().tail<3>().norm());
    }
    CHECK(worst < 2e-4);
    ccr::OrientationPoint<double> end;
    ccr::evaluate_orientation(frames, 4.5, end);
    CHECK(rotation_angle(solver.kinematics().oR_tip, end.rotation) < 1e-4);
  }
}

TEST_CASE("scenarios/direction_path.toml: the run follows its directions, the CSV has them", "[orientation][io]") {
  const ccr::io::Scenario sc = ccr::io::load_scenario_file(source_dir() + "/scenarios/direction_path.toml");
  const std::vector<std::string> names = ccr::io::trajectory_columns(sc);
  auto col = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    REQUIRE(it != names.end());
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t eo = col("eo_rad"), dx = col("dx_des"), dz = col("dz_des"), t = col("t_s");
  CHECK(dz == dx + 2);
  CHECK(names[col("status") + 1] == "eo_rad");
  const auto& w = std::get<ccr::WaypointPath<double>>(sc.path);
  double worst = 0;
  long rows = 0;
  const ccr::io::RunSummary sum = ccr::io::run_scenario(sc, [&](const ccr::io::Record& r) {
    const std::vector<double> row = ccr::io::trajectory_row(sc, r);
    worst = std::max(worst, row[eo]);
    // The desired direction: slerp with quintic timing, written here from its definition.
    const double time = row[t];
    std::size_t k = 0;
    while (k + 2 < w.times.size() && time >= w.times[k + 1]) ++k;
    const double u = quintic(std::min(1.0, std::max(0.0, (time - w.times[k]) / (w.times[k + 1] - w.times[k]))));
    const Vec3 a = w.orientation.directions[k], b = w.orientation.directions[k + 1];
    const Vec3 d(row[dx], row[dx + 1], row[dx + 2]);
    CHECK(angle_between(a, d) == Approx(u * angle_between(a, b)).margin(1e-12));
    CHECK(std::abs(d.dot(a.cross(b))) < 1e-12);
    ++rows;
  });
  CHECK(rows == sum.rows);
  CHECK(sum.worst_status != Status::invalid_input);
  CHECK(worst < 1e-3);
  CHECK(sum.tracking_error_max < 1e-3);
}

TEST_CASE("path.directions and path.rotations in a scenario: the bad keys", "[orientation][io]") {
  const std::string head = "[robot]\nlengths = [0.2, 0.2, 0.2]\nchart = \"exponential_extensible\"\n"
                           "[cables]\nlayout = \"constant_disks\"\nradius = 0.008\n"
                           "[path]\ntype = \"waypoints\"\ntimes = [0.0, 1.0]\npoints = [[0, 0, 0.58], [0.02, 0, 0.57]]\n";
  auto error = [&](const std::string& path_lines, const std::string& solver_lines) -> std::string {
    try {
      ccr::io::parse_scenario_text(head + path_lines + "\n[solver]\n" + solver_lines + "\n", "o.toml");
    } catch (const ccr::io::ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  const std::string two = "directions = [[0, 0, 1], [0.34202, 0, 0.93969]]";
  CHECK(error(two, "task = \"direction\"").empty());
  CHECK_THAT(error(two, "task = \"position\""),
             Catch::Contains("line 11: path.directions: needs an orientation task: set solver.task = \"direction\""));
  CHECK_THAT(error(two, "task = \"pose\""), Catch::Contains("path.directions: a direction per point does not fix a "
                                                            "rotation: the pose task needs path.rotations"));
  CHECK_THAT(error(two, "task = \"direction\"\ntarget_direction = [0, 0, 1]"),
             Catch::Contains("path.directions: give path.directions or solver.target_direction (a fixed target), not "
                             "both"));
  CHECK_THAT(error("rotations = [[1, 0, 0, 0], [1, 0, 0, 0]]", "task = \"pose\"\ntarget_rotation_rpy_deg = [0, 0, 5]"),
             Catch::Contains("give path.rotations or solver.target_rotation_rpy_deg (a fixed target), not both"));
  CHECK_THAT(error(two + "\nrotations = [[1, 0, 0, 0], [1, 0, 0, 0]]", "task = \"pose\""),
             Catch::Contains("path.rotations: give path.directions or path.rotations, not both"));
  CHECK_THAT(error("directions = [[0, 0, 1]]", "task = \"direction\""),
             Catch::Contains("path (waypoints): 1 directions but 2 points (one per point)"));
  CHECK_THAT(error("directions = [[0, 0, 1], [0, 0, 2]]", "task = \"direction\""),
             Catch::Contains("path.directions: element 2 must have norm 1 (within 0.001; it is then normalised), got "
                             "[0, 0, 2] of norm 2"));
  CHECK_THAT(error("directions = [[0, 0, 1], [0, 1]]", "task = \"direction\""),
             Catch::Contains("path.directions: element 2 must be a unit vector [x, y, z] (got 2 numbers)"));
  CHECK_THAT(error("directions = [[0, 0, 1], [0, 0, -1]]", "task = \"direction\""),
             Catch::Contains("line 11: path (waypoints): directions 1 and 2 are 180.000000 degrees apart"));
  CHECK_THAT(error("rotations = [[1, 0, 0, 0], [0.5, 0.5, 0.5]]", "task = \"pose\""),
             Catch::Contains("path.rotations: element 2 must be a unit quaternion [w, x, y, z] (got 3 numbers)"));
  // The typed value is normalised: [0, 0.0004, 1.0003] is within 1e-3 of unit length.
  const ccr::io::Scenario sc = ccr::io::parse_scenario_text(
      head + "directions = [[0, 0.0004, 1.0003], [0.34202, 0, 0.93969]]\n[solver]\ntask = \"direction\"\n", "o.toml");
  CHECK(std::get<ccr::WaypointPath<double>>(sc.path).orientation.directions[0].norm() == Approx(1).margin(1e-15));
}
