// ccr_io: scenario parsing and validation, overrides, runs, trajectory columns,
// the JSON sidecar and the atomic CSV + JSON output.

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ccr/columns.hpp"
#include "ccr/io.hpp"
#include "ccr/io/frames_output.hpp"
#include "ccr/io/toolkit_frames.hpp"
#include "support/alloc_counter.hpp"
#include "ccr/version.hpp"

namespace fs = std::filesystem;
using ccr::io::Scenario;

namespace {

std::string source_dir() {
  if (const char* env = std::getenv("CCR_SOURCE_DIR")) return env;
  return CCR_TEST_SOURCE_DIR;
}
std::string scenario_path(const std::string& name) { return source_dir() + "/scenarios/" + name; }

/// A fresh temporary folder, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() / ("ccr_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  /// How many files and folders the folder holds (not recursive).
  std::ptrdiff_t entries() const { return std::distance(fs::directory_iterator(path), fs::directory_iterator()); }
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The message of the ccr::Error the call throws ("" if it throws none).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ccr::Error& e) {
    return e.what();
  }
  return "";
}

/// A minimal valid scenario, to be extended by the tests.
const char* const kMinimal = R"(
[robot]
lengths = [0.3, 0.5, 0.7]
chart = "paper"
angles = "relative"

[limits]
s_min_ratio = 0.2
s_max_ratio = 3.0

[solver]
duration = 0.05
q0 = [1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5]
)";

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("paper scenario: compiled in, resolved as documented", "[io][scenario]") {
  const Scenario sc = ccr::io::paper_scenario();
  CHECK(sc.name == "paper");
  CHECK(sc.robot.lengths == std::vector<double>{0.3, 0.5, 0.7});
  CHECK(sc.robot.chart == ccr::Chart::paper);
  CHECK(sc.robot.angles == ccr::AngleConvention::relative);
  CHECK(sc.robot.cables.size() == 9);
  CHECK(sc.robot.shared_holes);
  CHECK(sc.cable_layout == "paper");
  CHECK(sc.path_type == "paper");
  CHECK(sc.solver.dt == 1e-3);
  CHECK(sc.t0 == 0.0);
  CHECK(sc.t_end == Approx(2 * M_PI).margin(1e-15));
  CHECK(sc.solver.gain(0, 0) == 10.0);
  CHECK(sc.solver.gain(1, 1) == 10.0);
  CHECK(sc.solver.damping == 1e-3);
  CHECK(sc.solver.limit_gain == 30.0);
  CHECK(sc.solver.limit_margin == 0.2);
  CHECK(sc.start_on_path);
  CHECK(sc.output_file == "paper.csv");
  CHECK(sc.decimation == 10);
  REQUIRE(sc.q0.size() == 9);
  CHECK(sc.q0[4] == 0.5);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(sc.robot.limits[i].s_min == Approx(0.2 * sc.robot.lengths[i]));
    CHECK(sc.robot.limits[i].s_max == Approx(3.0 * sc.robot.lengths[i]));
  }
  // The embedded text is the file's.
  CHECK(std::string(ccr::io::paper_scenario_toml()) == read_file(scenario_path("paper.toml")));
}

TEST_CASE("trajectory columns: the scenario's robot and task expand the table, the header joins them", "[io][columns]") {
  // The names and order are pinned once, in tests/test_columns.cpp; here the scenario's own
  // robot (3 sections, 9 cables) and task give one column per section and per cable.
  const Scenario sc = ccr::io::paper_scenario();
  const std::vector<std::string> c = ccr::io::trajectory_columns(sc);
  const ccr::Columns table(sc.robot, sc.task);
  CHECK(c == table.names());
  auto count = [&](const std::vector<std::string>& names, const std::string& prefix) {
    return std::count_if(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
  };
  CHECK(count(c, "kappa") == 3);
  CHECK(count(c, "dLbend") == 9);
  std::string header;
  for (const std::string& n : c) header += (header.empty() ? "" : ",") + n;
  CHECK(ccr::io::csv_header(sc) == header);
  const Scenario d = ccr::io::load_scenario_file(scenario_path("direction_task.toml"));
  const std::vector<std::string> cd = ccr::io::trajectory_columns(d);
  CHECK(std::find(cd.begin(), cd.end(), "dx_des") != cd.end());  // the file's direction task
  CHECK(std::find(c.begin(), c.end(), "dx_des") == c.end());
}

TEST_CASE("the paper run: tracking floor, positive arc lengths, finite rows", "[io][run]") {
  const Scenario sc = ccr::io::paper_scenario();
  const std::vector<std::string> columns = ccr::io::trajectory_columns(sc);
  std::vector<std::vector<double>> rows;
  const ccr::io::RunSummary sum = ccr::io::run_scenario(sc, [&](const ccr::io::Record& r) {
    rows.push_back(ccr::io::trajectory_row(sc, r));
  });
  CHECK(sum.steps == sc.steps());
  CHECK(sum.steps == 6284);
  // Every 10th step from step 0, and the last one.
  CHECK(static_cast<long>(rows.size()) == sum.rows);
  CHECK(rows.size() == 6284 / 10 + 1 + 1);
  CHECK(rows.front()[0] == 0.0);
  CHECK(rows.back()[0] == sc.t_end);  // the last step is shorter: the run ends exactly at t_end = 2 pi
  // The documented floor: after the first second the tracking error stays below 1e-5 m.
  CHECK(sum.tracking_error_max_after_1s < 1e-5);
  CHECK(sum.start_error < 1e-9);
  const ccr::Columns table(sc.robot, sc.task);
  for (const std::vector<double>& row : rows) {
    REQUIRE(row.size() == columns.size());
    for (double v : row) REQUIRE(std::isfinite(v));
    const double status = row[table.index("status")];
    CHECK((status >= 0 && status <= 3));
    for (int i = 0; i < 3; ++i) {
      const double s = row[table.index("s" + std::to_string(i + 1) + "_m")];
      CHECK(s > 0);
      CHECK(s >= 0.2 * sc.robot.lengths[i] * (1 - 1e-9));
    }
    // kappa = beta / s in the paper chart.
    CHECK(row[table.index("kappa1_1pm")] * row[table.index("s1_m")] == Approx(row[table.index("beta1_rad")]).epsilon(1e-12));
  }
  // Summary bookkeeping.
  long counted = 0;
  for (long n : sum.status_counts) counted += n;
  CHECK(counted == sum.steps + 1);
  REQUIRE(sum.delta_bend_max.size() == 9);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(sum.s_min[i] > 0);
    CHECK(sum.s_min[i] <= sum.s_max[i]);
    CHECK(sum.kappa_max[i] > 0);
  }
}

