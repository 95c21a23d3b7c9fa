// ccr_io's statics tables: [mechanics] and [load] parsed and validated (each bad value one
// message naming the key and the rule), and a statics run's columns: the tensions of each
// shape and the loaded tip, checked against the kinematic tip without load and against
// the direction the load pushes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "ccr/columns.hpp"
#include "ccr/io.hpp"

using ccr::io::Scenario;

namespace {

std::string source_dir() {
  if (const char* env = std::getenv("CCR_SOURCE_DIR")) return env;
  return CCR_TEST_SOURCE_DIR;
}
const std::string kTdcr = source_dir() + "/scenarios/statics_tdcr.toml";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ccr::io::parse_scenario_text(text, "bad.toml", overrides);
  } catch (const ccr::Error& e) {
    return e.what();
  }
  return "";
}

/// Two sections with three cables each at 90, -30, 210 deg, and a [mechanics] table to extend.
const std::string kRobot = R"(
[robot]
lengths = [0.2, 0.2]
chart = "exponential"
[cables]
layout = "explicit"
shared_holes = true
list = [
  { section = 1, radius = 0.01, angle_deg = 90.0 }, { section = 1, radius = 0.01, angle_deg = -30.0 },
  { section = 1, radius = 0.01, angle_deg = 210.0 }, { section = 2, radius = 0.01, angle_deg = 90.0 },
  { section = 2, radius = 0.01, angle_deg = -30.0 }, { section = 2, radius = 0.01, angle_deg = 210.0 },
]
[path]
type = "circle"
center = [0.0, 0.0, 0.37]
radius = 0.06
omega = 3.0
[solver]
duration = 0.05
)";
const std::string kMechanics = "[mechanics]\nyoungs_modulus = 54e9\nouter_radius = 0.7e-3\n";

void has(const std::string& message, const std::string& part) {
  INFO(message);
  CHECK(message.find(part) != std::string::npos);
}

/// The values of column `name` over a run's rows.
struct Run {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<double> operator()(const std::string& name) const {
    const std::size_t c = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
    REQUIRE(c < columns.size());
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(r[c]);
    return out;
  }
};

Run run(const Scenario& sc) {
  Run r{ccr::io::trajectory_columns(sc), {}};
  ccr::Columns columns(sc.robot, sc.task, sc.statics());
  ccr::io::StaticsRecorder statics(sc);
  ccr::io::run_scenario(sc, [&](const ccr::io::Record& rec) {
    std::vector<double> row;
    columns.row(rec, row, &statics.record(rec));
    r.rows.push_back(row);
  });
  return r;
}

}  // namespace

TEST_CASE("statics_tdcr.toml: the benchmark robot's mechanics and loads as the file gives them", "[io][statics]") {
  const Scenario sc = ccr::io::load_scenario_file(kTdcr);
  REQUIRE(sc.statics());
  const auto& m = sc.robot.mechanics;
  REQUIRE(m.sections.size() == 2);
  CHECK(m.sections[1].youngs_modulus == 54e9);
  CHECK(m.sections[1].poisson_ratio == 0.3);
  // density 6450 kg/m^3 on a solid rod of 0.7 mm: rho pi r^2.
  CHECK(m.sections[0].mass_per_length == Approx(6450.0 * 3.14159265358979 * 0.49e-6).epsilon(1e-12));
  REQUIRE(m.tensions.size() == 6);
  CHECK(m.tensions[5].tau_max == 20.0);
  // The loads: linear between the times, held after the last.
  Eigen::Vector3d f, mo, g;
  sc.load.at(0.5, f, mo, g);
  CHECK(f.isApprox(Eigen::Vector3d(0.025, 0, 0)));
  CHECK(g == Eigen::Vector3d(0, -9.81, 0));
  sc.load.at(1.5, f, mo, g);
  CHECK(f.isApprox(Eigen::Vector3d(0.025, 0.025, -0.025)));
  sc.load.at(7.0, f, mo, g);
  CHECK(f == Eigen::Vector3d(0, 0.05, -0.05));
  sc.load.at(-1.0, f, mo, g);
  CHECK(f == Eigen::Vector3d::Zero());
  CHECK(mo == Eigen::Vector3d::Zero());
  // The scenario's JSON carries both tables; a kinematic scenario has neither.
  const std::string json = ccr::io::scenario_json(sc);
  CHECK(json.find("\"mechanics\"") != std::string::npos);
  CHECK(json.find("\"gravity_mps2\"") != std::string::npos);
  CHECK(ccr::io::scenario_json(ccr::io::paper_scenario()).find("\"mechanics\"") == std::string::npos);
}

