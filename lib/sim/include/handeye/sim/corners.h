// Corner observations of synthetic scenes: the input of the reprojection method
// (lib/geometry/corner_types.h, docs/METHOD_REPROJECTION.md) from the same draws as the pose and
// point observations, so every method of a Monte Carlo trial sees the same noise.
#pragma once

#include "handeye/geometry/corner_types.h"
#include "handeye/sim/scene.h"
#include "handeye/sim/yang2025.h"

namespace handeye::sim {

// Measured corners, robot poses and target poses of `scene` (SimSample::corners_px,
// base_from_flange, cam_from_target), the scene's camera and board corners.
CornerDataset SceneCorners(const Scene& scene);

// The training (or test) samples of the seed 000 scene: robot poses, the first-order PnP pose and
// the measured pixels of every board corner.
CornerDataset Yang2025Corners(const Yang2025Scene& scene, bool test = false);

}  // namespace handeye::sim