TEST_CASE("status codes are the enum's integer values", "[io][columns]") {
  const Scenario sc = ccr::io::parse_scenario_text(kMinimal, "min.toml");
  ccr::io::Record rec;
  rec.q = sc.q0;
  rec.s = Eigen::Vector3d(0.3, 0.5, 0.7);
  rec.delta.setZero(9);
  rec.delta_bend.setZero(9);
  rec.speed.setZero(9);
  rec.accel.setZero(9);
  for (int code = 0; code <= 4; ++code) {
    rec.status = static_cast<ccr::Status>(code);
    CHECK(ccr::io::trajectory_row(sc, rec)[ccr::Columns(sc.robot, sc.task).index("status")] == code);
  }
}

TEST_CASE("parse_scenario_text, load_scenario_file and scenario_from_table agree", "[io][scenario]") {
  for (const char* name : {"paper.toml", "inextensible_line.toml", "exponential_circle.toml",
                           "discrete_waypoints.toml", "samples_csv.toml", "direction_task.toml"}) {
    INFO(name);
    const std::string path = scenario_path(name);
    const std::string text = read_file(path);
    const std::string base = fs::path(path).parent_path().string();
    const Scenario a = ccr::io::load_scenario_file(path);
    const Scenario b = ccr::io::parse_scenario_text(text, path, {}, base);
    const toml::table table = toml::parse(text, path);
    const Scenario c = ccr::io::scenario_from_table(table, path, base);
    CHECK(ccr::io::scenario_json(a) == ccr::io::scenario_json(b));
    CHECK(ccr::io::scenario_json(a) == ccr::io::scenario_json(c));
  }
  // A tree built in code (as the Python bindings do from a dict) gives the same scenario.
  toml::table t;
  t.insert("robot", toml::table{{"lengths", toml::array{0.3, 0.5, 0.7}}, {"chart", "paper"}, {"angles", "relative"}});
  t.insert("limits", toml::table{{"s_min_ratio", 0.2}, {"s_max_ratio", 3.0}});
  t.insert("solver", toml::table{{"duration", 0.05}, {"q0", toml::array{1.0, 0.3, 0.0, 1.0, 0.5, 0.5, 1.0, 0.7, 0.5}}});
  CHECK(ccr::io::scenario_json(ccr::io::scenario_from_table(t, "min.toml")) ==
        ccr::io::scenario_json(ccr::io::parse_scenario_text(kMinimal, "min.toml")));
}

TEST_CASE("every example scenario parses and runs a short span", "[io][examples]") {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(source_dir() + "/scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    if (entry.path().filename().string().rfind("design_", 0) == 0) continue;  // design files (docs/design.md)
    ++count;
    INFO(entry.path().string());
    const Scenario sc = ccr::io::load_scenario_file(entry.path().string(), {"solver.duration=0.05"});
    CHECK(sc.t_end - sc.t0 == Approx(0.05));
    long rows = 0;
    const ccr::io::RunSummary sum = ccr::io::run_scenario(sc, [&](const ccr::io::Record& r) {
      ++rows;
      for (double v : ccr::io::trajectory_row(sc, r)) REQUIRE(std::isfinite(v));
    });
    CHECK(rows == sum.rows);
    CHECK(sum.steps == 50);
    CHECK(sum.tracking_error_max < 1e-3);
    // The sidecar of every example is valid JSON.
    TempDir dir;
    write_file(dir.file("side.json"), ccr::io::sidecar_json(sc, sum));
    const std::string cmd = "python3 -m json.tool '" + dir.file("side.json") + "' > /dev/null";
    CHECK(std::system(cmd.c_str()) == 0);
  }
  CHECK(count >= 5);
}

TEST_CASE("overrides", "[io][overrides]") {
  SECTION("solver.dt=2e-3 halves the steps") {
    const Scenario a = ccr::io::paper_scenario();
    const Scenario b = ccr::io::paper_scenario({"solver.dt=2e-3"});
    CHECK(b.solver.dt == 2e-3);
    CHECK(a.steps() == 6284);
    CHECK(b.steps() == 3142);
    CHECK(b.overrides == std::vector<std::string>{"solver.dt=2e-3"});
  }
  SECTION("strings: quoted or bare") {
    CHECK(ccr::io::paper_scenario({"robot.angles=\"absolute\""}).robot.angles == ccr::AngleConvention::absolute);
    CHECK(ccr::io::paper_scenario({"robot.angles=absolute"}).robot.angles == ccr::AngleConvention::absolute);
    CHECK(ccr::io::paper_scenario({"output.file=out/x.csv"}).output_file == "out/x.csv");
  }
  SECTION("arrays, booleans, integers; later overrides win") {
    const Scenario s = ccr::io::paper_scenario(
        {"robot.lengths=[0.3, 0.5, 0.8]", "solver.enforce_limits=false", "output.decimation=3", "output.decimation=4"});
    CHECK(s.robot.lengths[2] == 0.8);
    CHECK_FALSE(s.solver.enforce_limits);
    CHECK(s.decimation == 4);
    // The limit ratios follow the lengths.
    CHECK(s.robot.limits[2].s_min == Approx(0.16));
  }
  SECTION("an override replaces its alternative spellings") {
    const std::string text = std::string(kMinimal) + "\n[output]\nfile = \"m.csv\"\n";
    // duration <-> t_end
    const Scenario a = ccr::io::parse_scenario_text(text, "m.toml", {"solver.t_end=0.2"});
    CHECK(a.t_end == 0.2);
    // s_min_ratio -> s_min
    const Scenario b = ccr::io::parse_scenario_text(text, "m.toml", {"limits.s_min=0.05"});
    CHECK(b.robot.limits[0].s_min == 0.05);
    CHECK(b.robot.limits[2].s_min == 0.05);
    // beta_max -> beta_max_deg
    const Scenario c = ccr::io::parse_scenario_text(text, "m.toml", {"limits.beta_max=1.0", "limits.beta_max_deg=90"});
    CHECK(c.robot.limits[1].beta_max == Approx(M_PI / 2));
  }
  SECTION("new tables are created") {
    const Scenario s = ccr::io::parse_scenario_text(kMinimal, "m.toml", {"output.decimation=7", "cables.radius=0.02"});
    CHECK(s.decimation == 7);
    CHECK(s.robot.cables[0].radius == 0.02);
  }
  SECTION("decimation changes the rows, not the steps") {
    const Scenario s = ccr::io::paper_scenario({"solver.duration=0.1", "output.decimation=5"});
    long rows = 0;
    const ccr::io::RunSummary sum = ccr::io::run_scenario(s, [&](const ccr::io::Record&) { ++rows; });
    CHECK(sum.steps == 100);
    CHECK(rows == 21);
    const Scenario t = ccr::io::paper_scenario({"solver.duration=0.1", "output.decimation=30"});
    rows = 0;
    ccr::io::run_scenario(t, [&](const ccr::io::Record&) { ++rows; });
    CHECK(rows == 5);  // steps 0, 30, 60, 90 and the last (100)
  }
  SECTION("malformed overrides") {
    using ccr::io::OverrideError;
    CHECK_THROWS_AS(ccr::io::parse_override("solver.dt"), OverrideError);
    CHECK_THROWS_AS(ccr::io::parse_override("=3"), OverrideError);
    CHECK_THROWS_AS(ccr::io::parse_override("solver..dt=3"), OverrideError);
    CHECK_THROWS_AS(ccr::io::parse_override("solver.dt="), OverrideError);
    CHECK_THROWS_AS(ccr::io::parse_override("solver.dt=[1,"), OverrideError);
    CHECK(error_of([] { ccr::io::parse_override("solver.dt"); }).find("expected key.path=value") != std::string::npos);
    CHECK(error_of([] { ccr::io::paper_scenario({"solver.dt=[1,"}); }).find("not valid TOML") != std::string::npos);
    // A key on the way that is not a table.
    CHECK(error_of([] { ccr::io::paper_scenario({"solver.dt.x=1"}); }).find("'solver.dt' is a float, not a table") !=
          std::string::npos);
  }
}