TEST_CASE("statics columns: after every kinematic column, only with a [mechanics] table", "[io][statics][columns]") {
  const Scenario sc = ccr::io::load_scenario_file(kTdcr);
  const std::vector<std::string> names = ccr::io::trajectory_columns(sc);
  const std::vector<std::string> kinematic = ccr::Columns(sc.robot, sc.task).names();
  REQUIRE(names.size() == kinematic.size() + 6 + 4);
  CHECK(std::equal(kinematic.begin(), kinematic.end(), names.begin()));
  const std::vector<std::string> tail(names.end() - 10, names.end());
  CHECK(tail == std::vector<std::string>{"tau1_1_N", "tau1_2_N", "tau1_3_N", "tau2_1_N", "tau2_2_N", "tau2_3_N", "xl_m",
                                         "yl_m", "zl_m", "statics_status"});
  // A layout with the statics columns refuses a row without its statics.
  ccr::Columns columns(sc.robot, sc.task, true);
  ccr::io::Record rec;
  std::vector<double> row;
  CHECK_THROWS_AS(columns.row(rec, row), std::invalid_argument);
}

TEST_CASE("a statics run: without load the tensions hold each shape exactly where the kinematics put it",
          "[io][statics][run]") {
  // No tip wrench, no gravity: the tensions of the shape q, fed back to the forward statics,
  // give back q's shape; its tip is forward kinematics' (a different code path: the
  // exponential chain against the torsion-free arcs).
  const Scenario sc = ccr::io::load_scenario_file(
      kTdcr, {"solver.duration=0.2", "load.tip_force=[0.0, 0.0, 0.0]", "load.gravity=[0.0, 0.0, 0.0]"});
  const Run r = run(sc);
  REQUIRE(r.rows.size() >= 10);
  const std::vector<double> x = r("x_m"), y = r("y_m"), z = r("z_m"), xl = r("xl_m"), yl = r("yl_m"), zl = r("zl_m");
  for (std::size_t k = 0; k < x.size(); ++k) {
    INFO("row " << k);
    CHECK(std::abs(xl[k] - x[k]) < 1e-9);
    CHECK(std::abs(yl[k] - y[k]) < 1e-9);
    CHECK(std::abs(zl[k] - z[k]) < 1e-9);
  }
  for (double s : r("statics_status")) CHECK(s == 0);
  // The tensions: in range, and bending (the tip is off the axis, so some cable pulls).
  double most = 0;
  for (const char* name : {"tau1_1_N", "tau1_2_N", "tau1_3_N", "tau2_1_N", "tau2_2_N", "tau2_3_N"})
    for (double t : r(name)) {
      CHECK(t >= 0);
      CHECK(t <= 20);
      most = std::max(most, t);
    }
  CHECK(most > 0.1);
}

TEST_CASE("a statics run: the robot's weight pulls the loaded tip along gravity", "[io][statics][run]") {
  // Gravity alone along -y of the base frame (the file's), no tip force: every row's loaded
  // tip is below the kinematic one in y, by millimetres (issue 25: 3-38 mm under the
  // benchmark robot's weight), and hardly moves along x and z compared with that.
  const Scenario sc = ccr::io::load_scenario_file(kTdcr, {"solver.duration=0.2", "load.tip_force=[0.0, 0.0, 0.0]"});
  const Run r = run(sc);
  const std::vector<double> y = r("y_m"), yl = r("yl_m");
  for (std::size_t k = 0; k < y.size(); ++k) {
    INFO("row " << k << ": y " << y[k] << ", loaded " << yl[k]);
    CHECK(y[k] - yl[k] > 1e-3);
    CHECK(y[k] - yl[k] < 0.05);
  }
  for (double s : r("statics_status")) CHECK(s == 0);
}

