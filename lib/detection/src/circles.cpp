#include "handeye/detection/circles.h"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "grid_labels.h"
#include "target_input.h"

namespace handeye::detection {
namespace {

// Intensity-weighted centroid of the circle around `c`: the pixels of a disc of radius `radius`
// (half the distance to the nearest neighbouring centre, so it holds the whole circle and none of
// its neighbours) weighted by (paper - intensity), the paper level a plane fitted to the outer
// ring of the disc (lighting gradients). Unclamped weights keep the paper's noise unbiased. The
// disc is re-centred until the step is below 1e-3 px (at most 10 times). False when the disc
// leaves the image or the weights vanish.
bool RefineCentroid(const cv::Mat& ink_dark, double radius, Eigen::Vector2d* c) {
  Eigen::Vector2d centre = *c;
  for (int it = 0; it < 10; ++it) {
    const int u0 = static_cast<int>(std::floor(centre.x() - radius)), u1 = static_cast<int>(std::ceil(centre.x() + radius));
    const int v0 = static_cast<int>(std::floor(centre.y() - radius)), v1 = static_cast<int>(std::ceil(centre.y() + radius));
    if (u0 < 0 || v0 < 0 || u1 >= ink_dark.cols || v1 >= ink_dark.rows) return false;
    // Paper plane I = a + b du + c dv over the ring 0.8 R .. R.
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const double du = u - centre.x(), dv = v - centre.y(), r = std::hypot(du, dv);
        if (r < 0.8 * radius || r > radius) continue;
        const Eigen::Vector3d row(1.0, du, dv);
        ata += row * row.transpose();
        atb += row * ink_dark.at<unsigned char>(v, u);
      }
    }
    if (std::abs(ata.determinant()) < 1e-9) return false;
    const Eigen::Vector3d plane = ata.ldlt().solve(atb);
    double sw = 0, su = 0, sv = 0;
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const double du = u - centre.x(), dv = v - centre.y();
        if (std::hypot(du, dv) > radius) continue;
        const double w = plane(0) + plane(1) * du + plane(2) * dv - ink_dark.at<unsigned char>(v, u);
        sw += w;
        su += w * du;
        sv += w * dv;
      }
    }
    if (!(sw > 0)) return false;
    const Eigen::Vector2d step(su / sw, sv / sw);
    centre += step;
    if (step.norm() < 1e-3) break;
  }
  if (!centre.allFinite() || (centre - *c).norm() > 0.5 * radius) return false;
  *c = centre;
  return true;
}

}  // namespace