TEST_CASE("bad scenarios: one message naming the source, line, key and rule", "[io][errors]") {
  TempDir dir;
  auto load_text = [&](const std::string& text) {
    const std::string path = dir.file("bad.toml");
    write_file(path, text);
    return error_of([&] { ccr::io::load_scenario_file(path); });
  };
  auto has = [](const std::string& message, const std::string& part) {
    INFO(message);
    CHECK(message.find(part) != std::string::npos);
  };

  SECTION("missing file") {
    const std::string m = error_of([&] { ccr::io::load_scenario_file(dir.file("missing.toml")); });
    has(m, "missing.toml: cannot open the scenario file: No such file or directory");
    has(error_of([&] { ccr::io::load_scenario_file(dir.path.string()); }), "is a directory");
  }
  SECTION("TOML syntax: line and column") {
    const std::string m = load_text("[robot]\nlengths = [0.3, 0.5\nchart = \"paper\"\n");
    has(m, "bad.toml: line 3, column");
    has(m, "TOML syntax error");
  }
  SECTION("unknown keys, with a suggestion") {
    has(load_text("[robot]\nlenghts = [0.3]\n"), "bad.toml: line 2: unknown key 'robot.lenghts' (did you mean 'robot.lengths'?)");
    has(load_text(std::string(kMinimal) + "[extra]\nx = 1\n"), "unknown key 'extra'");
    has(load_text(std::string(kMinimal) + "[path]\ntype = \"paper\"\nradius = 1\n"),
        "path.radius: not a parameter of path type \"paper\" (it belongs to type \"circle\")");
    has(load_text(std::string(kMinimal) + "[cables]\nlayout = \"paper\"\nradii = [0.01, 0.01, 0.01]\n"),
        "cables.radii: not used by layout \"paper\"");
  }
  SECTION("wrong types") {
    has(load_text("[robot]\nlengths = \"0.3\"\n"), "line 2: robot.lengths: must be an array (got a string");
    has(load_text("[robot]\nlengths = [0.3, \"x\"]\n"), "robot.lengths: element 2 must be a number");
    has(load_text(std::string(kMinimal) + "[output]\ndecimation = 2.5\n"),
        "output.decimation: must be an integer (got a float 2.5)");
    has(load_text(std::string(kMinimal) + "[output]\nfile = 3\n"), "output.file: must be a string");
    has(load_text("robot = 3\n"), "line 1: robot: must be a table");
    has(load_text(std::string(kMinimal) + "[path]\ntype = \"spiral\"\n"),
        "path.type: must be one of \"paper\", \"circle\", \"line\", \"waypoints\" or \"samples\" (got \"spiral\")");
  }
  SECTION("invalid values") {
    has(load_text("[robot]\nlengths = [0.3, -0.5]\n"), "bad.toml: line 2: robot.lengths[2]");
    has(load_text("[robot]\nlengths = [0.3, -0.5]\n"), "must be finite and > 0 m");
    has(load_text("[robot]\nlengths = [0.3, nan]\n"), "robot.lengths[2] = nan");
    has(load_text(std::string(kMinimal) + "dt = -1\n"), "line 14: solver.dt: must be finite and > 0 s (got -1)");
    has(load_text(std::string(kMinimal) + "dt = nan\n"), "solver.dt: must be finite and > 0 s (got nan)");
    has(load_text(std::string(kMinimal) + "[cables]\nradius = -0.01\n"), "cables.radius (cable 1)");
    has(load_text(std::string(kMinimal) + "[output]\ndecimation = 0\n"), "output.decimation: must be an integer in 1..2147483647 (got 0)");
    has(load_text(std::string(kMinimal) + "[output]\ndecimation = 2147483648\n"),
        "output.decimation: must be an integer in 1..2147483647 (got 2147483648)");
    has(error_of([] { ccr::io::paper_scenario({"solver.unreachable_window=4294967296"}); }),
        "solver.unreachable_window: must be an integer in 1..2147483647 (got 4294967296)");
    has(load_text(std::string(kMinimal) + "gain = [1.0, 2.0]\n"), "solver.gain: must be a number");
    has(load_text("[robot]\nlengths = [0.3]\n[limits]\nbeta_max = [1.0, 2.0]\n"),
        "limits.beta_max: must be a number or an array of 1 numbers");
    has(load_text("[robot]\nlengths = [0.3]\n[limits]\nbeta_max = -1\n"), "limits.beta_max: must be > 0 rad (got -1)");
    has(load_text("[robot]\nlengths = [0.3]\n[solver]\nq0 = [1, 2]\n"), "solver.q0: must have 3 values");
    has(load_text("[robot]\nlengths = [0.3]\n[solver]\nq0 = [0, 0.3, 0]\n"), "section 1 is outside the \"paper\" chart");
    has(load_text("[robot]\nlengths = [0.3]\nchart = \"exponential\"\nangles = \"relative\"\n"),
        "robot.angles: the exponential chart is defined in absolute angles");
    has(load_text("[robot]\nlengths = [0.3]\n[path]\ntype = \"circle\"\ncenter = [0, 0, 0.2]\nradius = 0.0\n"),
        "path (circle): radius must be > 0 m");
    has(load_text("[robot]\nlengths = [0.3]\n[solver]\nduration = 1\nt_end = 2\n"),
        "give solver.duration or solver.t_end, not both");
    has(load_text("[robot]\nlengths = [0.3]\n[solver]\ndt = 1e-12\n"), "at most 100000000 are allowed");
    has(load_text("[robot]\nlengths = [0.3, 0.3]\n[cables]\nlayout = \"varied_disks\"\nradii = [0.01, 0.01]\n"),
        "share a hole");
    has(load_text("[robot]\nlengths = [0.3]\n[cables]\nlayout = \"explicit\"\nlist = [{section = 2, radius = 0.01, angle = 0}]\n"),
        "cables.list[1].section: must be in 1..1 (got 2)");
    has(load_text("[robot]\nlengths = [0.3]\n[cables]\nlayout = \"explicit\"\nlist = [{section = 1, radius = 0.01}]\n"),
        "cables.list[1].angle: required");
  }
  SECTION("a key converted before validation (degrees, ratios) is named as written, with its rule") {
    const std::string two = "[robot]\nlengths = [0.3, 0.5]\n";
    has(load_text(two + "[limits]\ns_min_ratio = nan\n"),
        "line 4: limits.s_min_ratio: must be finite and >= 0 (a fraction of the section length L0) (got nan)");
    has(load_text(two + "[limits]\ns_min_ratio = [0.2, nan]\n"), "limits.s_min_ratio[2]: must be finite and >= 0");
    has(load_text(two + "[limits]\ns_min_ratio = 0.2\ns_max_ratio = nan\n"),
        "line 5: limits.s_max_ratio: must exceed the section's s_min = 0.2 L0 (limits.s_min_ratio) (got nan)");
    has(load_text(two + "[limits]\ns_min_ratio = 0.2\ns_max_ratio = [3, 0.1]\n"),
        "limits.s_max_ratio[2]: must exceed the section's s_min = 0.2 L0 (limits.s_min_ratio) (got 0.1");
    // s_min 0 or absent means 1 % of L0 (make_model): the rule says so in the key's unit.
    has(load_text(two + "[limits]\ns_max_ratio = 0.005\n"),
        "limits.s_max_ratio: must exceed the section's s_min = 0.01 L0 (the default, 1 % of L0");
    has(load_text(two + "[limits]\ns_min = 0.1\ns_max = 0.05\n"),
        "limits.s_max: must exceed the section's s_min = 0.1 m (limits.s_min) (got 0.05");
    has(load_text(two + "[limits]\nbeta_max_deg = [90, nan]\n"), "limits.beta_max_deg[2]: must be > 0 deg (got nan)");
    has(load_text(two + "[limits]\nkappa_max = 0\n"), "limits.kappa_max: must be > 0 1/m (got 0)");
    const std::string planar = "[robot]\nlengths = [0.3, 0.3]\nsection_charts = [\"paper\", \"planar\"]\n";
    has(load_text(planar + "plane_angles_deg = [0, nan]\n"),
        "line 4: robot.plane_angles_deg: element 2 must be finite [deg] (got nan)");
    // The library's rule, with the value as written (degrees), not its value in rad.
    has(load_text(planar + "plane_angles_deg = [5, 80]\n"),
        "robot.plane_angles_deg[1] = 5: applies to planar sections only (section 1 is paper): give 0");
    has(load_text("[robot]\nlengths = [0.3]\n[cables]\nlayout = \"explicit\"\n"
                  "list = [{section = 1, radius = 0.01, angle_deg = nan}]\n"),
        "line 5: cables.list[1].angle_deg: must be finite [deg] (got nan)");
    has(load_text("[robot]\nlengths = [0.3]\n[path]\ntype = \"circle\"\ncenter = [0, 0, 0.2]\nradius = 0.01\n"
                  "phase_deg = inf\n"),
        "line 7: path.phase_deg: must be finite [deg] (got inf)");
    // The converted values still reach the robot: 0.2 and 3 of each L0.
    const Scenario ok = ccr::io::parse_scenario_text(two + "[limits]\ns_min_ratio = 0.2\ns_max_ratio = [3, 2]\n", "ok");
    CHECK(ok.robot.limits[1].s_min == Approx(0.1));
    CHECK(ok.robot.limits[1].s_max == Approx(1.0));
  }
  SECTION("messages name the override that set the value") {
    has(error_of([] { ccr::io::paper_scenario({"limits.s_min_ratio=nan"}); }),
        "paper.toml: override 'limits.s_min_ratio=nan': limits.s_min_ratio: must be finite and >= 0");
    const std::string m = error_of([] { ccr::io::paper_scenario({"solver.dt=-1"}); });
    has(m, "paper.toml: override 'solver.dt=-1': solver.dt: must be finite and > 0 s (got -1)");
    has(error_of([] { ccr::io::paper_scenario({"robot.lenghts=3"}); }), "unknown key 'robot.lenghts'");
  }
}

