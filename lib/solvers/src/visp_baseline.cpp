// ViSP adapter: vpHandEyeCalibration::calibrate(cMo, rMe, eMc). ViSP's aMb is our a_from_b, so the
// inputs are cam_from_target and base_from_flange (flange_from_base for eye-to-hand).
#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <unistd.h>
#include <iostream>
#include <sstream>
#include <visp3/core/vpException.h>
#include <visp3/vision/vpHandEyeCalibration.h>

#include "handeye/geometry/visp_convert.h"
#include "handeye/solvers/baselines.h"
#include "handeye/solvers/validate.h"

namespace handeye {
namespace {

// ViSP 3.5's calibrate prints intermediate results ("Rotation and translation after VVS") to
// standard output, both through std::cout and printf. The library never prints, so for the
// duration of the call std::cout is redirected to a buffer and file descriptor 1 to /dev/null.
// (Process-wide while it lasts: do not call SolveVisp concurrently with other stdout writers.)
class StdoutSilencer {
 public:
  StdoutSilencer() : old_(std::cout.rdbuf(buffer_.rdbuf())) {
    std::fflush(stdout);
    saved_fd_ = ::dup(STDOUT_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (saved_fd_ >= 0 && null_fd >= 0) ::dup2(null_fd, STDOUT_FILENO);
    if (null_fd >= 0) ::close(null_fd);
  }
  ~StdoutSilencer() {
    std::fflush(stdout);
    if (saved_fd_ >= 0) {
      ::dup2(saved_fd_, STDOUT_FILENO);
      ::close(saved_fd_);
    }
    std::cout.rdbuf(old_);
  }
  StdoutSilencer(const StdoutSilencer&) = delete;
  StdoutSilencer& operator=(const StdoutSilencer&) = delete;

 private:
  std::ostringstream buffer_;
  std::streambuf* old_;
  int saved_fd_ = -1;
};

}  // namespace

HandEyeResult SolveVisp(const std::vector<PoseSample>& samples, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  HandEyeResult result;
  if (!BeginResult("visp", CheckSamples(samples, options), options.setup, &result)) return result;
  std::vector<vpHomogeneousMatrix> c_m_o, r_m_e;
  for (const PoseSample& s : samples) {
    c_m_o.push_back(ToVisp(s.cam_from_target));
    r_m_e.push_back(ToVisp(WorldFromHand(s, options.setup)));
  }
  vpHomogeneousMatrix e_m_c;
  int code = -1;
  try {
    StdoutSilencer silence;
    code = vpHandEyeCalibration::calibrate(c_m_o, r_m_e, e_m_c);
  } catch (const vpException& e) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("vpHandEyeCalibration::calibrate threw: ") + e.what();
    return result;
  }
  if (code != 0) {
    // ViSP's own tool exits with success here; we do not.
    result.status = SolveStatus::kNumericalFailure;
    result.message = "vpHandEyeCalibration::calibrate failed (return code " +
                     std::to_string(code) + ")";
    return result;
  }
  FinishResult(samples, FromVisp(e_m_c), SolveStatus::kConverged,
               "Tsai rotation + linear translation, refined by virtual visual servoing", options,
               &result);
  result.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace handeye