CornerDetection DetectCircleGrid(const cv::Mat& image, const TargetSpec& target, const DetectorOptions& options) {
  CornerDetection result;
  const bool grid = target.type == TargetType::kCircles || target.type == TargetType::kCirclesAsymmetric;
  cv::Mat gray = CheckedGray(image, target, grid, "a circle grid", &result.reason);
  if (gray.empty()) return result;
  if (target.polarity == Polarity::kLightOnDark) gray = 255 - gray;
  if (options.circle_smoothing_px > 0) {
    cv::Mat smoothed;  // never in place: gray may share the caller's pixels
    cv::GaussianBlur(gray, smoothed, cv::Size(0, 0), options.circle_smoothing_px);
    gray = smoothed;
  }
  cv::SimpleBlobDetector::Params params;
  params.filterByColor = true;
  params.blobColor = 0;  // dark blobs (the image is inverted for light circles)
  params.filterByArea = true;
  params.minArea = static_cast<float>(options.circle_min_area_px);
  params.maxArea = static_cast<float>(options.circle_max_area_fraction * gray.total());
  const cv::Ptr<cv::FeatureDetector> blobs = cv::SimpleBlobDetector::create(params);
  const cv::Size pattern(target.cols, target.rows);
  const int base = target.type == TargetType::kCircles ? cv::CALIB_CB_SYMMETRIC_GRID : cv::CALIB_CB_ASYMMETRIC_GRID;
  std::vector<cv::Point2f> centres;
  bool found = false;
  try {
    found = cv::findCirclesGrid(gray, pattern, centres, base, blobs);
    result.detector = "circles";
    if (!found) {
      centres.clear();
      found = cv::findCirclesGrid(gray, pattern, centres, base | cv::CALIB_CB_CLUSTERING, blobs);
      result.detector = "circles+clustering";
    }
  } catch (const cv::Exception& e) {
    result.detector.clear();
    result.reason = std::string("findCirclesGrid failed: ") + e.what();
    return result;
  }
  const std::string name = target.ToText();
  if (!found || centres.size() != static_cast<std::size_t>(target.PointCount())) {
    result.detector.clear();
    result.reason = "no " + std::to_string(target.cols) + "x" + std::to_string(target.rows) + " " +
                    (target.type == TargetType::kCircles ? "symmetric" : "asymmetric") + " circle grid (" +
                    ToString(target.polarity) + ") found";
    return result;
  }
  std::vector<Eigen::Vector2d> px;
  for (const cv::Point2f& p : centres) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      result.detector.clear();
      result.reason = "detector returned a non-finite centre";
      return result;
    }
    px.emplace_back(p.x, p.y);
  }
  std::string why;
  if (!internal::LabelFullGrid(target, &px, &why)) {
    result.reason = why + " (" + result.detector + " detector)";
    result.detector.clear();
    return result;
  }
  if (options.circle_refine) {
    // The dark-ink image the centroids weigh (light circles inverted), unsmoothed.
    cv::Mat ink = ToGray8(image);
    if (target.polarity == Polarity::kLightOnDark) ink = 255 - ink;
    const std::vector<double> spacing = internal::NeighbourSpacingPx(target, px);
    for (std::size_t k = 0; k < px.size(); ++k) {
      Eigen::Vector2d c = px[k];
      if (RefineCentroid(ink, 0.5 * spacing[k], &c)) px[k] = c;
    }
  }
  result.grid_irregularity = internal::GridIrregularity(target, px);
  if (options.max_grid_irregularity > 0 && !(result.grid_irregularity <= options.max_grid_irregularity)) {
    std::ostringstream os;
    os << "the centres found by the " << result.detector << " detector do not form a regular " << name
       << " grid (irregularity " << result.grid_irregularity << " > " << options.max_grid_irregularity << ")";
    result.reason = os.str();
    result.detector.clear();
    return result;
  }
  result.corners_px = std::move(px);
  for (int k = 0; k < target.PointCount(); ++k) result.point_ids.push_back(k);
  result.found = true;
  return result;
}

std::vector<Eigen::Vector2d> CirclePerspectiveShiftPx(const TargetSpec& target, const std::vector<int>& point_ids,
                                                      const CameraIntrinsics& camera, const Pose& cam_from_target) {
  Eigen::Matrix3d h;
  h.col(0) = cam_from_target.linear().col(0);
  h.col(1) = cam_from_target.linear().col(1);
  h.col(2) = cam_from_target.translation();
  const Eigen::Matrix3d h_inv = h.inverse();  // normalised image -> target plane
  const double r = 0.5 * target.size_m;
  std::vector<Eigen::Vector2d> shift;
  for (int id : point_ids) {
    const Eigen::Vector3d c = target.Point(id);
    Eigen::Matrix3d q;
    q << 1, 0, -c.x(), 0, 1, -c.y(), -c.x(), -c.y(), c.x() * c.x() + c.y() * c.y() - r * r;
    const Eigen::Matrix3d conic = h_inv.transpose() * q * h_inv;  // in normalised image coordinates
    const Eigen::Vector2d centre = -conic.topLeftCorner<2, 2>().inverse() * conic.topRightCorner<2, 1>();
    const Eigen::Vector2d ellipse_px = camera.Project(Eigen::Vector3d(centre.x(), centre.y(), 1.0));
    shift.push_back(ellipse_px - camera.Project(cam_from_target * c));
  }
  return shift;
}

}  // namespace handeye::detection
