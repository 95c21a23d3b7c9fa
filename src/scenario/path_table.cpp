// The [path] table: the desired path of the tip (paper, circle, line, waypoints, or
// samples inline or from a CSV file) and the orientation the tip follows along it
// (docs/scenarios.md).

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ccr/io/input_file.hpp"
#include "json_values.hpp"
#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPathTypes = {"paper", "circle", "line", "waypoints", "samples"};

/// Type-specific keys of [path].
std::vector<std::string> path_keys(const std::string& type) {
  if (type == "circle") return {"center", "radius", "omega", "phase", "phase_deg", "e1", "e2"};
  if (type == "line") return {"start", "end", "t0", "duration"};
  if (type == "waypoints") return {"times", "points", "directions", "rotations"};
  if (type == "samples") return {"times", "points", "file", "directions", "rotations"};
  return {};
}

/// An array of points [x, y, z] [m].
std::vector<Vec3<double>> points(const Parser& p, const std::string& key, const toml::node& n) {
  const toml::array& a = p.array(key, n);
  std::vector<Vec3<double>> out;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].is_array()) p.fail(key, &n, "element " + std::to_string(k + 1) + " must be a point [x, y, z] in m (got " +
                                            describe(a[k]) + ")");
    const std::vector<double> xyz = p.numbers(key, a[k]);
    if (xyz.size() != 3)
      p.fail(key, &n, "element " + std::to_string(k + 1) + " must be a point [x, y, z] in m (got " +
                        std::to_string(xyz.size()) + " numbers)");
    out.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  return out;
}


std::vector<Eigen::VectorXd> unit_vectors(const Parser& p, const std::string& key, const toml::node& n, int size,
                                          const std::string& what) {
  const toml::array& a = p.array(key, n);
  std::vector<Eigen::VectorXd> out;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string at = "element " + std::to_string(k + 1);
    if (!a[k].is_array()) p.fail(key, &n, at + " must be " + what + " (got " + describe(a[k]) + ")");
    const std::vector<double> v = p.numbers(key, a[k]);
    if (static_cast<int>(v.size()) != size)
      p.fail(key, &n, at + " must be " + what + " (got " + std::to_string(v.size()) + " numbers)");
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(v.data(), size);
    const double norm = x.norm();
    if (!x.allFinite() || !(std::abs(norm - 1) <= kTypedUnitTolerance))
      p.fail(key, &n, at + " must have norm 1 (within " + short_double(kTypedUnitTolerance) + "; it is then normalised), got " + repr(a[k]) +
                        " of norm " + short_double(norm));
    out.push_back(x / norm);
  }
  return out;
}


void read_orientation_track(const Parser& p, const toml::table* path, const Scenario& sc, OrientationTrack<double>& track) {
  const toml::node* dirs = p.node_at(path, "directions");
  const toml::node* rots = p.node_at(path, "rotations");
  if (dirs && rots) p.fail("path.rotations", rots, "give path.directions or path.rotations, not both");
  if (!dirs && !rots) return;
  const std::string key = dirs ? "path.directions" : "path.rotations";
  const toml::node* node = dirs ? dirs : rots;
  if (sc.task == Task::position)
    p.fail(key, node, "needs an orientation task: set solver.task = \"direction\"" +
                        std::string(rots ? " or \"pose\"" : "") + " (the position task follows no orientation)");
  if (dirs && sc.task == Task::pose)
    p.fail(key, node, "a direction per point does not fix a rotation: the pose task needs path.rotations "
                    "(quaternions [w, x, y, z])");
  const std::string fixed = sc.task == Task::direction
                                ? (p.find("solver.target_direction") ? "solver.target_direction" : "")
                                : p.target_rotation_key;
  if (!fixed.empty()) p.fail(key, node, "give " + key + " or " + fixed + " (a fixed target), not both");
  if (dirs) {
    for (const Eigen::VectorXd& d : unit_vectors(p, key, *dirs, 3, "a unit vector [x, y, z]"))
      track.directions.push_back(Vec3<double>(d[0], d[1], d[2]));
  } else {
    for (const Eigen::VectorXd& q : unit_vectors(p, key, *rots, 4, "a unit quaternion [w, x, y, z]"))
      track.rotations.push_back(Eigen::Quaterniond(q[0], q[1], q[2], q[3]));
  }
}

