// Which pairs of stations the motion-based linear solvers (tsai, park) use: MotionPairOptions
// (SolverOptions::motion_pairs). docs/METHODS.md, linear.h.
#pragma once

#include <string>

namespace handeye {

// Which pairs of stations the motion-based linear solvers (tsai, park) use, and which they skip.
enum class MotionPairs {
  kAuto,         // kAll up to auto_all_max_samples samples, else kStarConsecutive (linear time)
  kConsecutive,  // (i, i+1): n-1 pairs
  kStar,         // (r, i) for every i != r, r the middle sample: n-1 pairs
  kStarConsecutive,  // the union of the two above: 2n-4 pairs, linear time
  kAll,          // every (i, j), i < j: n(n-1)/2 pairs (what OpenCV and ViSP use)
};
const char* ToString(MotionPairs pairs);
bool ParseMotionPairs(const std::string& name, MotionPairs* pairs);

struct MotionPairOptions {
  MotionPairs pairs = MotionPairs::kAuto;
  // kAuto uses every pair up to this many samples (19900 pairs, under a millisecond), beyond it the
  // linear-time star + consecutive set.
  int auto_all_max_samples = 200;
  // A pair whose robot motion rotates by less than this carries no rotation information and, in
  // Tsai's equations, amplifies noise (OpenCV PR #24897 skips such pairs since 4.10): skipped.
  double min_pair_rotation_deg = 2.0;
  // Tsai only: a pair rotating by more than 180 - this is skipped (Tsai's 2 sin(theta/2) axis
  // loses its sign there; OpenCV PR #24897 skips them as well).
  double max_pair_rotation_margin_deg = 2.0;
  bool IsValid(std::string* why) const;
};

}  // namespace handeye
