// Conversions between handeye::Pose and ViSP types. ViSP names a transform aMb = a_from_b, the same
// convention as ours, so no inversion happens here.
#pragma once

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpThetaUVector.h>

#include "handeye/geometry/pose.h"

namespace handeye {

vpHomogeneousMatrix ToVisp(const Pose& pose);
Pose FromVisp(const vpHomogeneousMatrix& m);
vpPoseVector ToVispPoseVector(const Pose& pose);
Pose FromVisp(const vpPoseVector& v);
vpRotationMatrix ToVispRotation(const Eigen::Matrix3d& r);
Eigen::Matrix3d FromVisp(const vpRotationMatrix& r);
vpThetaUVector ToVispThetaU(const Eigen::Matrix3d& r);
Eigen::Matrix3d FromVisp(const vpThetaUVector& tu);
vpQuaternionVector ToVispQuaternion(const Eigen::Matrix3d& r);
Eigen::Matrix3d FromVisp(const vpQuaternionVector& q);

}  // namespace handeye
