#pragma once
/// \file io/statics_run.hpp
/// The statics of a scenario's run (a file with a [mechanics] table), row by row: the
/// tensions that hold each recorded shape q without load (inverse statics, the smallest in
/// each cable's [tau_min, tau_max]) and where those tensions put the tip under the [load]
/// table's tip wrench and gravity at that time (forward statics, warm-started from the
/// previous row). The tau{i}_{k}_N, xl_m yl_m zl_m and statics_status columns
/// (ccr/columns.hpp) read what it fills. Offline (ccr_io); docs/statics.md.

#include <memory>

#include "ccr/columns.hpp"
#include "ccr/io/scenario.hpp"
#include "ccr/recorder.hpp"

namespace ccr::io {

/// One per run: feed it the run's records in time order.
class StaticsRecorder {
 public:
  /// The robot of a statics scenario (scenario.statics()); throws RunError when its
  /// mechanics do not validate (a scenario from the parser always does).
  explicit StaticsRecorder(const Scenario& scenario);
  ~StaticsRecorder();
  StaticsRecorder(const StaticsRecorder&) = delete;
  StaticsRecorder& operator=(const StaticsRecorder&) = delete;

  /// The statics of one record (its t and q); valid until the next call.
  const StaticsRow& record(const StepRecord<double, Dynamic>& record);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ccr::io
