#include "handeye/sim/corners.h"

namespace handeye::sim {

CornerDataset SceneCorners(const Scene& scene) {
  CornerDataset data;
  data.camera = scene.options.camera;
  data.points_in_target = scene.options.board.CornersInTarget();
  for (const SimSample& s : scene.samples)
    data.samples.push_back({s.id, s.base_from_flange, s.cam_from_target, s.corners_px, {}});
  return data;
}

CornerDataset Yang2025Corners(const Yang2025Scene& scene, bool test) {
  CornerDataset data;
  data.camera = scene.options.camera;
  data.points_in_target = scene.options.board.CornersInTarget();
  const auto& samples = test ? scene.test : scene.train;
  const auto& corners = test ? scene.test_corners_px : scene.train_corners_px;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    data.samples.push_back({samples[i].id, samples[i].base_from_flange,
                            samples[i].cam_from_target.value_or(Pose::Identity()), corners[i], {}});
  }
  return data;
}

}  // namespace handeye::sim
