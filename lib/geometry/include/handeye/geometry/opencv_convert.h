// Conversions between handeye::Pose and OpenCV's (R, t) and Rodrigues vectors. OpenCV's
// R_gripper2base is base_from_gripper, R_target2cam is cam_from_target (docs/FRAMES.md).
#pragma once

#include <opencv2/core.hpp>

#include "handeye/geometry/pose.h"

namespace handeye {

// 3x3 CV_64F rotation and 3x1 CV_64F translation.
void ToOpenCv(const Pose& pose, cv::Mat* rotation, cv::Mat* translation);
// Accepts a 3x3 rotation or a 3x1/1x3 Rodrigues vector, and a 3x1/1x3 translation, float or double.
Pose FromOpenCv(const cv::Mat& rotation_or_rodrigues, const cv::Mat& translation);
cv::Mat ToOpenCvRodrigues(const Eigen::Matrix3d& rotation);  // 3x1 CV_64F
Eigen::Matrix3d FromOpenCvRodrigues(const cv::Mat& rvec);

}  // namespace handeye