TEST_CASE("bad [mechanics] and [load] tables: one message naming the key and the rule", "[io][statics][errors]") {
  const std::string ok = kRobot + kMechanics;
  CHECK(error_of(ok).empty());
  // [mechanics]
  has(error_of(kRobot + "[mechanics]\nyoungs_modulu = 1\n"),
      "unknown key 'mechanics.youngs_modulu' (did you mean 'mechanics.youngs_modulus'?)");
  has(error_of(kRobot + "[mechanics]\nyoungs_modulus = 54e9\nouter_radius = [0.7e-3, -1]\n"), "mechanics.outer_radius[2]");
  has(error_of(kRobot + "[mechanics]\nyoungs_modulus = 54e9\nouter_radius = [0.7e-3, -1]\n"), "must be finite and > 0 m");
  has(error_of(ok + "poisson_ratio = 0.7\n"), "mechanics.poisson_ratio (section 1)");
  has(error_of(ok + "poisson_ratio = 0.7\n"), "must be in (-1, 0.5]");
  has(error_of(ok + "inner_radius = 0.7e-3\n"), "mechanics.inner_radius (section 1)");
  has(error_of(ok + "bending_stiffness = 0.01\n"), "give the material (youngs_modulus, radii) or the stiffnesses, not both");
  has(error_of(kRobot + "[mechanics]\nbending_stiffness = 0.01\n"), "mechanics.torsional_stiffness (section 1)");
  has(error_of(kRobot + "[mechanics]\nbending_stiffness = 0.01\ntorsional_stiffness = 0.01\nextensible = true\n"),
      "mechanics.axial_stiffness (section 1)");
  has(error_of(ok + "extensible = [true]\n"), "mechanics.extensible: must be a boolean or an array of 2 booleans");
  has(error_of(ok + "extensible = 1\n"), "mechanics.extensible: must be a boolean");
  has(error_of(ok + "pieces = 5\n"), "mechanics.pieces: must be an integer in 1..4 (got 5)");
  has(error_of(ok + "pieces = 0\n"), "mechanics.pieces: must be an integer in 1..4 (got 0)");
  has(error_of(ok + "density = 6450\nmass_per_length = 0.01\n"), "give mechanics.density [kg/m^3] or mechanics.mass_per_length");
  has(error_of(ok + "density = -1\n"), "mechanics.density: must be finite and >= 0 kg/m^3");
  has(error_of(kRobot + "[mechanics]\nbending_stiffness = 0.01\ntorsional_stiffness = 0.01\ndensity = 6450\n"),
      "mechanics.density: needs mechanics.outer_radius");
  has(error_of(ok + "mass_per_length = nan\n"), "mechanics.mass_per_length (section 1)");
  has(error_of(ok + "disk_mass = [0, -1]\n"), "mechanics.disk_mass[2]");
  has(error_of(ok + "tau_min = -1\n"), "mechanics.tau_min");
  has(error_of(ok + "tau_min = -1\n"), "must be finite and >= 0 N (cables only pull)");
  has(error_of(ok + "tau_min = 2\ntau_max = 1\n"), "mechanics.tau_max");
  has(error_of(ok + "tau_min = 2\ntau_max = 1\n"), "must be >= tau_min");
  has(error_of(ok + "tau_max = [1, 2]\n"), "mechanics.tau_max: must be a number (every cable) or an array of 6 numbers");
  has(error_of(ok + "tau_max = [1, 2, 3, 4, 5, 0.5]\ntau_min = 1\n"), "mechanics.tau_max[6]");
  has(error_of(kRobot + "[mechanics]\nyoungs_modulus = \"steel\"\n"), "mechanics.youngs_modulus: must be an array (got a string");
  has(error_of("[robot]\nlengths = [0.2]\n[cables]\nlayout = \"none\"\n[mechanics]\nyoungs_modulus = 54e9\n"
               "outer_radius = 1e-3\ntau_min = 1\n"),
      "mechanics.tau_min: the robot has no cables");
  has(error_of(ok, {"cables.model=discrete"}), "cables.model: with a [mechanics] table: the statics models continuous routing only");
  // Overrides are named as for any key.
  has(error_of(ok, {"mechanics.poisson_ratio=0.7"}), "override 'mechanics.poisson_ratio=0.7'");
  // [load]
  has(error_of(kRobot + "[load]\ngravity = [0, 0, -9.81]\n"), "load: needs a [mechanics] table");
  has(error_of(ok + "[load]\ngravty = [0, 0, -9.81]\n"), "unknown key 'load.gravty' (did you mean 'load.gravity'?)");
  has(error_of(ok + "[load]\ntip_force = [1, 2]\n"), "load.tip_force: must be an array of 3 numbers (got 2)");
  has(error_of(ok + "[load]\ngravity = [0, nan, 0]\n"), "load.gravity: must be finite [m/s^2]");
  has(error_of(ok + "[load]\ntip_force = [[0, 0, 0], [1, 0, 0]]\n"), "load.tip_force: an array of vectors needs load.times");
  has(error_of(ok + "[load]\ntimes = [0, 1, 2]\ntip_force = [[0, 0, 0], [1, 0, 0]]\n"),
      "load.tip_force: must give one vector per time in load.times (3), got 2");
  has(error_of(ok + "[load]\ntimes = [0, 1]\ntip_moment = [[0, 0, 0], [0, inf, 0]]\n"), "load.tip_moment[2]: must be finite [N m]");
  has(error_of(ok + "[load]\ntimes = [0, 1, 1]\n"), "load.times: must increase: element 3 (1 s) is not after element 2 (1 s)");
  has(error_of(ok + "[load]\ntimes = []\n"), "load.times: must hold at least one time");
  has(error_of(ok + "[load]\ntimes = [0, nan]\n"), "load.times: element 2 must be finite");
  has(error_of(ok + "[load]\ntimes = [0, 1]\ngravity = [[0, 0, -9.81], [0, 0, \"x\"]]\n"), "load.gravity[2]: element 3 must be a number");
  // Messages carry the line of the bad value.
  has(error_of(ok + "[load]\ngravity = [0, nan, 0]\n"), "bad.toml: line ");
}
