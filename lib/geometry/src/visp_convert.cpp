#include "handeye/geometry/visp_convert.h"

namespace handeye {

vpRotationMatrix ToVispRotation(const Eigen::Matrix3d& r) {
  vpRotationMatrix m;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) m[i][j] = r(i, j);
  return m;
}

Eigen::Matrix3d FromVisp(const vpRotationMatrix& r) {
  Eigen::Matrix3d m;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) m(i, j) = r[i][j];
  return m;
}

vpHomogeneousMatrix ToVisp(const Pose& pose) {
  vpHomogeneousMatrix m;
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j) m[i][j] = pose.matrix()(i, j);
  return m;
}

Pose FromVisp(const vpHomogeneousMatrix& m) {
  Pose pose = Pose::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) pose.matrix()(i, j) = m[static_cast<unsigned>(i)][static_cast<unsigned>(j)];
  return pose;
}

vpPoseVector ToVispPoseVector(const Pose& pose) {
  const Eigen::Vector3d w = LogSO3(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  return vpPoseVector(t.x(), t.y(), t.z(), w.x(), w.y(), w.z());
}

Pose FromVisp(const vpPoseVector& v) {
  return MakePose(ExpSO3(Eigen::Vector3d(v[3], v[4], v[5])), Eigen::Vector3d(v[0], v[1], v[2]));
}

vpThetaUVector ToVispThetaU(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d w = LogSO3(r);
  return vpThetaUVector(w.x(), w.y(), w.z());
}

Eigen::Matrix3d FromVisp(const vpThetaUVector& tu) {
  return ExpSO3(Eigen::Vector3d(tu[0], tu[1], tu[2]));
}

vpQuaternionVector ToVispQuaternion(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  return vpQuaternionVector(q.x(), q.y(), q.z(), q.w());
}

Eigen::Matrix3d FromVisp(const vpQuaternionVector& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
}

}  // namespace handeye