TEST_CASE("samples from a CSV file", "[io][paths]") {
  TempDir dir;
  const std::string toml = std::string(kMinimal) + "[path]\ntype = \"samples\"\nfile = \"s.csv\"\n";
  write_file(dir.file("s.toml"), toml);
  SECTION("relative to the scenario file, header optional") {
    write_file(dir.file("s.csv"), "# comment\nt_s,x_m,y_m,z_m\n0,0.6,0.6,0.3\n1,0.7,0.5,0.35\n2,0.6,0.4,0.4\n");
    const Scenario sc = ccr::io::load_scenario_file(dir.file("s.toml"));
    const auto& p = std::get<ccr::SampledPath<double>>(sc.path);
    CHECK(p.times.size() == 3);
    CHECK(p.points[1].x() == 0.7);
    CHECK(sc.path_file == dir.file("s.csv"));
    write_file(dir.file("s.csv"), "0,0.6,0.6,0.3\n1,0.7,0.5,0.35\n");
    CHECK(std::get<ccr::SampledPath<double>>(ccr::io::load_scenario_file(dir.file("s.toml")).path).times.size() == 2);
  }
  SECTION("errors name the CSV file and line") {
    write_file(dir.file("s.csv"), "t,x,y,z\n0,0.6,0.6,0.3\n1,0.7,abc,0.35\n");
    CHECK(error_of([&] { ccr::io::load_scenario_file(dir.file("s.toml")); }).find("s.csv: line 3: expected 4 comma-separated numbers") !=
          std::string::npos);
    // The file's line, comments and the header counted (not the sample's number).
    write_file(dir.file("s.csv"), "# comment\nt,x,y,z\n0,0.6,0.6,0.3\n\n0,0.7,0.5,0.35\n");
    CHECK(error_of([&] { ccr::io::load_scenario_file(dir.file("s.toml")); })
              .find("s.csv: line 5: sample times must increase strictly (t = 0 s after 0 s on line 3)") !=
          std::string::npos);
    // A NUL byte inside a number is not the end of the number.
    write_file(dir.file("s.csv"), std::string("t,x,y,z\n0,0.6,0.6,0.3\n1,0.1\0 5,0.5,0.35\n", 40));
    CHECK(error_of([&] { ccr::io::load_scenario_file(dir.file("s.toml")); })
              .find("s.csv: line 3: contains a NUL byte (at column 6)") != std::string::npos);
    fs::remove(dir.file("s.csv"));
    CHECK(error_of([&] { ccr::io::load_scenario_file(dir.file("s.toml")); }).find("path.file: '" + dir.file("s.csv") + "': cannot open the samples CSV: No such file") !=
          std::string::npos);
  }
}

