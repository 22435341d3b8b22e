// The input of the corner-pixel method (reprojection) from numpy arrays: the pixels of the target's
// points in every image (pixels=, pixel_ids=), the intrinsics they refer to (camera=) and the
// target model (target=), and back from a loaded dataset (Dataset.corner_pixels). The solver's own
// input check (reprojection.cpp CheckCorners) judges the values: a non-finite pixel, a point id
// outside the model or given twice, a count that does not match the model.
#include <cmath>
#include <set>

#include <pybind11/stl.h>

#include "python_arrays.h"

namespace py = pybind11;

namespace handeye::python {
namespace {

const char* const kCameraKeys = "fx, fy, cx, cy, width, height, distortion";

double Number(const py::dict& camera, const char* key) {
  try {
    return camera[key].cast<double>();
  } catch (const py::cast_error&) {
    throw InputError(std::string("camera['") + key + "']: expected a number");
  }
}

std::vector<int> PixelIds(const py::array_t<double>& ids, py::ssize_t k, std::size_t index, const std::string& of) {
  const std::string where = "pixel_ids[" + std::to_string(index) + "]";
  if (ids.ndim() != 1 || ids.shape(0) != k)
    throw InputError(where + of + ": expected " + std::to_string(k) + " ids (one per row of pixels[" +
                     std::to_string(index) + "]), got shape " + ShapeText(ids));
  std::vector<int> out;
  for (py::ssize_t r = 0; r < k; ++r) {
    const double id = ids.at(r);
    if (!(id >= 0 && id <= 1e9 && std::floor(id) == id))
      throw InputError(where + "[" + std::to_string(r) + "]" + of + ": point id " + py::str(py::float_(id)).cast<std::string>() +
                       " is not a non-negative integer");
    out.push_back(static_cast<int>(id));
  }
  return out;
}

}  // namespace

CameraIntrinsics CameraOf(const py::dict& camera) {
  static const std::set<std::string> known = {"fx", "fy", "cx", "cy", "width", "height", "distortion"};
  for (const auto& item : camera) {
    const std::string key = py::str(item.first);
    if (!known.count(key)) throw InputError("camera: unknown key '" + key + "' (" + kCameraKeys + ")");
  }
  CameraIntrinsics c;
  for (const char* key : {"fx", "fy", "cx", "cy"})
    if (!camera.contains(key)) throw InputError(std::string("camera: missing '") + key + "' (" + kCameraKeys + ")");
  c.fx_px = Number(camera, "fx");
  c.fy_px = Number(camera, "fy");
  c.cx_px = Number(camera, "cx");
  c.cy_px = Number(camera, "cy");
  if (camera.contains("width")) c.width_px = static_cast<int>(Number(camera, "width"));
  if (camera.contains("height")) c.height_px = static_cast<int>(Number(camera, "height"));
  if (camera.contains("distortion")) {
    std::vector<double> d;
    try {
      d = camera["distortion"].cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      throw InputError("camera['distortion']: expected up to 5 numbers k1 k2 p1 p2 k3 (OpenCV order)");
    }
    if (d.size() > c.distortion.size())
      throw InputError("camera['distortion']: expected up to 5 numbers k1 k2 p1 p2 k3 (OpenCV order), got " +
                       std::to_string(d.size()));
    for (std::size_t k = 0; k < d.size(); ++k) c.distortion[k] = d[k];
  }
  return c;
}

py::dict CameraDict(const CameraIntrinsics& c) {
  py::dict d;
  d["fx"] = c.fx_px;
  d["fy"] = c.fy_px;
  d["cx"] = c.cx_px;
  d["cy"] = c.cy_px;
  d["width"] = c.width_px;
  d["height"] = c.height_px;
  d["distortion"] = std::vector<double>(c.distortion.begin(), c.distortion.end());
  return d;
}

evaluation::CornerObservations CornerArrays(const ArrayInput& a, const std::vector<PoseSample>& samples,
                                            const TargetSpec& target) {
  const std::vector<py::array_t<double>>& pixels = *a.pixels;
  if (pixels.size() != samples.size())
    throw InputError("pixels has " + std::to_string(pixels.size()) + " entries for " + std::to_string(samples.size()) +
                     " robot poses: one k x 2 array per sample");
  if (a.pixel_ids && a.pixel_ids->size() != samples.size())
    throw InputError("pixel_ids has " + std::to_string(a.pixel_ids->size()) + " entries for " +
                     std::to_string(samples.size()) + " samples: one array of ids per sample");
  evaluation::CornerObservations out;
  out.data.camera = CameraOf(*a.camera);
  out.data.points_in_target = target.PointsInTarget();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const PoseSample& s = samples[k];
    const std::string of = " (sample " + s.id + ")";
    const py::array_t<double>& p = pixels[k];
    if (p.ndim() != 2 || p.shape(1) != 2)
      throw InputError("pixels[" + std::to_string(k) + "]" + of + ": expected a k x 2 array (u v, pixels), got shape " +
                       ShapeText(p));
    CornerSample c{s.id, s.base_from_flange, s.cam_from_target, {}, {}};
    const auto v = p.unchecked<2>();
    for (py::ssize_t r = 0; r < p.shape(0); ++r) c.corners_px.emplace_back(v(r, 0), v(r, 1));
    if (a.pixel_ids) c.point_ids = PixelIds((*a.pixel_ids)[k], p.shape(0), k, of);
    out.data.samples.push_back(std::move(c));
  }
  return out;
}

py::object CornerPixelArrays(const evaluation::DatasetInputs& in, const std::optional<TargetSpec>& target) {
  if (!in.corners || !target) return py::none();
  const CornerDataset& data = in.corners->data;
  std::vector<std::string> ids;
  std::vector<Pose> robot, cam_from_target;
  py::list pixels, pixel_ids;
  bool any_ids = false;
  for (const CornerSample& s : data.samples) any_ids = any_ids || !s.point_ids.empty();
  for (const CornerSample& s : data.samples) {
    ids.push_back(s.id);
    robot.push_back(s.base_from_flange);
    cam_from_target.push_back(s.cam_from_target);
    py::array_t<double> p({static_cast<py::ssize_t>(s.corners_px.size()), py::ssize_t{2}});
    py::array_t<long> pid(static_cast<py::ssize_t>(s.corners_px.size()));
    auto pv = p.mutable_unchecked<2>();
    auto iv = pid.mutable_unchecked<1>();
    for (std::size_t k = 0; k < s.corners_px.size(); ++k) {
      const auto r = static_cast<py::ssize_t>(k);
      pv(r, 0) = s.corners_px[k].x();
      pv(r, 1) = s.corners_px[k].y();
      iv(r) = static_cast<long>(s.ModelIndex(k));
    }
    pixels.append(p);
    pixel_ids.append(pid);
  }
  py::dict d;
  d["ids"] = ids;
  d["robot_poses"] = StackPoses(robot);
  d["target_poses"] = StackPoses(cam_from_target);
  d["pixels"] = pixels;
  // Without ids every image shows every point in model order (a chessboard, a circle grid).
  if (any_ids) d["pixel_ids"] = pixel_ids;
  d["camera"] = CameraDict(data.camera);
  d["target"] = target->ToText();
  return std::move(d);
}

}  // namespace handeye::python
