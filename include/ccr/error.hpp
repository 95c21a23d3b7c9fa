#pragma once
/// \file error.hpp
/// The one exception type of ccr and the throwing convenience wrappers, for
/// set-up code built with exceptions. Not part of the real-time core (ccr.hpp).

#if !defined(__cpp_exceptions)
#error "ccr/error.hpp needs exceptions; the real-time core (ccr/ccr.hpp) reports with ccr::Status instead"
#endif

#include <stdexcept>
#include <string>

#include "ccr/model.hpp"

namespace ccr {

/// Thrown by set-up code (model construction, scenario parsing, I/O) with a message
/// naming the field, key or line and the rule it broke.
class Error : public std::runtime_error {
 public:
  Error(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  /// The status the failing call reported (invalid_input for bad set-up data).
  Status status() const noexcept { return status_; }

 private:
  Status status_;
};

/// make_model that throws ccr::Error instead of returning a failed BuildResult.
template <typename S, int N>
Model<S, N> build_model(const RobotSpec<S>& spec) {
  Model<S, N> model;
  const BuildResult result = make_model(spec, model);
  if (result.status != Status::ok) throw Error(result.status, result.message);
  return model;
}

}  // namespace ccr