TEST_CASE("inputs: regular files only, size cap checked before reading", "[io][inputs]") {
  TempDir dir;
  auto has = [](const std::string& message, const std::string& part) {
    INFO(message);
    CHECK(message.find(part) != std::string::npos);
  };
  SECTION("a FIFO is refused at once, never waited on") {
    REQUIRE(::mkfifo(dir.file("fifo").c_str(), 0600) == 0);
    has(error_of([&] { ccr::io::load_scenario_file(dir.file("fifo")); }),
        "fifo: is a FIFO (named pipe), not a scenario file (a scenario file must be a regular file)");
    write_file(dir.file("s.toml"), std::string(kMinimal) + "[path]\ntype = \"samples\"\nfile = \"fifo\"\n");
    has(error_of([&] { ccr::io::load_scenario_file(dir.file("s.toml")); }),
        "line 16: path.file: '" + dir.file("fifo") + "': is a FIFO (named pipe), not a samples CSV");
  }
  SECTION("character devices: /dev/zero, /dev/urandom, /dev/null") {
    for (const char* dev : {"/dev/zero", "/dev/urandom", "/dev/null"})
      has(error_of([&] { ccr::io::load_scenario_file(dev); }), std::string(dev) + ": is a character device, not a scenario file");
  }
  SECTION("a file above the cap is refused before it is read") {
    const std::string big = dir.file("big.toml");
    {
      std::ofstream out(big, std::ios::binary);
      out.seekp(static_cast<std::streamoff>(ccr::io::kMaxScenarioBytes));  // a sparse file, one byte past the cap
      out.put('\n');
    }
    has(error_of([&] { ccr::io::load_scenario_file(big); }),
        "big.toml: holds 16777217 bytes; a scenario file may hold at most 16777216 bytes (16 MiB)");
    const ccr::io::InputText t = ccr::io::read_input_file(big, 100, "test file");
    CHECK(t.text.empty());
    CHECK(t.error == "holds 16777217 bytes; a test file may hold at most 100 bytes (0 MiB)");
  }
  SECTION("same_file: by device and inode, links followed") {
    write_file(dir.file("a"), "x");
    fs::create_symlink(dir.file("a"), dir.file("link"));
    CHECK(ccr::io::same_file(dir.file("a"), dir.file("link")));
    CHECK(ccr::io::same_file(dir.file("a"), dir.path.string() + "/./a"));
    write_file(dir.file("b"), "x");
    CHECK_FALSE(ccr::io::same_file(dir.file("a"), dir.file("b")));
    CHECK_FALSE(ccr::io::same_file(dir.file("a"), dir.file("missing")));
  }
}

TEST_CASE("strings and overrides must be valid UTF-8", "[io][scenario]") {
  const std::string bad = "\xff\xfe";
  CHECK(error_of([&] { ccr::io::paper_scenario({"name=a" + bad}); }) ==
        "override of 'name': the value must be valid UTF-8 (byte 2 of the value is not)");
  CHECK_THROWS_AS(ccr::io::parse_override("name=\"a" + bad + "\""), ccr::io::OverrideError);
  toml::table t = toml::parse(std::string(kMinimal));
  t.insert_or_assign("name", "x\xc0\xaf");  // an overlong '/'
  CHECK(error_of([&] { ccr::io::scenario_from_table(t, "<table>"); }) ==
        "<table>: name: must be valid UTF-8 (byte 2 of the string is not)");
  // Valid multi-byte text passes.
  CHECK(ccr::io::paper_scenario({"description=\"\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\""}).description ==
        "\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");
}

TEST_CASE("JSON strings stay valid UTF-8: bad bytes (a file name) become U+FFFD", "[io][sidecar]") {
  Scenario sc = ccr::io::paper_scenario({"solver.duration=0.01"});
  sc.source = "dir\xff/s\xc0.toml";
  const std::string json = ccr::io::scenario_json(sc);
  CHECK(json.find("\"dir\\ufffd/s\\ufffd.toml\"") != std::string::npos);
}

TEST_CASE("the step must exceed the time resolution at t0 and t_end", "[io][scenario]") {
  const std::string m = error_of([] { ccr::io::paper_scenario({"solver.t0=1e17", "solver.duration=32"}); });
  INFO(m);
  CHECK(m.find("solver.dt: the step dt = 0.001 s is below the time resolution of the run: at t = 1e+17 s doubles are "
               "16 s apart") != std::string::npos);
  // t0 = 0 but a long run: t_end counts as well.
  CHECK(error_of([] { ccr::io::paper_scenario({"solver.t0=0", "solver.dt=1e-9", "solver.t_end=1e7"}); }).find(
            "at most 100000000") != std::string::npos);
  CHECK(error_of([] { ccr::io::paper_scenario({"solver.t0=1e9", "solver.dt=1e-4", "solver.duration=1"}); })
            .find("below the time resolution") != std::string::npos);
  CHECK_NOTHROW(ccr::io::paper_scenario({"solver.t0=1e6", "solver.dt=1e-3", "solver.duration=1"}));
}

TEST_CASE("explicit cables: the shared-hole check finds the nested loop's first pair", "[io][cables]") {
  // make_model's check sorts the cables into cells (a Dynamic model; a fixed-size one, at
  // most kMaxCablesPerSection N cables, loops over the pairs); the reference is the plain loop over
  // every pair (a < b), on sets made to hit the tolerance's edges (radii and angles
  // 0.5e-12 and 1.5e-12 relative apart, angles across +-pi) and with no pair at all.
  auto reference = [](const std::vector<ccr::CableSpec<double>>& cables) -> std::pair<int, int> {
    const double tol = 1e-12;
    for (std::size_t a = 0; a < cables.size(); ++a)
      for (std::size_t b = a + 1; b < cables.size(); ++b) {
        const auto &ca = cables[a], &cb = cables[b];
        if (std::abs(ca.radius - cb.radius) <= tol * ca.radius &&
            ca.radius * ccr::detail::angle_distance(ca.angle, cb.angle) <= tol * ca.radius)
          return {static_cast<int>(a), static_cast<int>(b)};
      }
    return {-1, -1};
  };
  const double pi = 3.14159265358979323846;
  const std::vector<double> radii = {0.01, 0.01 * (1 + 0.5e-12), 0.01 * (1 + 1.5e-12), 0.01 * (1 - 0.9e-12), 0.02};
  const std::vector<double> angles = {0.0,          0.5e-12,           1.5e-12,         -0.9e-12, pi - 0.3e-12, -pi + 0.3e-12,
                                      3 * pi - 1e-13, 2.0943951023931953, 2.0943951023931953 + 2 * pi, 1.0};
  std::mt19937 rng(23);
  int shared = 0, distinct = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<ccr::CableSpec<double>> cables(2 + rng() % 12);
    for (auto& c : cables) {
      c.section = 1;
      c.radius = radii[rng() % radii.size()];
      c.angle = angles[rng() % angles.size()];
    }
    const std::pair<int, int> want = reference(cables);
    INFO("trial " << trial);
    CHECK(ccr::detail::first_shared_hole(cables, 1e-12) == want);
    CHECK(ccr::detail::first_shared_hole_pairwise(cables, 1e-12) == want);  // a fixed-size model's form
    (want.first >= 0 ? shared : distinct) += 1;
  }
  CHECK(shared > 100);  // both outcomes were tried
  CHECK(distinct > 100);
  // Many distinct holes on one radius: none shared (the case that took quadratic time).
  std::vector<ccr::CableSpec<double>> ring(20000);
  for (std::size_t k = 0; k < ring.size(); ++k) ring[k] = {1, 0.01, 6.0 * double(k) / double(ring.size())};
  CHECK(ccr::detail::first_shared_hole(ring, 1e-12) == std::make_pair(-1, -1));
  ring.push_back({1, 0.01, 6.0 * 7.0 / 20000.0 + 2 * pi});  // the hole of cable 7 (0-based), one turn on
  CHECK(ccr::detail::first_shared_hole(ring, 1e-12) == std::make_pair(7, 20000));
}

