#pragma once
/// \file validation.hpp
/// The result of a set-up check (make_model, check_solver_options, check_path): a status
/// and, when a rule is broken, which field broke which rule with which value, as data. Each
/// layer words it for its users: the message below for C++ and Python, the scenario parser
/// maps the field to its key and line in the file. Set-up only.

#include <string>
#include <utility>

#include "ccr/status.hpp"

namespace ccr {

/// Where a value sits in a robot, solver or path description: a dotted path, with a
/// 1-based element index into its head when the head is a list.
/// Examples: {"robot.lengths", 2, ""} (robot.lengths[2]), {"cables", 3, ".radius"}
/// (cables[3].radius), {"limits", 1, ".beta_max"}, {"solver.dt"}, {"path.times", 4, ""}.
struct FieldPath {
  FieldPath() = default;
  FieldPath(std::string head_, int index_ = 0, std::string tail_ = "")
      : head(std::move(head_)), index(index_), tail(std::move(tail_)) {}

  std::string head;  ///< the field or the list, e.g. "solver.dt", "cables"
  int index = 0;     ///< element of head, from 1 (sections, cables, samples); 0: none
  std::string tail;  ///< the member of that element, e.g. ".radius"; empty for none

  /// The field without its index, e.g. "cables.radius".
  std::string key() const { return head + tail; }
  /// As written in messages, e.g. "cables[3].radius".
  std::string text() const { return index > 0 ? head + "[" + std::to_string(index) + "]" + tail : head + tail; }
};

/// Outcome of a set-up check: a status and, when not ok, the field, the rule it broke and
/// its value (empty when it is not one number), and the whole message naming all three.
struct BuildResult {
  Status status = Status::ok;
  std::string message;  ///< e.g. "robot.lengths[2] = -0.500000: a section length must be finite and > 0 m"
  FieldPath field;      ///< the field that broke the rule
  std::string rule;     ///< the rule, e.g. "a section length must be finite and > 0 m"
  std::string value;    ///< the value that broke it, as text; empty when not one value
};

namespace detail {

/// A failed check of field against rule, value given as text (or empty): message
/// "field = value: rule" (or "field: rule").
inline BuildResult violation(FieldPath field, std::string rule, std::string value = "") {
  BuildResult r;
  r.status = Status::invalid_input;
  r.message = field.text() + (value.empty() ? "" : " = " + value) + ": " + rule;
  r.field = std::move(field);
  r.rule = std::move(rule);
  r.value = std::move(value);
  return r;
}

/// The same with a message worded otherwise (a rule about two fields, or a path's kind).
inline BuildResult violation_worded(FieldPath field, std::string rule, std::string message) {
  BuildResult r = violation(std::move(field), std::move(rule));
  r.message = std::move(message);
  return r;
}

/// A number as text in messages, e.g. "-0.500000".
template <typename S>
std::string num(S x) {
  return std::to_string(static_cast<double>(x));
}

}  // namespace detail

}  // namespace ccr
