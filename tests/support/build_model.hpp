#pragma once
/// \file build_model.hpp
/// A model built from a spec inside a Catch2 test: the test fails (with make_model's
/// message) when the spec is invalid.

#include <catch2/catch.hpp>

#include "ccr/model.hpp"

namespace ccr_test {

template <int N>
ccr::Model<double, N> build(const ccr::RobotSpec<double>& spec) {
  ccr::Model<double, N> model;
  const ccr::BuildResult r = ccr::make_model(spec, model);
  INFO(r.message);
  REQUIRE(r.status == ccr::Status::ok);
  return model;
}

}  // namespace ccr_test
