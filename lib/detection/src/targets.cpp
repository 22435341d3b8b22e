#include "handeye/detection/targets.h"

#include <sstream>
#include <stdexcept>

#include "handeye/detection/image.h"
#include "handeye/detection/target_points.h"

namespace handeye::detection {

std::vector<ImageResult> DetectTargets(const std::vector<ImageInput>& images,
                                       const BoardSpec& board, const CameraIntrinsics& camera,
                                       const DetectorOptions& options,
                                       const PoseOptions& pose_options) {
  return DetectTargets(images, TargetSpec::Chessboard(board), camera, options, pose_options);
}

std::vector<ImageResult> DetectTargets(const std::vector<ImageInput>& images,
                                       const TargetSpec& target, const CameraIntrinsics& camera,
                                       const DetectorOptions& options,
                                       const PoseOptions& pose_options) {
  std::vector<ImageResult> results;
  results.reserve(images.size());
  for (const ImageInput& input : images) {
    ImageResult r;
    r.id = input.id;
    r.path = input.path;
    cv::Mat image;
    try {
      image = LoadImage(input.path);
    } catch (const std::exception& e) {
      r.corners.reason = std::string("cannot read image: ") + e.what();
      r.pose.reason = "no corners";
      results.push_back(std::move(r));
      continue;
    }
    r.corners = DetectTargetPoints(image, target, options);
    if (!r.corners.found) {
      r.pose.reason = "no corners";
    } else if (camera.width_px > 0 && camera.height_px > 0 &&
               (image.cols != camera.width_px || image.rows != camera.height_px)) {
      std::ostringstream os;
      os << "image is " << image.cols << "x" << image.rows << " px, the intrinsics are for "
         << camera.width_px << "x" << camera.height_px << " px";
      r.pose.reason = os.str();
    } else {
      r.pose = EstimateTargetPose(r.corners.corners_px, r.corners.point_ids, target, camera, pose_options);
    }
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace handeye::detection
