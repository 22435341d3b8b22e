// The fixed points of one sample from numpy arrays (points=, point_ids=): the checks the command
// makes on a points_<i>.txt file (io/points.h: finite numbers, non-negative integer ids, no id twice,
// at least one point, a plausible distance from the camera), naming the array, its index and the
// sample instead of the file and the line.
#include <cmath>
#include <map>
#include <sstream>

#include "handeye/io/points.h"
#include "python_arrays.h"

namespace py = pybind11;

namespace handeye::python {
namespace {

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string Index(const std::string& name, std::size_t sample) { return name + "[" + std::to_string(sample) + "]"; }

// The plausibility check of io::CheckPointDistances: a point 20 m away or a whole sample within
// 5 mm of the optical centre is a unit mix-up.
void CheckDistances(const std::vector<PointObservation>& points, const std::string& where) {
  double farthest = 0.0;
  for (std::size_t r = 0; r < points.size(); ++r) {
    const double d = points[r].p_in_cam.norm();
    farthest = std::max(farthest, d);
    if (d > io::kMaxPointDistanceM)
      throw InputError(where + ": row " + std::to_string(r) + ": point " + std::to_string(points[r].point_id) + " is " +
                       Fmt(d) + " m from the camera, more than any depth sensor measures (" +
                       Fmt(io::kMaxPointDistanceM) + " m): the points are read as m; if they are in mm, divide them by 1000");
  }
  if (farthest < io::kMinSampleDistanceM)
    throw InputError(where + ": every point is within " + Fmt(farthest * 1000.0) +
                     " mm of the camera centre, which no depth sensor measures: the points are read as m");
}

}  // namespace

std::vector<PointObservation> SamplePoints(const py::array_t<double>& points, const py::array_t<double>* point_ids,
                                           std::size_t index, const std::string& sample_id) {
  const std::string of = " (sample " + sample_id + ")";
  const std::string where = Index("points", index) + of;
  if (points.ndim() != 2 || points.shape(1) != 3)
    throw InputError(where + ": expected a k x 3 array (x y z in the camera frame, metres), got shape " + ShapeText(points));
  const py::ssize_t k = points.shape(0);
  if (k == 0) throw InputError(where + ": no points: a sample needs at least one row x y z");
  if (point_ids && (point_ids->ndim() != 1 || point_ids->shape(0) != k))
    throw InputError(Index("point_ids", index) + of + ": expected " + std::to_string(k) + " ids (one per row of " +
                     Index("points", index) + "), got shape " + ShapeText(*point_ids));
  const auto v = points.unchecked<2>();
  std::vector<PointObservation> out;
  std::map<int, py::ssize_t> seen;  // point id -> row
  for (py::ssize_t r = 0; r < k; ++r) {
    PointObservation p;
    for (int c = 0; c < 3; ++c) {
      const double x = v(r, c);
      if (!std::isfinite(x))
        throw InputError(where + ": entry [" + std::to_string(r) + ", " + std::to_string(c) + "] is " +
                         (std::isnan(x) ? "NaN" : "infinite"));
      p.p_in_cam[c] = x;
    }
    p.point_id = static_cast<int>(r);
    if (point_ids) {
      const double id = point_ids->at(r);
      if (!(id >= 0 && id <= 1e9 && std::floor(id) == id)) {
        std::ostringstream text;
        text << id;
        throw InputError(Index("point_ids", index) + "[" + std::to_string(r) + "]" + of + ": point id " + text.str() +
                         " is not a non-negative integer");
      }
      p.point_id = static_cast<int>(id);
    }
    const auto [it, inserted] = seen.emplace(p.point_id, r);
    if (!inserted)
      throw InputError(Index("point_ids", index) + "[" + std::to_string(r) + "]" + of + ": point id " +
                       std::to_string(p.point_id) + " already given in row " + std::to_string(it->second));
    out.push_back(p);
  }
  CheckDistances(out, where);
  return out;
}

}  // namespace handeye::python
