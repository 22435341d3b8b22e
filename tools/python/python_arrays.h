// numpy arrays <-> the library's types for the Python module (handeye_module.cpp).
#pragma once

#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "handeye/evaluation/compare.h"
#include "handeye/solvers/registry.h"

namespace handeye::python {

// Bad input: raised in Python as handeye.Error (a ValueError) with this message.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A HandEyeResult with the transforms of its setup, as numpy-ready values.
struct PyResult {
  explicit PyResult(const HandEyeResult& r);
  std::string method, setup, status, message;
  bool usable = false;
  Pose camera_mount = Pose::Identity();
  Pose target_mount = Pose::Identity();
  std::vector<std::string> residual_ids;
  Eigen::MatrixXd residuals;  // n x 2: rotation [deg], translation [m]
  std::vector<std::pair<std::string, std::string>> rejected;
  std::vector<std::string> warnings;
  bool sigma_available = false;
  std::string sigma_message;
  double rotation_sigma_deg = 0.0;
  double translation_sigma_m = 0.0;
  Eigen::MatrixXd covariance;  // 6 x 6
};

const char* InputName(MethodInput input);  // "target poses", "fixed points", "corner pixels"

pybind11::array_t<double> PoseArray(const Pose& pose);             // 4 x 4
pybind11::array_t<double> MatrixArray(const Eigen::MatrixXd& m);   // rows x cols
std::vector<std::string> PoseSampleIds(const evaluation::DatasetInputs& inputs);
pybind11::array_t<double> RobotPoseArray(const evaluation::DatasetInputs& inputs);   // n x 4 x 4
pybind11::array_t<double> TargetPoseArray(const evaluation::DatasetInputs& inputs);  // n x 4 x 4
std::vector<std::pair<std::string, std::string>> DroppedSamples(const evaluation::DatasetInputs& inputs);

// The inputs of the target-pose methods from two n x 4 x 4 arrays (base_from_flange,
// cam_from_target) and the sample ids ("1".."n" when not given). InputError naming the array and
// the sample for a wrong shape, a non-finite entry or a last row other than 0 0 0 1.
evaluation::DatasetInputs PoseInputs(const pybind11::array_t<double>& robot_poses,
                                     const pybind11::array_t<double>& target_poses,
                                     const std::optional<std::vector<std::string>>& ids);

}  // namespace handeye::python