/// path.file: the samples t, x, y, z of a sampled path from a CSV file (relative to the scenario's directory).
void read_samples_csv(const Parser& p, const std::string& key, const toml::node& n, SampledPath<double>& path,
                      Scenario& sc) {
  const std::string name = p.string(key, n);
  if (name.empty()) p.fail(key, &n, "must name a CSV file with columns t, x, y, z");
  fs::path file(name);
  if (file.is_relative() && !p.base_dir().empty()) file = fs::path(p.base_dir()) / file;
  sc.path_file = file.string();
  const InputText input = read_input_file(file.string(), kMaxSamplesBytes, "samples CSV");
  if (!input.error.empty()) p.fail(key, &n, "'" + file.string() + "': " + input.error);
  std::istringstream in(input.text);
  std::string line;
  int line_no = 0;
  std::vector<int> sample_lines;  // the file's line of each sample
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find('\0') != std::string::npos)
      throw ScenarioError(file.string() + ": line " + std::to_string(line_no) + ": contains a NUL byte (at column " +
                          std::to_string(line.find('\0') + 1) + "); a samples CSV is text");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) {
      const std::size_t a = f.find_first_not_of(" \t"), b = f.find_last_not_of(" \t");
      fields.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
    }
    if (!line.empty() && line.back() == ',') fields.push_back("");
    const std::string loc = file.string() + ": line " + std::to_string(line_no) + ": ";
    double v[4];
    bool numeric = fields.size() == 4;
    for (std::size_t c = 0; numeric && c < 4; ++c) {
      const char* s = fields[c].c_str();
      char* endp = nullptr;
      errno = 0;
      v[c] = std::strtod(s, &endp);
      if (fields[c].empty() || *endp != '\0') numeric = false;
    }
    if (!numeric && header_allowed) {
      // A header row: t, x, y, z (optionally with units: t_s, x_m, ...).
      const char* expected[4] = {"t", "x", "y", "z"};
      bool ok = fields.size() == 4;
      for (std::size_t c = 0; ok && c < 4; ++c) {
        std::string h = fields[c];
        std::transform(h.begin(), h.end(), h.begin(), [](unsigned char ch) { return std::tolower(ch); });
        ok = h == expected[c] || h.rfind(std::string(expected[c]) + "_", 0) == 0;
      }
      if (!ok)
        throw ScenarioError(loc + "expected the header t,x,y,z or 4 comma-separated numbers t [s], x, y, z [m] (got '" +
                            line + "')");
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    if (!numeric)
      throw ScenarioError(loc + "expected 4 comma-separated numbers t [s], x, y, z [m] (got '" + line + "')");
    for (double x : v)
      if (!std::isfinite(x)) throw ScenarioError(loc + "values must be finite (got '" + line + "')");
    path.times.push_back(v[0]);
    path.points.emplace_back(v[1], v[2], v[3]);
    sample_lines.push_back(line_no);
  }
  if (path.times.size() < 2)
    throw ScenarioError(file.string() + ": at least 2 samples (rows t, x, y, z) are required, found " +
                        std::to_string(path.times.size()));
  for (std::size_t k = 1; k < path.times.size(); ++k)
    if (!(path.times[k] > path.times[k - 1]))
      throw ScenarioError(file.string() + ": line " + std::to_string(sample_lines[k]) +
                          ": sample times must increase strictly (t = " + short_double(path.times[k]) + " s after " +
                          short_double(path.times[k - 1]) + " s on line " + std::to_string(sample_lines[k - 1]) + ")");
}

