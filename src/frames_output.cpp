// The CRVisToolkit frames file as a further output of a run (ccr_sim --frames).

#include "ccr/io/frames_output.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "ccr/io/toolkit_frames.hpp"

namespace ccr::io {

namespace {

/// The rows a run wrote: their times [s] and configurations.
struct RecordedRows {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q;
};

/// `count` row indices spread evenly over 0 .. rows-1, the ends included, without repeats.
std::vector<std::size_t> even_picks(std::size_t rows, int count) {
  std::vector<std::size_t> picks;
  if (rows == 0) return picks;
  const std::size_t want = std::min(rows, static_cast<std::size_t>(count));
  for (std::size_t j = 0; j < want; ++j) {
    const std::size_t k =
        want == 1 ? 0 : static_cast<std::size_t>(std::lround(double(j) * double(rows - 1) / double(want - 1)));
    if (picks.empty() || picks.back() != k) picks.push_back(k);
  }
  return picks;
}

}  // namespace

ExtraOutput toolkit_frames_output(const Scenario& sc, const std::string& path, int count) {
  if (count < 1) throw Error(Status::invalid_input, "frames: the instant count must be >= 1, got " + std::to_string(count));
  auto rows = std::make_shared<RecordedRows>();
  ExtraOutput out;
  out.path = path;
  out.record = [rows](const Record& rec) {
    rows->t.push_back(rec.t);
    rows->q.emplace_back(rec.q);
  };
  out.text = [rows, count, robot = sc.robot]() {
    const Model<double, Dynamic> model = build_model<double, Dynamic>(robot);
    const std::vector<std::size_t> picks = even_picks(rows->t.size(), count);
    std::vector<double> t;
    MatX<double> Q(static_cast<Eigen::Index>(picks.size()), model.dof());
    for (std::size_t j = 0; j < picks.size(); ++j) {
      t.push_back(rows->t[picks[j]]);
      Q.row(static_cast<Eigen::Index>(j)) = rows->q[picks[j]].transpose();
    }
    return toolkit_frames_json(model, t, Q, robot.disk_gaps);
  };
  return out;
}

}  // namespace ccr::io
