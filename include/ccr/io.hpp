#pragma once
/// \file io.hpp
/// Scenario files, runs and their CSV / JSON output: the compiled library ccr_io
/// (CMake target ccr::io). Not part of the real-time core; needs exceptions.

#include "ccr/io/input_file.hpp"
#include "ccr/io/output_file.hpp"
#include "ccr/io/scenario.hpp"
#include "ccr/io/sha256.hpp"
#include "ccr/io/statics_run.hpp"
#include "ccr/io/trajectory.hpp"
