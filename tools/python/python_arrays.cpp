#include "python_arrays.h"

#include <cmath>

namespace py = pybind11;

namespace handeye::python {

PyResult::PyResult(const HandEyeResult& r)
    : method(r.method),
      setup(ToString(r.setup)),
      status(ToString(r.status)),
      message(r.message),
      usable(r.usable()),
      residuals(static_cast<Eigen::Index>(r.residuals.size()), 2),
      warnings(r.warnings),
      sigma_available(r.uncertainty.available),
      sigma_message(r.uncertainty.message),
      rotation_sigma_deg(r.uncertainty.rotation_sigma_deg),
      translation_sigma_m(r.uncertainty.translation_sigma_m),
      covariance(r.uncertainty.covariance) {
  if (usable) {
    camera_mount = r.camera_mount();
    target_mount = r.target_mount();
  }
  for (std::size_t k = 0; k < r.residuals.size(); ++k) {
    residual_ids.push_back(r.residuals[k].id);
    residuals(static_cast<Eigen::Index>(k), 0) = r.residuals[k].rotation_deg;
    residuals(static_cast<Eigen::Index>(k), 1) = r.residuals[k].translation_m;
  }
  for (const RejectedSample& s : r.rejected) rejected.emplace_back(s.id, s.reason);
}

const char* InputName(MethodInput input) {
  switch (input) {
    case MethodInput::kTargetPoses: return "target poses";
    case MethodInput::kFixedPoints: return "fixed points";
    case MethodInput::kCorners: return "corner pixels";
  }
  return "unknown";
}

py::array_t<double> MatrixArray(const Eigen::MatrixXd& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto v = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) v(r, c) = m(r, c);
  return a;
}

py::array_t<double> PoseArray(const Pose& pose) { return MatrixArray(pose.matrix()); }

namespace {

const std::vector<PoseSample>& PoseSamples(const evaluation::DatasetInputs& in) {
  static const std::vector<PoseSample> none;
  return in.poses ? in.poses->samples : none;
}

py::array_t<double> StackPoses(const std::vector<Pose>& poses) {
  py::array_t<double> a({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto v = a.mutable_unchecked<3>();
  for (std::size_t k = 0; k < poses.size(); ++k)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) v(static_cast<py::ssize_t>(k), r, c) = poses[k].matrix()(r, c);
  return a;
}

// The n x 4 x 4 array `a` as poses; InputError naming `name` and the sample otherwise.
std::vector<Pose> PosesOf(const py::array_t<double>& a, const std::string& name) {
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw InputError(name + ": expected an n x 4 x 4 array of homogeneous transforms, got " +
                     std::to_string(a.ndim()) + " dimension(s)");
  const auto v = a.unchecked<3>();
  std::vector<Pose> poses;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = v(k, r, c);
    const std::string where = name + "[" + std::to_string(k) + "]";
    if (!m.allFinite()) throw InputError(where + ": has a non-finite entry");
    if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0)
      throw InputError(where + ": the last row must be 0 0 0 1");
    Pose p = Pose::Identity();
    p.matrix() = m;
    poses.push_back(p);
  }
  return poses;
}

}  // namespace

std::vector<std::string> PoseSampleIds(const evaluation::DatasetInputs& in) {
  std::vector<std::string> ids;
  for (const PoseSample& s : PoseSamples(in)) ids.push_back(s.id);
  return ids;
}

py::array_t<double> RobotPoseArray(const evaluation::DatasetInputs& in) {
  std::vector<Pose> poses;
  for (const PoseSample& s : PoseSamples(in)) poses.push_back(s.base_from_flange);
  return StackPoses(poses);
}

py::array_t<double> TargetPoseArray(const evaluation::DatasetInputs& in) {
  std::vector<Pose> poses;
  for (const PoseSample& s : PoseSamples(in)) poses.push_back(s.cam_from_target);
  return StackPoses(poses);
}

std::vector<std::pair<std::string, std::string>> DroppedSamples(const evaluation::DatasetInputs& in) {
  std::vector<std::pair<std::string, std::string>> out;
  if (in.poses)
    for (const RejectedSample& s : in.poses->dropped) out.emplace_back(s.id, s.reason);
  return out;
}

evaluation::DatasetInputs PoseInputs(const py::array_t<double>& robot_poses, const py::array_t<double>& target_poses,
                                     const std::optional<std::vector<std::string>>& ids) {
  const std::vector<Pose> robot = PosesOf(robot_poses, "robot_poses");
  const std::vector<Pose> target = PosesOf(target_poses, "target_poses");
  if (robot.size() != target.size())
    throw InputError("robot_poses has " + std::to_string(robot.size()) + " poses and target_poses " +
                     std::to_string(target.size()) + ": one of each per sample");
  if (ids && ids->size() != robot.size())
    throw InputError("ids has " + std::to_string(ids->size()) + " entries for " + std::to_string(robot.size()) +
                     " samples");
  evaluation::DatasetInputs in;
  in.poses = evaluation::Observations{};
  in.poses->target_source = "arrays";
  for (std::size_t k = 0; k < robot.size(); ++k)
    in.poses->samples.push_back({ids ? (*ids)[k] : std::to_string(k + 1), robot[k], target[k]});
  in.no_points = "calibrate() on arrays takes target poses";
  in.no_corners = "calibrate() on arrays takes target poses";
  return in;
}

}  // namespace handeye::python
