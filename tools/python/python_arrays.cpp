#include "python_arrays.h"

#include <cmath>

#include <pybind11/stl.h>

#include "handeye/evaluation/observations.h"
#include "handeye/geometry/target_spec.h"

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

py::array_t<double> StackPoses(const std::vector<Pose>& poses) {
  py::array_t<double> a({static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto v = a.mutable_unchecked<3>();
  for (std::size_t k = 0; k < poses.size(); ++k)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) v(static_cast<py::ssize_t>(k), r, c) = poses[k].matrix()(r, c);
  return a;
}

namespace {

const std::vector<PoseSample>& PoseSamples(const evaluation::DatasetInputs& in) {
  static const std::vector<PoseSample> none;
  return in.poses ? in.poses->samples : none;
}


// The n x 4 x 4 array `a` as poses; InputError naming `name`, the index and the sample otherwise.
std::vector<Pose> PosesOf(const py::array_t<double>& a, const std::string& name,
                          const std::optional<std::vector<std::string>>& ids, bool last_row = true) {
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw InputError(name + ": expected an n x 4 x 4 array of homogeneous transforms, got shape " + ShapeText(a));
  const auto v = a.unchecked<3>();
  std::vector<Pose> poses;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    const auto index = static_cast<std::size_t>(k);
    const std::string where = name + "[" + std::to_string(k) + "] (sample " +
                              (ids && index < ids->size() ? (*ids)[index] : std::to_string(k + 1)) + ")";
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        m(r, c) = v(k, r, c);
        if (!std::isfinite(m(r, c)))
          throw InputError(where + ": entry [" + std::to_string(r) + ", " + std::to_string(c) + "] is " +
                           (std::isnan(m(r, c)) ? "NaN" : "infinite"));
      }
    if (last_row && (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0))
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

py::object FixedPointArrays(const evaluation::DatasetInputs& in, std::optional<double> focal_px) {
  if (!in.points) return py::none();
  const std::vector<FixedPointSample>& samples = in.points->samples;
  std::vector<std::string> ids;
  std::vector<Pose> robot, target;
  py::list points, point_ids;
  for (const FixedPointSample& s : samples) {
    ids.push_back(s.id);
    robot.push_back(s.base_from_flange);
    if (s.cam_from_target) target.push_back(*s.cam_from_target);
    py::array_t<double> p({static_cast<py::ssize_t>(s.points.size()), py::ssize_t{3}});
    py::array_t<long> pid(static_cast<py::ssize_t>(s.points.size()));
    auto pv = p.mutable_unchecked<2>();
    auto iv = pid.mutable_unchecked<1>();
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const auto r = static_cast<py::ssize_t>(k);
      for (int c = 0; c < 3; ++c) pv(r, c) = s.points[k].p_in_cam[c];
      iv(r) = s.points[k].point_id;
    }
    points.append(p);
    point_ids.append(pid);
  }
  py::dict d;
  d["ids"] = ids;
  d["robot_poses"] = StackPoses(robot);
  d["points"] = points;
  d["point_ids"] = point_ids;
  if (!samples.empty() && target.size() == samples.size()) d["target_poses"] = StackPoses(target);
  if (focal_px) d["focal_px"] = *focal_px;
  return std::move(d);
}

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

namespace {

// The fixed points of every sample (points=, point_ids=), paired with the robot poses by position.
evaluation::FixedPointObservations PointArrays(const ArrayInput& a, const std::vector<PoseSample>& samples,
                                               bool with_target_poses) {
  const std::vector<py::array_t<double>>& points = *a.points;
  if (points.size() != samples.size())
    throw InputError("points has " + std::to_string(points.size()) + " entries for " + std::to_string(samples.size()) +
                     " robot poses: one k x 3 array per sample");
  if (a.point_ids && a.point_ids->size() != samples.size())
    throw InputError("point_ids has " + std::to_string(a.point_ids->size()) + " entries for " +
                     std::to_string(samples.size()) + " samples: one array of ids per sample");
  evaluation::FixedPointObservations fp;
  fp.point_source = "arrays";
  fp.all_have_target_pose = with_target_poses && !samples.empty();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    FixedPointSample s;
    s.id = samples[k].id;
    s.base_from_flange = samples[k].base_from_flange;
    if (with_target_poses) s.cam_from_target = samples[k].cam_from_target;
    s.points = SamplePoints(points[k], a.point_ids ? &(*a.point_ids)[k] : nullptr, k, s.id);
    fp.samples.push_back(std::move(s));
  }
  return fp;
}

}  // namespace

evaluation::DatasetInputs ArrayInputs(const ArrayInput& a, bool robot_as_values) {
  const std::vector<Pose> robot = PosesOf(a.robot_poses, "robot_poses", a.ids, !robot_as_values);
  std::vector<Pose> target;
  if (a.target_poses) {
    target = PosesOf(*a.target_poses, "target_poses", a.ids);
    if (robot.size() != target.size())
      throw InputError("robot_poses has " + std::to_string(robot.size()) + " poses and target_poses " +
                       std::to_string(target.size()) + ": one of each per sample");
  }
  if (a.ids && a.ids->size() != robot.size())
    throw InputError("ids has " + std::to_string(a.ids->size()) + " entries for " + std::to_string(robot.size()) +
                     " samples");
  if (a.point_ids && !a.points) throw InputError("point_ids without points: the ids of which points?");
  std::optional<TargetSpec> spec;
  if (a.target) {
    spec.emplace();
    std::string why;
    if (!ParseTargetSpec(*a.target, &*spec, &why)) throw InputError("target: " + why);
  }
  // Robot and target poses per sample (the target pose the identity where there is none: it is
  // then not part of any input).
  std::vector<PoseSample> samples;
  for (std::size_t k = 0; k < robot.size(); ++k)
    samples.push_back({a.ids ? (*a.ids)[k] : std::to_string(k + 1), robot[k], a.target_poses ? target[k] : Pose::Identity()});
  evaluation::DatasetInputs in;
  if (a.target_poses) {
    in.poses = evaluation::Observations{};
    in.poses->target_source = "arrays";
    in.poses->samples = samples;
  } else {
    in.no_poses = "no target poses given (target_poses=)";
  }
  if (a.points) {
    in.points = PointArrays(a, samples, a.target_poses.has_value());
  } else if (in.poses && spec) {
    // As the command on a dataset without point files: the target's points from the target poses.
    in.points = evaluation::FixedPointsFromTargetPoses(*in.poses, spec);
  } else {
    in.no_points = in.poses ? "no points given (points=, or target= to take the target's points from the target poses)"
                            : "no points given (points=)";
  }
  if (a.pixel_ids && !a.pixels) throw InputError("pixel_ids without pixels: the ids of which pixels?");
  if (a.pixels) {
    if (!a.target_poses)
      throw InputError("pixels need target_poses: the pose of the target in each image (e.g. from PnP), where the "
                       "reprojection method starts");
    if (!spec) throw InputError("pixels need target= (the target model whose points the pixels show)");
    if (!a.camera) throw InputError("pixels need camera= (the intrinsics the pixels refer to: fx, fy, cx, cy, distortion)");
    in.corners = CornerArrays(a, samples, *spec);
  } else {
    in.no_corners = "no corner pixels given (pixels=, with camera= and target=)";
  }
  return in;
}

}  // namespace handeye::python
