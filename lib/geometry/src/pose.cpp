#include "handeye/geometry/pose.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace handeye {

Pose MakePose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m) {
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = translation_m;
  return pose;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  if (theta < 1e-12) {
    Eigen::Matrix3d k;
    k << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    return Eigen::Matrix3d::Identity() + k;  // first order is exact to machine precision here
  }
  return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r) {
  // Through the quaternion: well conditioned at 0 and at pi.
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-15) return 2.0 * v;  // theta ~ 2 s
  const double theta = 2.0 * std::atan2(s, q.w());
  return v * (theta / s);
}

double RotationDistanceRad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return LogSO3(a.transpose() * b).norm();
}

double RotationDistanceRad(const Pose& a, const Pose& b) {
  return RotationDistanceRad(Eigen::Matrix3d(a.linear()), Eigen::Matrix3d(b.linear()));
}

double TranslationDistanceM(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

bool IsFinite(const Pose& pose) { return pose.matrix().allFinite(); }

bool IsRotation(const Eigen::Matrix3d& r, double tolerance, std::string* why) {
  if (!r.allFinite()) {
    if (why) *why = "rotation has a non-finite entry";
    return false;
  }
  const double ortho = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = r.determinant();
  if (ortho > tolerance || std::abs(det - 1.0) > tolerance) {
    if (why) {
      std::ostringstream os;
      os << "rotation is not orthonormal (max |R^T R - I| = " << ortho << ", det = " << det
         << ", tolerance " << tolerance << ")";
      *why = os.str();
    }
    return false;
  }
  return true;
}

Pose MeanPose(const std::vector<Pose>& poses) {
  Eigen::Matrix3d sum_r = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum_t = Eigen::Vector3d::Zero();
  for (const Pose& p : poses) {
    sum_r += p.linear();
    sum_t += p.translation();
  }
  if (poses.empty()) return Pose::Identity();
  return MakePose(ProjectToSO3(sum_r), sum_t / static_cast<double>(poses.size()));
}

}  // namespace handeye
