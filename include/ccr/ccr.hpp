#pragma once
/// \file ccr.hpp
/// The real-time core of ccr, for users: models, chain kinematics, disks and holes, cables, paths and the CLIK solver.
/// No file I/O; compiles with -fno-exceptions -fno-rtti, with float and double.

#include "ccr/cables.hpp"
#include "ccr/chart.hpp"
#include "ccr/clik.hpp"
#include "ccr/disks.hpp"
#include "ccr/ik.hpp"
#include "ccr/limits.hpp"
#include "ccr/recorder.hpp"
#include "ccr/run.hpp"
#include "ccr/solver_options.hpp"
#include "ccr/task.hpp"
#include "ccr/kinematics.hpp"
#include "ccr/model.hpp"
#include "ccr/paths.hpp"
#include "ccr/section.hpp"
#include "ccr/status.hpp"
#include "ccr/types.hpp"
