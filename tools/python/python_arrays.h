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
#include "handeye/geometry/target_spec.h"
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
pybind11::array_t<double> StackPoses(const std::vector<Pose>& poses);  // n x 4 x 4
std::vector<std::string> PoseSampleIds(const evaluation::DatasetInputs& inputs);
pybind11::array_t<double> RobotPoseArray(const evaluation::DatasetInputs& inputs);   // n x 4 x 4
pybind11::array_t<double> TargetPoseArray(const evaluation::DatasetInputs& inputs);  // n x 4 x 4
std::vector<std::pair<std::string, std::string>> DroppedSamples(const evaluation::DatasetInputs& inputs);

// The fixed points of a loaded dataset as calibrate()'s keyword arguments: ids, robot_poses,
// points (k_i x 3 each), point_ids (k_i ints each), target_poses when every sample has one, and
// focal_px when the dataset gives a focal length; None without fixed points.
pybind11::object FixedPointArrays(const evaluation::DatasetInputs& inputs, std::optional<double> focal_px);

// What calibrate() and check() take as numpy arrays (metres): base_from_flange (n x 4 x 4), and
// cam_from_target (n x 4 x 4), the fixed points of every sample (one k_i x 3 array per sample,
// camera frame, with their point ids; default 0..k_i-1), or both; the target model turns target
// poses into fixed points for the point methods when no points are given. The corner pixels of
// every image (one k_i x 2 array per sample, with the model point ids; default every point in model
// order) with the camera and the target model are the reprojection method's input.
struct ArrayInput {
  pybind11::array_t<double> robot_poses;
  std::optional<pybind11::array_t<double>> target_poses;
  std::optional<std::vector<pybind11::array_t<double>>> points;
  std::optional<std::vector<pybind11::array_t<double>>> point_ids;
  std::optional<std::string> target;  // "chessboard:9x6:0.025" (geometry/target_spec.h)
  std::optional<std::vector<std::string>> ids;  // "1".."n" when not given
  std::optional<std::vector<pybind11::array_t<double>>> pixels;
  std::optional<std::vector<pybind11::array_t<double>>> pixel_ids;
  std::optional<pybind11::dict> camera;  // fx, fy, cx, cy, width, height, distortion
};

// The inputs of the methods from arrays. InputError naming the array, its index and the sample for
// a wrong shape or count, a non-finite entry, a last row other than 0 0 0 1, a point id that is
// not a non-negative integer or is given twice in a sample, or points no depth sensor measures
// (the checks of points_<i>.txt, io/points.h). `robot_as_values`: the robot poses are values the
// convention check reads in every candidate reading (a transposed matrix is one), so their last
// row is not required to be 0 0 0 1.
evaluation::DatasetInputs ArrayInputs(const ArrayInput& input, bool robot_as_values = false);

// The fixed points of a sample from its k x 3 array and its ids (point_ids[index]); `index` is the
// sample's position, `sample_id` its id. InputError as ArrayInputs.
std::vector<PointObservation> SamplePoints(const pybind11::array_t<double>& points,
                                           const pybind11::array_t<double>* point_ids, std::size_t index,
                                           const std::string& sample_id);

// Intrinsics from a dict (fx, fy, cx, cy [px], width, height, distortion k1 k2 p1 p2 k3) and back.
// InputError for an unknown or missing key or a value that is not a number.
CameraIntrinsics CameraOf(const pybind11::dict& camera);
pybind11::dict CameraDict(const CameraIntrinsics& camera);

// The corner pixels of every sample (pixels=, pixel_ids=) paired with `samples` by position, with
// the camera of `input` and the model points of `target`.
evaluation::CornerObservations CornerArrays(const ArrayInput& input, const std::vector<PoseSample>& samples,
                                            const TargetSpec& target);

// The corner pixels of a loaded dataset as calibrate()'s keyword arguments: ids, robot_poses,
// target_poses, pixels, pixel_ids (when the images show part of the target), camera, target; None
// without corner pixels.
pybind11::object CornerPixelArrays(const evaluation::DatasetInputs& inputs, const std::optional<TargetSpec>& target);

// "(8, 3, 4)": the shape of `a` as numpy prints it.
std::string ShapeText(const pybind11::array& a);

}  // namespace handeye::python