TEST_CASE("explicit cables: numbered within their section, list order kept", "[io][cables]") {
  const std::string text = R"(
[robot]
lengths = [0.3, 0.3]
chart = "inextensible"
[cables]
layout = "explicit"
list = [
  { section = 2, radius = 0.01, angle_deg = 45 },
  { section = 1, radius = 0.01, angle = 0.0 },
  { section = 2, radius = 0.01, angle_deg = 225 },
  { section = 1, radius = 0.012, angle_deg = 180 },
]
[path]
type = "line"
start = [0.05, 0.0, 0.58]
end = [0.0, 0.05, 0.58]
duration = 0.05
)";
  const Scenario sc = ccr::io::parse_scenario_text(text, "e.toml");
  REQUIRE(sc.robot.cables.size() == 4);
  CHECK(sc.robot.cables[0].section == 1);
  CHECK(sc.robot.cables[0].radius == 0.01);
  CHECK(sc.robot.cables[1].radius == 0.012);
  CHECK(sc.robot.cables[2].angle == Approx(M_PI / 4));
  const std::vector<std::string> c = ccr::io::trajectory_columns(sc);
  CHECK(c[13 + 8] == "dL1_1_m");
  CHECK(c[13 + 8 + 4] == "dL1_2_m");
  CHECK(c[13 + 8 + 8] == "dL2_1_m");
  CHECK(sc.t_end == Approx(0.05));  // default: the end of the line
  // A shared hole names both cables, numbered from 1 as in the list, and the list's line.
  const std::string bad = error_of([] {
    ccr::io::parse_scenario_text(
        "[robot]\nlengths = [0.3]\n[cables]\nlayout = \"explicit\"\n"
        "list = [{section = 1, radius = 0.01, angle = 0}, {section = 1, radius = 0.01, angle_deg = 0}]\n",
        "e.toml");
  });
  CHECK(bad.find("cable 1 and cable 2 (numbered from 1) share a hole") != std::string::npos);
  CHECK(bad.find("e.toml: line 5: ") == 0);
}

TEST_CASE("unreachable start and failed runs throw RunError", "[io][run]") {
  const std::string far = R"(
[robot]
lengths = [0.2, 0.2]
chart = "inextensible"
[path]
type = "circle"
center = [0.0, 0.0, 5.0]
radius = 0.1
)";
  const Scenario sc = ccr::io::parse_scenario_text(far, "far.toml");
  try {
    ccr::io::run_scenario(sc, nullptr);
    FAIL("no RunError");
  } catch (const ccr::io::RunError& e) {
    CHECK(std::string(e.what()).find("far.toml: the start is unreachable") != std::string::npos);
    CHECK(e.status() == ccr::Status::unreachable);
  }
}

