#include "handeye/geometry/opencv_convert.h"

#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace handeye {

void ToOpenCv(const Pose& pose, cv::Mat* rotation, cv::Mat* translation) {
  *rotation = cv::Mat(3, 3, CV_64F);
  *translation = cv::Mat(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rotation->at<double>(i, j) = pose.linear()(i, j);
    translation->at<double>(i, 0) = pose.translation()(i);
  }
}

Eigen::Matrix3d FromOpenCvRodrigues(const cv::Mat& rvec) {
  cv::Mat v;
  rvec.convertTo(v, CV_64F);
  if (v.total() != 3) throw std::invalid_argument("Rodrigues vector must have 3 elements");
  v = v.reshape(1, 3);
  return ExpSO3(Eigen::Vector3d(v.at<double>(0), v.at<double>(1), v.at<double>(2)));
}

cv::Mat ToOpenCvRodrigues(const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d w = LogSO3(rotation);
  cv::Mat v(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) v.at<double>(i) = w(i);
  return v;
}

Pose FromOpenCv(const cv::Mat& rotation_or_rodrigues, const cv::Mat& translation) {
  cv::Mat t;
  translation.convertTo(t, CV_64F);
  if (t.total() != 3) throw std::invalid_argument("translation must have 3 elements");
  t = t.reshape(1, 3);
  Eigen::Matrix3d r;
  if (rotation_or_rodrigues.rows == 3 && rotation_or_rodrigues.cols == 3) {
    cv::Mat m;
    rotation_or_rodrigues.convertTo(m, CV_64F);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = m.at<double>(i, j);
  } else {
    r = FromOpenCvRodrigues(rotation_or_rodrigues);
  }
  return MakePose(r, Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)));
}

}  // namespace handeye
