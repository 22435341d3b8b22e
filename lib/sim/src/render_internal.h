// Shared by the renderers of render.cpp (chessboards, depth) and render_targets.cpp (the other
// targets): polygon clipping and area coverage, the lighting and blur step, option checks.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/geometry/camera.h"
#include "handeye/geometry/pose.h"
#include "handeye/sim/render.h"

namespace handeye::sim::internal {

using Polygon = std::vector<Eigen::Vector2d>;

[[noreturn]] void Fail(const std::string& what);
bool FiniteNonNegative(double v);
// Throws for an image size outside 1..20000 px, fx, fy <= 0 or a non-finite value.
void CheckCamera(const CameraIntrinsics& camera);
// Throws unless cam_from_target is finite and its rotation orthonormal.
void CheckPose(const Pose& cam_from_target);
// Sutherland-Hodgman clip of `in` against the half-plane sign * (p[axis] - bound) <= 0.
void ClipHalfPlane(const Polygon& in, int axis, double bound, double sign, Polygon* out);
double PolygonArea(const Polygon& polygon);
// Adds the area-weighted albedo of the convex polygon `quad` to every pixel it covers (pixel
// (u, v) is the unit square centred on (u, v)).
void Rasterise(const Polygon& quad, double albedo, cv::Mat* coverage, cv::Mat* value);
// Tessellation n of a square of `square_px` so that distorted edges stay within 1e-3 px of chords.
int AutoSubdivisions(const CameraIntrinsics& camera, double square_px);
// Lighting (options.lighting), channels and blur applied to a CV_64FC1 albedo image: the radiance
// of RenderBoardRadiance.
cv::Mat Shade(const cv::Mat& albedo, const CameraIntrinsics& camera, const ImageRenderOptions& options);

}  // namespace handeye::sim::internal
