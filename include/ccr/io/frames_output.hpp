#pragma once
/// \file io/frames_output.hpp
/// The CRVisToolkit frames file as a further output of a run (ccr_sim --frames).

#include <string>

#include "ccr/io/scenario.hpp"
#include "ccr/io/trajectory.hpp"

namespace ccr::io {

/// The ExtraOutput of `ccr_sim --frames PATH`: records the time and configuration of every
/// row written and, after the run, gives the frames file (toolkit_frames_json, docs/crvis.md)
/// at `count` instants spread evenly over the rows, the first and the last included (all
/// rows if there are fewer), with one frame per disk (per_section = cables.disk_gaps).
/// Throws ccr::Error if count < 1.
ExtraOutput toolkit_frames_output(const Scenario& scenario, const std::string& path, int count);

}  // namespace ccr::io
