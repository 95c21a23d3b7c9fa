// Eigen values in the scenario JSON (internal to ccr_io): vectors as arrays of numbers,
// 3 x 3 matrices and point lists as arrays of rows.
#pragma once

#include <vector>

#include "ccr/types.hpp"
#include "../json_writer.hpp"

namespace ccr::io::scenario_parser {

inline std::vector<double> to_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
inline std::vector<double> to_vector(const Vec3<double>& v) { return {v[0], v[1], v[2]}; }

inline void write_matrix(detail::JsonWriter& w, const Mat3<double>& m) {
  w.begin_array();
  for (int r = 0; r < 3; ++r) w.numbers(std::vector<double>{m(r, 0), m(r, 1), m(r, 2)});
  w.end_array();
}

inline void write_points(detail::JsonWriter& w, const std::vector<Vec3<double>>& pts) {
  w.begin_array();
  for (const Vec3<double>& p : pts) w.numbers(to_vector(p));
  w.end_array();
}

}  // namespace ccr::io::scenario_parser
