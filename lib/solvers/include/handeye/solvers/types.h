// The common input, options and result types of every solver: result.h (PoseSample,
// HandEyeResult) and options.h (SolverOptions). Each method family's own options and diagnostics
// are in its header (fixed_point_options.h, motion_pairs.h, reprojection_options.h). Frames:
// docs/FRAMES.md.
#pragma once

#include "handeye/solvers/options.h"
#include "handeye/solvers/result.h"
