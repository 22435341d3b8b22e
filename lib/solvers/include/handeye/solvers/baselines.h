// Baseline solvers from the libraries every user already has: OpenCV's cv::calibrateHandEye
// (Tsai-Lenz 1989, Park-Martin 1994, Horaud-Dornaika 1995, Andreff et al. 1999, Daniilidis 1999)
// and ViSP's vpHandEyeCalibration (Tsai linear solve + virtual visual servoing refinement).
// Thin adapters: they convert at the boundary and share the checks and residuals of validate.h.
#pragma once

#include <vector>

#include "handeye/solvers/types.h"

namespace handeye {

enum class OpenCvMethod { kTsai, kPark, kHoraud, kAndreff, kDaniilidis };

HandEyeResult SolveOpenCv(const std::vector<PoseSample>& samples, OpenCvMethod method,
                          const SolverOptions& options = {});

HandEyeResult SolveVisp(const std::vector<PoseSample>& samples, const SolverOptions& options = {});

}  // namespace handeye
