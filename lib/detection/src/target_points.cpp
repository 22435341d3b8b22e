#include "handeye/detection/target_points.h"

#include "handeye/detection/apriltag.h"
#include "handeye/detection/charuco.h"
#include "handeye/detection/circles.h"

namespace handeye::detection {

CornerDetection DetectTargetPoints(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options) {
  switch (target.type) {
    case TargetType::kChessboard:
      return DetectChessboard(image, target.AsBoard(), options);
    case TargetType::kCircles:
    case TargetType::kCirclesAsymmetric:
      return DetectCircleGrid(image, target, options);
    case TargetType::kCharuco:
      return DetectCharuco(image, target, options);
    case TargetType::kAprilTag:
      return DetectAprilTags(image, target, options);
  }
  CornerDetection r;
  r.reason = std::string("no detector for ") + ToString(target.type) + " targets";
  return r;
}

}  // namespace handeye::detection