TEST_CASE("run_to_files: atomic CSV and sidecar", "[io][output]") {
  TempDir dir;
  const Scenario sc = ccr::io::paper_scenario({"solver.duration=0.2", "output.decimation=1"});
  const std::string csv = dir.file("run.csv"), json = ccr::io::sidecar_path(csv);
  CHECK(json == dir.file("run.json"));
  CHECK(ccr::io::sidecar_path("a/b") == "a/b.json");

  SECTION("writes both, then replaces them") {
    const ccr::io::RunSummary sum = ccr::io::run_to_files(sc, csv, json);
    const std::string text = read_file(csv);
    std::istringstream lines(text);
    std::string header, line;
    std::getline(lines, header);
    CHECK(header == ccr::io::csv_header(sc));
    long n = 0;
    while (std::getline(lines, line)) {
      CHECK(split_csv_line(line).size() == ccr::io::trajectory_columns(sc).size());
      ++n;
    }
    CHECK(n == sum.rows);
    CHECK(n == 201);
    // Full precision: the first row's yd = 0.1 + 0.5 cos 0 = 0.6 prints as 17 digits.
    std::istringstream again(text);
    std::getline(again, line);
    std::getline(again, line);
    CHECK(split_csv_line(line)[2] == "0.59999999999999998");
    const std::string cmd = "python3 -m json.tool '" + json + "' > /dev/null";
    CHECK(std::system(cmd.c_str()) == 0);
    const std::string side = read_file(json);
    for (const char* key : {"\"format\"", "\"library\"", "\"version\"", "\"columns\"", "\"chart\"", "\"angles\"",
                            "\"cables\"", "\"disk_model\"", "\"scenario\"", "\"summary\"", "\"status_codes\""})
      CHECK(side.find(key) != std::string::npos);
    CHECK(side.find(CCR_VERSION_STRING) != std::string::npos);
    // No temporary files left.
    CHECK(dir.entries() == 2);
  }
  SECTION("a failed run leaves existing targets byte-for-byte unchanged") {
    write_file(csv, "old csv\n");
    write_file(json, "old json\n");
    const Scenario bad = ccr::io::parse_scenario_text(
        "[robot]\nlengths = [0.2, 0.2]\nchart = \"inextensible\"\n"
        "[path]\ntype = \"circle\"\ncenter = [0.0, 0.0, 5.0]\nradius = 0.1\n",
        "far.toml");
    CHECK_THROWS_AS(ccr::io::run_to_files(bad, csv, json), ccr::io::RunError);
    CHECK(read_file(csv) == "old csv\n");
    CHECK(read_file(json) == "old json\n");
    CHECK(dir.entries() == 2);
  }
  SECTION("unwritable targets fail before the run") {
    CHECK_THROWS_AS(ccr::io::run_to_files(sc, dir.file("missing/run.csv"), dir.file("missing/run.json")),
                    ccr::io::OutputError);
    CHECK(error_of([&] { ccr::io::run_to_files(sc, dir.file("missing/run.csv"), ""); }).find("does not exist") !=
          std::string::npos);
    fs::create_directories(dir.file("adir"));
    CHECK(error_of([&] { ccr::io::run_to_files(sc, dir.file("adir"), ""); }).find("is a directory") != std::string::npos);
    // The sidecar in the way as a directory: nothing is written, the CSV target stays unchanged.
    write_file(csv, "old csv\n");
    fs::create_directories(json);
    CHECK_THROWS_AS(ccr::io::run_to_files(sc, csv, json), ccr::io::OutputError);
    CHECK(read_file(csv) == "old csv\n");
  }
  SECTION("the sidecar records the SHA-256 of the CSV it describes") {
    ccr::io::run_to_files(sc, csv, json);
    const std::string side = read_file(json);
    CHECK(side.find("\"csv_sha256\": \"" + ccr::io::sha256_hex(read_file(csv)) + "\"") != std::string::npos);
  }
  SECTION("never one of the run's inputs, links followed") {
    write_file(dir.file("s.csv"), "t,x,y,z\n0,0.6,0.6,0.3\n1,0.7,0.5,0.35\n");
    write_file(dir.file("s.toml"), std::string(kMinimal) + "[path]\ntype = \"samples\"\nfile = \"s.csv\"\n");
    fs::create_symlink(dir.file("s.toml"), dir.file("link.csv"));
    const Scenario in = ccr::io::load_scenario_file(dir.file("s.toml"));
    const std::string toml_before = read_file(dir.file("s.toml"));
    for (const std::string& target : {dir.file("s.toml"), dir.file("s.csv"), dir.file("link.csv"),
                                      dir.path.string() + "/./s.csv"}) {
      const std::string m = error_of([&] { ccr::io::run_to_files(in, target, ""); });
      INFO(target << ": " << m);
      CHECK(m.find("an input of the run (an output never replaces an input)") != std::string::npos);
    }
    // The sidecar may not be an input either.
    CHECK(error_of([&] { ccr::io::run_to_files(in, dir.file("out.csv"), dir.file("s.toml")); })
              .find("an input of the run") != std::string::npos);
    CHECK(read_file(dir.file("s.toml")) == toml_before);
    CHECK(dir.entries() == 3);
  }
  SECTION("special files are refused; a link to a regular file replaces the file it names") {
    REQUIRE(::mkfifo(dir.file("fifo").c_str(), 0600) == 0);
    CHECK(error_of([&] { ccr::io::run_to_files(sc, dir.file("fifo"), ""); })
              .find("it is a FIFO (named pipe); an output replaces only a regular file") != std::string::npos);
    fs::create_symlink("/dev/null", dir.file("null.csv"));
    CHECK(error_of([&] { ccr::io::run_to_files(sc, dir.file("null.csv"), ""); })
              .find("it is a symbolic link to a character device") != std::string::npos);
    fs::create_symlink(dir.file("nothing"), dir.file("dangling.csv"));
    CHECK(error_of([&] { ccr::io::run_to_files(sc, dir.file("dangling.csv"), ""); })
              .find("a symbolic link to a missing file") != std::string::npos);
    CHECK(fs::is_fifo(dir.file("fifo")));
    CHECK(fs::is_symlink(dir.file("null.csv")));
    write_file(dir.file("real.csv"), "old\n");
    fs::create_symlink(dir.file("real.csv"), dir.file("via.csv"));
    ccr::io::run_to_files(sc, dir.file("via.csv"), "");
    CHECK(fs::is_symlink(dir.file("via.csv")));
    CHECK(read_file(dir.file("real.csv")).rfind("t_s,", 0) == 0);
    CHECK(dir.entries() == 5);  // fifo, null.csv, dangling.csv, real.csv, via.csv: no temporary left
  }
  SECTION("temporary names are short: a 255-byte target name works") {
    const std::string name = std::string(251, 'n') + ".csv";
    ccr::io::run_to_files(sc, dir.file(name), dir.file(std::string(250, 'n') + ".json"));
    CHECK(fs::is_regular_file(dir.file(name)));
    CHECK(dir.entries() == 2);
  }
  SECTION("an empty CSV path") {
    CHECK(error_of([&] { ccr::io::run_to_files(sc, "", ""); }) == "no CSV path given (an empty name)");
  }
  SECTION("two outputs that are one file, however spelt, are refused naming both") {
    fs::create_directories(dir.file("sub"));
    write_file(dir.file("old.csv"), "old\n");
    fs::create_hard_link(dir.file("old.csv"), dir.file("hard.json"));
    fs::create_symlink("old.csv", dir.file("soft.json"));
    const ccr::io::OutputNames names{"-o", "--json", "--frames"};
    const std::vector<std::pair<std::string, std::string>> pairs = {
        {dir.file("x.csv"), dir.path.string() + "/./x.csv"},          // not yet existing
        {dir.file("x.csv"), dir.file("sub/../x.csv")},                // through a folder and back
        {dir.file("old.csv"), dir.file("hard.json")},                 // a hard link
        {dir.file("old.csv"), dir.file("soft.json")},                 // a symbolic link
        {"x.csv", (fs::current_path() / "x.csv").string()}};          // relative and absolute
    for (const auto& pair : pairs) {
      const std::string& a = pair.first;  // not a structured binding: C++17 lambdas cannot capture one
      const std::string& b = pair.second;
      const std::string m = error_of([&] { ccr::io::run_to_files(sc, a, b, nullptr, {}, names); });
      INFO(a << " / " << b << ": " << m);
      CHECK(m == "--json '" + b + "' and -o '" + a + "' are the same file; give each output its own");
      const ccr::io::ExtraOutput frames = ccr::io::toolkit_frames_output(sc, b, 2);
      CHECK(error_of([&] { ccr::io::run_to_files(sc, a, "", &frames, {}, names); }) ==
            "--frames '" + b + "' and -o '" + a + "' are the same file; give each output its own");
    }
    CHECK(read_file(dir.file("old.csv")) == "old\n");
    CHECK(dir.entries() == 4);  // sub, old.csv, hard.json, soft.json: nothing written
    CHECK(!fs::exists("x.csv"));
  }
  SECTION("the outputs commit together: a late failure puts the old files back") {
    write_file(csv, "old csv\n");
    fs::create_directories(dir.file("sub"));
    ccr::io::OutputFile first(csv, {}), second(dir.file("sub/new.json"), {});
    first.write("new csv\n");
    second.write("new json\n");
    // The second temporary vanishes: its rename fails after the first one succeeded.
    for (const auto& e : fs::directory_iterator(dir.file("sub"))) fs::remove(e.path());
    const std::string m = error_of([&] { ccr::io::commit_together({&first, &second}); });
    INFO(m);
    CHECK(m.find("cannot write '" + dir.file("sub/new.json") + "': renaming") != std::string::npos);
    CHECK(m.find("no output was changed") != std::string::npos);
    CHECK(read_file(csv) == "old csv\n");
    CHECK(dir.entries() == 2);  // run.csv and sub: no temporary, no backup
    CHECK(fs::is_empty(dir.file("sub")));
    // A directory in a target's place at commit time: refused before the first rename.
    ccr::io::OutputFile again(csv, {}), blocked(json, {});
    again.write("new csv\n");
    fs::create_directories(json);
    CHECK(error_of([&] { ccr::io::commit_together({&again, &blocked}); }) ==
          "cannot write '" + json + "': a directory appeared at its name during the run");
    CHECK(read_file(csv) == "old csv\n");
    CHECK(dir.entries() == 3);
  }
  SECTION("a replaced file keeps its mode") {
    write_file(csv, "old\n");
    write_file(json, "old\n");
    REQUIRE(::chmod(csv.c_str(), 0600) == 0);
    REQUIRE(::chmod(json.c_str(), 0640) == 0);
    ccr::io::run_to_files(sc, csv, json);
    struct stat a {}, b {};
    REQUIRE(::stat(csv.c_str(), &a) == 0);
    REQUIRE(::stat(json.c_str(), &b) == 0);
    CHECK((a.st_mode & 07777) == 0600);
    CHECK((b.st_mode & 07777) == 0640);
    CHECK(read_file(csv).rfind("t_s,", 0) == 0);
  }
}

