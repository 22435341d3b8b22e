// The Python module `handeye` (pybind11; docs/PYTHON.md): load a dataset, list the methods, run a
// method or the convention check on a loaded dataset or on numpy arrays (python_arrays.h,
// python_check.h), and get the result with numpy transforms. The calls are the ones `handeye
// calibrate` and `handeye check` make (lib/evaluation compare.h: PrepareInputs, WhyNotRun,
// RunMethod; tools/cli/src/check.h), so a dataset calibrated here gives the numbers of the
// command's result.json. Bad input raises handeye.Error (a ValueError) with the message the command
// prints after "handeye calibrate: ", its flags spelled as the arguments here.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/observations.h"
#include "handeye/io/dataset.h"
#include "handeye/io/error.h"
#include "handeye/solvers/registry.h"
#include "check.h"  // tools/cli/src: the convention check as the command runs it
#include "common.h"
#include "python_arrays.h"
#include "python_check.h"

namespace py = pybind11;

namespace handeye::python {
namespace {

// A dataset as `handeye calibrate` reads it, with the inputs of every method.
struct PyDataset {
  io::Dataset dataset;
  evaluation::DatasetInputs inputs;
};

// A parser of the command's flags, its message with the flag spelled as the argument here.
template <class Parse>
auto AsArgument(const std::string& flag, const std::string& argument, Parse parse) {
  try {
    return parse();
  } catch (const cli::InputError& e) {
    std::string message = e.what();
    for (std::size_t at = message.find(flag); at != std::string::npos; at = message.find(flag, at + argument.size()))
      message.replace(at, flag.size(), argument);
    throw InputError(message);
  }
}

// The command's message (tools/cli/src/common.cpp SelectMethods) for one method: no "(or 'all')".
const MethodInfo& MethodByName(const std::string& name) {
  const MethodInfo* m = FindMethod(name);
  if (m == nullptr) {
    std::string known;
    for (const MethodInfo& k : Methods()) known += " " + k.name;
    throw InputError("unknown method '" + name + "'; known methods:" + known);
  }
  return *m;
}

Setup SetupByName(const std::string& name) {
  return AsArgument("--setup", "setup", [&] { return cli::ParseSetupFlag(name); });
}

// The solver options of `handeye calibrate` with its default flags: the focal length of the
// fixed-point noise model is the dataset's fx (focal_px here) when there is one, else the default.
SolverOptions CalibrateOptions(Setup setup, std::optional<double> focal_px) {
  SolverOptions o;
  o.setup = setup;
  if (focal_px) {
    if (!(std::isfinite(*focal_px) && *focal_px > 0.0)) throw InputError("focal_px must be positive");
    o.fixed_point->focal_px = *focal_px;
  }
  return o;
}

// The focal length `handeye calibrate` gives the fixed-point methods on this dataset.
std::optional<double> DatasetFocal(const PyDataset& d) {
  const std::optional<CameraIntrinsics>& camera =
      d.inputs.poses && d.inputs.poses->camera ? d.inputs.poses->camera : d.dataset.camera;
  if (camera && camera->fx_px > 0.0) return camera->fx_px;
  return std::nullopt;
}

// The convention check of `handeye check` on a loaded dataset.
cli::CheckOutcome ConventionCheck(const PyDataset& d) { return cli::RunConventionCheck(d.dataset, d.inputs); }

// As `handeye calibrate` before it solves: a declared robot pose reading the data contradict
// raises, with the command's message (its --no-check is check=False here).
void StopIfInconsistent(const PyDataset& d) {
  cli::StopIfInconsistent(ConventionCheck(d), d.dataset, "calibrate", "check=False");
}

py::object JsonToPython(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

PyResult Run(const MethodInfo& m, const evaluation::DatasetInputs& inputs, const SolverOptions& options) {
  const std::string why = evaluation::WhyNotRun(m, inputs, options);
  // As the command with this one method: "no method can run on this dataset: <why>".
  if (!why.empty()) throw InputError("no method can run on this dataset: " + why);
  const HandEyeResult r = evaluation::RunMethod(m, inputs, options);
  // As the command: a result that is not usable because the input is bad is an error.
  if (r.status == SolveStatus::kInvalidInput) throw InputError("no method produced a calibration: " + r.message);
  return PyResult(r);
}

PyDataset LoadDataset(const std::string& dir, const std::optional<std::string>& setup,
                      const std::optional<std::string>& board, const std::optional<double>& square_m,
                      bool from_images) {
  io::LoadOptions lo;
  if (setup) lo.setup = SetupByName(*setup);
  if (board) {
    int cols = 0, rows = 0;
    AsArgument("--board", "board", [&] { cli::ParseBoardFlag(*board, &cols, &rows); return 0; });
    lo.board_cols = cols;
    lo.board_rows = rows;
  }
  if (square_m) {
    if (!(std::isfinite(*square_m) && *square_m > 0.0)) throw InputError("square must be a positive length in metres");
    lo.square_m = *square_m;
  }
  PyDataset d{io::LoadDataset(dir, lo), {}};
  evaluation::ObservationOptions oo;
  oo.from_images = from_images;
  // As `handeye calibrate --method all`: target poses and fixed points, whichever the data give.
  try {
    d.inputs = evaluation::PrepareInputs(d.dataset, oo, true, true);
  } catch (const evaluation::ObservationError& e) {
    throw InputError(e.what());
  }
  return d;
}

py::dict MethodDict(const MethodInfo& m) {
  py::dict d;
  d["name"] = m.name;
  d["input"] = InputName(m.input);
  d["description"] = m.description;
  d["needs"] = m.needs;
  d["uncertainty"] = m.uncertainty;
  d["needs_plan"] = m.needs_plan;
  return d;
}

void DefineResult(py::module_& m) {
  py::class_<PyResult>(m, "Result", "A calibration result (the fields of result.json)")
      .def_readonly("method", &PyResult::method)
      .def_readonly("setup", &PyResult::setup)
      .def_readonly("status", &PyResult::status)
      .def_readonly("message", &PyResult::message)
      .def_readonly("usable", &PyResult::usable)
      .def_property_readonly("camera_mount", [](const PyResult& r) { return PoseArray(r.camera_mount); },
                             "flange_from_cam (eye-in-hand) or base_from_cam (eye-to-hand), 4x4, metres")
      .def_property_readonly("target_mount", [](const PyResult& r) { return PoseArray(r.target_mount); },
                             "base_from_target (eye-in-hand) or flange_from_target (eye-to-hand), 4x4, metres")
      .def_readonly("residual_ids", &PyResult::residual_ids)
      .def_property_readonly("residuals", [](const PyResult& r) { return MatrixArray(r.residuals); },
                             "per accepted sample: rotation [deg], translation [m] (n x 2)")
      .def_readonly("rejected", &PyResult::rejected, "(sample id, reason) of the samples not used")
      .def_readonly("warnings", &PyResult::warnings)
      .def_readonly("sigma_available", &PyResult::sigma_available)
      .def_readonly("sigma_message", &PyResult::sigma_message)
      .def_readonly("rotation_sigma_deg", &PyResult::rotation_sigma_deg)
      .def_readonly("translation_sigma_m", &PyResult::translation_sigma_m)
      .def_property_readonly("covariance", [](const PyResult& r) { return MatrixArray(r.covariance); },
                             "6x6 covariance of (rotation [rad], translation [m]) of the camera mount")
      .def("__repr__", [](const PyResult& r) {
        return "<handeye.Result " + r.method + " " + r.status + (r.usable ? "" : ": " + r.message) + ">";
      });
}

void DefineDataset(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset", "A recording as `handeye calibrate` reads it")
      .def_property_readonly("dir", [](const PyDataset& d) { return d.dataset.dir; })
      .def_property_readonly("layout", [](const PyDataset& d) { return d.dataset.layout; })
      .def_property_readonly("setup", [](const PyDataset& d) { return std::string(ToString(d.dataset.setup)); })
      .def_property_readonly("target", [](const PyDataset& d) -> std::optional<std::string> {
        const std::optional<TargetSpec> t = d.dataset.Target();
        if (!t) return std::nullopt;
        return t->ToText();
      }, "the target as calibrate()'s target= takes it ('chessboard:9x6:0.025'), None when unknown")
      .def_property_readonly("ids", [](const PyDataset& d) { return PoseSampleIds(d.inputs); },
                             "ids of the samples with a target pose, in order")
      .def_property_readonly("robot_poses", [](const PyDataset& d) { return RobotPoseArray(d.inputs); },
                             "base_from_flange of the samples with a target pose (n x 4 x 4)")
      .def_property_readonly("target_poses", [](const PyDataset& d) { return TargetPoseArray(d.inputs); },
                             "cam_from_target of those samples (n x 4 x 4)")
      .def_property_readonly("dropped", [](const PyDataset& d) { return DroppedSamples(d.inputs); },
                             "(sample id, reason) of the samples without a target pose")
      .def_property_readonly("fixed_points", [](const PyDataset& d) { return FixedPointArrays(d.inputs, DatasetFocal(d)); },
                             "the input of the point methods as calibrate()'s arguments (calibrate(**ds.fixed_points, "
                             "method=..., setup=ds.setup)), None when the dataset has no fixed points")
      .def_property_readonly("corner_pixels", [](const PyDataset& d) { return CornerPixelArrays(d.inputs, d.dataset.Target()); },
                             "the input of the reprojection method as calibrate()'s arguments "
                             "(calibrate(**ds.corner_pixels, method='reprojection', setup=ds.setup)), None without images")
      .def("__repr__", [](const PyDataset& d) { return "<handeye.Dataset " + d.dataset.dir + ">"; });
}

// calibrate() and check() on numpy arrays (ArrayInput).
void DefineArrayCalls(py::module_& m) {
  using Arrays = std::optional<std::vector<py::array_t<double>>>;
  m.def("calibrate", [](const py::array_t<double>& robot_poses, const std::optional<py::array_t<double>>& target_poses,
                        const Arrays& points, const Arrays& point_ids, const Arrays& pixels, const Arrays& pixel_ids,
                        const std::optional<py::dict>& camera, const std::optional<std::string>& target,
                        const std::string& method, const std::string& setup, const std::optional<std::vector<std::string>>& ids,
                        std::optional<double> focal_px, bool check) {
    const MethodInfo& info = MethodByName(method);
    const Setup s = SetupByName(setup);
    const evaluation::DatasetInputs in =
        ArrayInputs({robot_poses, target_poses, points, point_ids, target, ids, pixels, pixel_ids, camera});
    // As the command: the focal length of the fixed-point noise model is the camera's fx.
    if (!focal_px && in.corners && in.corners->data.camera.fx_px > 0.0) focal_px = in.corners->data.camera.fx_px;
    const SolverOptions options = CalibrateOptions(s, focal_px);
    if (check) StopIfInconsistent(CheckArrays(in, s));
    return Run(info, in, options);
  }, py::arg("robot_poses"), py::arg("target_poses") = py::none(), py::kw_only(), py::arg("points") = py::none(),
     py::arg("point_ids") = py::none(), py::arg("pixels") = py::none(), py::arg("pixel_ids") = py::none(),
     py::arg("camera") = py::none(), py::arg("target") = py::none(), py::arg("method") = "park",
     py::arg("setup") = "eye-in-hand", py::arg("ids") = py::none(), py::arg("focal_px") = py::none(),
     py::arg("check") = true,
     "Runs a method on arrays (metres): base_from_flange and cam_from_target (n x 4 x 4), the fixed points of every "
     "sample (one k x 3 array each, camera frame, ids in point_ids, default 0..k-1), the corner pixels of every image "
     "(one k x 2 array each, model point ids in pixel_ids, default every point in order) with camera= and target=; "
     "target='chessboard:9x6:0.025' also gives the point methods the target's points from the target poses. "
     "check=False: as --no-check");
  m.def("check", [](const py::array_t<double>& robot_poses, const std::optional<py::array_t<double>>& target_poses,
                    const Arrays& points, const Arrays& point_ids, const std::string& setup,
                    const std::optional<std::vector<std::string>>& ids) {
    const Setup s = SetupByName(setup);
    const evaluation::DatasetInputs in = ArrayInputs({robot_poses, target_poses, points, point_ids, std::nullopt, ids, std::nullopt, std::nullopt, std::nullopt}, true);
    return JsonToPython(ArrayCheckJson(CheckArrays(in, s)));
  }, py::arg("robot_poses"), py::arg("target_poses") = py::none(), py::kw_only(), py::arg("points") = py::none(),
     py::arg("point_ids") = py::none(), py::arg("setup") = "eye-in-hand", py::arg("ids") = py::none(),
     "The convention and pairing check of `handeye check` on arrays: the robot poses declared base_from_flange 4x4 "
     "row-major in metres, against the target poses (or the fixed points); the dict of the dataset form");
}

}  // namespace
}  // namespace handeye::python

PYBIND11_MODULE(handeye, m) {
  using namespace handeye;
  using namespace handeye::python;
  m.doc() = "Hand-eye calibration (docs/PYTHON.md)";
  m.attr("__version__") = HANDEYE_VERSION;
  static py::exception<InputError> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      error(e.what());
    } catch (const cli::InputError& e) {
      error(e.what());
    } catch (const io::IoError& e) {
      error(e.what());
    } catch (const std::invalid_argument& e) {
      error(e.what());
    }
  });
  DefineResult(m);
  DefineDataset(m);
  m.def("methods", [] {
    py::list out;
    for (const MethodInfo& info : Methods()) out.append(MethodDict(info));
    return out;
  }, "Every method: name, input, description, needs, uncertainty, needs_plan");
  m.def("load_dataset", &LoadDataset, py::arg("dir"), py::arg("setup") = py::none(), py::arg("board") = py::none(),
        py::arg("square_m") = py::none(), py::arg("from_images") = false,
        "Reads a dataset as `handeye calibrate --dataset DIR` does (board 'COLSxROWS', square in metres)");
  m.def("calibrate", [](const PyDataset& d, const std::string& method, bool check) {
    const MethodInfo& info = MethodByName(method);
    if (check) StopIfInconsistent(d);
    return Run(info, d.inputs, CalibrateOptions(d.dataset.setup, DatasetFocal(d)));
  }, py::arg("dataset"), py::arg("method"), py::arg("check") = true,
     "Calibrates a loaded dataset as `handeye calibrate --method METHOD` (check=False: as --no-check)");
  m.def("check", [](const PyDataset& d) {
    return JsonToPython(cli::ConventionCheckJson(ConventionCheck(d), d.dataset));
  }, py::arg("dataset"),
     "The convention and pairing check of `handeye check`: the record check.json holds (without predicted_sigma), as a dict");
  DefineArrayCalls(m);
}