void read_path(Parser& p, Scenario& sc) {
  const toml::table* path = p.table("path");
  std::string type = "paper";
  if (const toml::node* t = p.node_at(path, "type")) type = p.choice("path.type", *t, kPathTypes);
  sc.path_type = type;
  if (path) {
    std::vector<std::string> allowed = {"type"};
    for (const std::string& k : path_keys(type)) allowed.push_back(k);
    std::vector<std::pair<std::string, std::string>> elsewhere;
    for (const std::string& other : kPathTypes)
      for (const std::string& k : path_keys(other))
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end() &&
            std::find_if(elsewhere.begin(), elsewhere.end(), [&](const auto& e) { return e.first == k; }) == elsewhere.end())
          elsewhere.push_back({k, "not a parameter of path type \"" + type + "\" (it belongs to type \"" + other + "\")"});
    p.check_keys(*path, "path", allowed, elsewhere);
  }
  auto required = [&](const std::string& name, const std::string& what) -> const toml::node& {
    const toml::node* n = p.node_at(path, name);
    if (!n) p.fail("path." + name, path, "required by path type \"" + type + "\": " + what);
    return *n;
  };
  if (type == "paper") {
    sc.path = PaperPath<double>{};
  } else if (type == "circle") {
    CirclePath<double> c;
    c.center = p.vec3("path.center", required("center", "the centre [x, y, z] in m"));
    c.radius = p.number("path.radius", required("radius", "the radius in m"));
    if (auto v = p.opt_number(path, "path", "omega")) c.omega = *v;
    if (auto v = p.opt_angle(path, "path", "phase")) c.phase = *v;
    if (const toml::node* n = p.node_at(path, "e1")) c.e1 = p.vec3("path.e1", *n);
    if (const toml::node* n = p.node_at(path, "e2")) c.e2 = p.vec3("path.e2", *n);
    sc.path = c;
  } else if (type == "line") {
    LinePath<double> l;
    l.start = p.vec3("path.start", required("start", "the start point [x, y, z] in m"));
    l.end = p.vec3("path.end", required("end", "the end point [x, y, z] in m"));
    l.t0 = sc.t0;
    if (auto v = p.opt_number(path, "path", "t0")) l.t0 = *v;
    l.duration = p.number("path.duration", required("duration", "the time to go from start to end in s"));
    sc.path = l;
  } else if (type == "waypoints") {
    WaypointPath<double> w;
    w.times = p.numbers("path.times", required("times", "the times t_k in s, strictly increasing"));
    w.points = points(p, "path.points", required("points", "the points [[x, y, z], ...] in m, one per time"));
    read_orientation_track(p, path, sc, w.orientation);
    sc.path = w;
  } else {  // samples
    SampledPath<double> s;
    const toml::node* file = p.node_at(path, "file");
    const toml::node* times = p.node_at(path, "times");
    const toml::node* pts = p.node_at(path, "points");
    if (file && (times || pts))
      p.fail("path.file", file, "give either path.file or path.times and path.points, not both");
    if (file) {
      read_samples_csv(p, "path.file", *file, s, sc);
    } else {
      s.times = p.numbers("path.times", required("times", "the sample times in s (or path.file, a CSV with t, x, y, z)"));
      s.points = points(p, "path.points", required("points", "the sampled points [[x, y, z], ...] in m"));
    }
    read_orientation_track(p, path, sc, s.orientation);
    sc.path = s;
  }
  const BuildResult checked = check_path(sc.path);
  if (checked.status != Status::ok) p.fail_library(checked);
}

void write_path(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>&) {
  w.key("type").value(sc.path_type);
  std::visit(
      [&](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, PaperPath<double>>) {
          w.key("equation").value("x = 0.6 + 0.2 sin t, y = 0.1 + 0.5 cos t, z = 0.4 - 0.1 cos t [m] (eq. 24)");
        } else if constexpr (std::is_same_v<P, CirclePath<double>>) {
          w.key("center_m").numbers(to_vector(p.center));
          w.key("radius_m").value(p.radius);
          w.key("omega_radps").value(p.omega);
          w.key("phase_rad").value(p.phase);
          w.key("e1").numbers(to_vector(p.e1));
          w.key("e2").numbers(to_vector(p.e2));
        } else if constexpr (std::is_same_v<P, LinePath<double>>) {
          w.key("start_m").numbers(to_vector(p.start));
          w.key("end_m").numbers(to_vector(p.end));
          w.key("t0_s").value(p.t0);
          w.key("duration_s").value(p.duration);
        } else {
          if (!sc.path_file.empty()) w.key("file").value(sc.path_file);
          w.key("times_s").numbers(p.times);
          w.key("points_m");
          write_points(w, p.points);
          if (!p.orientation.directions.empty()) {
            w.key("directions");
            write_points(w, p.orientation.directions);
          }
          if (!p.orientation.rotations.empty()) {
            w.key("rotations_wxyz").begin_array();
            for (const Eigen::Quaterniond& q : p.orientation.rotations) w.numbers(std::vector<double>{q.w(), q.x(), q.y(), q.z()});
            w.end_array();
          }
        }
      },
      sc.path);
}

}  // namespace

extern const ScenarioTable path_table = {"path", nullptr, read_path, write_path};

}  // namespace ccr::io::scenario_parser