TEST_CASE("SHA-256: the FIPS 180-4 / NIST test vectors", "[io][sha256]") {
  using ccr::io::sha256_hex;
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu") ==
        "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  // One million 'a', fed in uneven pieces (the incremental interface).
  ccr::io::Sha256 h;
  const std::string piece(997, 'a');
  std::size_t left = 1000000;
  while (left > 0) {
    const std::size_t n = std::min(left, piece.size());
    h.update(piece.data(), n);
    left -= n;
  }
  CHECK(h.hex_digest() == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the 55 / 56 / 64-byte padding boundaries, against a byte-at-a-time hash.
  for (std::size_t n : {55u, 56u, 57u, 63u, 64u, 65u, 119u, 120u}) {
    const std::string text(n, 'x');
    ccr::io::Sha256 bytes;
    for (char c : text) bytes.update(&c, 1);
    CHECK(bytes.hex_digest() == sha256_hex(text));
  }
  CHECK(sha256_hex(std::string(56, 'a')) == "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
}

TEST_CASE("the step's caps as scenario keys: solver.active_set_passes, travel_sweeps, travel_halvings", "[io][scenario]") {
  const Scenario sc = ccr::io::paper_scenario({"solver.active_set_passes=2", "solver.travel_sweeps=5",
                                               "solver.travel_halvings=7", "limits.cable_travel=0.2"});
  CHECK(sc.solver.active_set_passes == 2);
  CHECK(sc.solver.travel_sweeps == 5);
  CHECK(sc.solver.travel_halvings == 7);
  CHECK(ccr::io::scenario_json(sc).find("\"travel_halvings\": 7") != std::string::npos);
  // The solver's bounds follow them: 4 + 5 + 7 + 1 evaluations, 4 (1 + 2) solves for the
  // stages and (5 - 1) x 2 for the travel projection's corrections.
  ccr::Model<double, ccr::Dynamic> model;
  REQUIRE(ccr::make_model(sc.robot, model).status == ccr::Status::ok);
  const ccr::ClikSolver<double, ccr::Dynamic> solver(model, sc.solver);
  CHECK(solver.max_evaluations_per_step() == 17);
  CHECK(solver.max_solves_per_step() == 20);
  // Defaults when absent.
  const Scenario d = ccr::io::paper_scenario();
  CHECK(d.solver.active_set_passes == 0);
  CHECK(d.solver.travel_sweeps == 4);
  CHECK(d.solver.travel_halvings == 30);
  CHECK_THAT(error_of([] { ccr::io::paper_scenario({"solver.travel_sweeps=0"}); }),
             Catch::Contains("solver.travel_sweeps: must be an integer in 1..1000000 (got 0)"));
  CHECK_THAT(error_of([] { ccr::io::paper_scenario({"solver.active_set_passes=-1"}); }),
             Catch::Contains("solver.active_set_passes: must be an integer in 0..1000000 (got -1)"));
  CHECK_THAT(error_of([] { ccr::io::paper_scenario({"solver.travel_halvings=2.5"}); }),
             Catch::Contains("solver.travel_halvings: must be an integer"));
}

TEST_CASE("The frames file (--frames) keeps the rows of its instants only: a row not kept allocates nothing", "[io][frames]") {
  TempDir dir;
  // 5,000 steps, every third written (1,668 rows with the last), 7 instants in the file.
  const Scenario sc = ccr::io::paper_scenario({"solver.duration=5", "output.decimation=3"});
  const int count = 7;
  const ccr::io::ExtraOutput frames = ccr::io::toolkit_frames_output(sc, dir.file("f.json"), count);
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q;
  std::size_t allocations = 0;
  ccr::io::ExtraOutput counted = frames;
  counted.record = [&](const ccr::io::Record& rec) {
    if (!t.empty()) {  // the first row sizes the kept rows' storage once
      ccr_test::AllocationGuard guard;
      frames.record(rec);
      allocations += guard.count();
    } else {
      frames.record(rec);
    }
    t.push_back(rec.t);  // the test's own copy, outside the guard
    q.push_back(rec.q);
  };
  const ccr::io::RunSummary sum = ccr::io::run_to_files(sc, dir.file("r.csv"), "", &counted);
  REQUIRE(t.size() == static_cast<std::size_t>(sum.rows));
  REQUIRE(t.size() == 1668);
  CHECK(allocations == 0);
  // The file: the rows spread evenly (docs/crvis.md), the first and the last included.
  std::vector<double> t_kept;
  ccr::MatX<double> Q(count, static_cast<Eigen::Index>(q[0].size()));
  for (int j = 0; j < count; ++j) {
    const std::size_t row = static_cast<std::size_t>(std::lround(double(j) * double(t.size() - 1) / double(count - 1)));
    t_kept.push_back(t[row]);
    Q.row(j) = q[row].transpose();
  }
  CHECK(t_kept.front() == sc.t0);
  CHECK(t_kept.back() == t.back());
  const ccr::Model<double, ccr::Dynamic> model = ccr::build_model<double, ccr::Dynamic>(sc.robot);
  CHECK(read_file(dir.file("f.json")) == ccr::io::toolkit_frames_json(model, t_kept, Q, sc.robot.disk_gaps));
  // A run that wrote other rows than the scenario's count is refused, not written wrong.
  const ccr::io::ExtraOutput short_run = ccr::io::toolkit_frames_output(sc, dir.file("g.json"), count);
  ccr::io::Record rec;
  rec.t = 0.0;
  rec.q = q[0];
  short_run.record(rec);
  CHECK_THROWS_WITH(short_run.text(), Catch::Contains("the run wrote 1 rows, 1668 were expected"));
}
