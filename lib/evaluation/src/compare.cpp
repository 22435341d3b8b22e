#include "handeye/evaluation/compare.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>

#include "handeye/evaluation/image_observations.h"
#include "handeye/evaluation/target_geometry.h"

namespace handeye::evaluation {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

const char* InputName(const MethodInfo& m) {
  return m.input == MethodInput::kTargetPoses ? "target poses"
         : m.input == MethodInput::kCorners   ? "corner pixels"
                                              : "fixed points";
}

bool NeedsPosesBesidePoints(const MethodInfo& m) {
  return m.input == MethodInput::kFixedPoints && m.needs_target_poses;
}

}  // namespace

std::optional<std::vector<PoseSample>> PoseSamplesOf(const std::vector<FixedPointSample>& samples) {
  std::vector<PoseSample> poses;
  for (const FixedPointSample& s : samples) {
    if (!s.cam_from_target) return std::nullopt;
    poses.push_back({s.id, s.base_from_flange, *s.cam_from_target});
  }
  return poses;
}

DatasetInputs PrepareInputs(const io::Dataset& dataset, const ObservationOptions& options,
                            bool need_poses, bool need_points) {
  DatasetInputs in;
  const bool point_files = dataset.samples_with_points > 0;
  // The image path of `handeye detect` (Harris corners, symmetric boards resolved, depth read at
  // the corners): asked for with --harris, and always for depth images without point files, so
  // that their depth is never silently ignored.
  const bool depth_points = need_points && !point_files && dataset.samples_with_depth > 0;
  if (options.harris || depth_points) {
    ImageDetectionOptions o;
    o.detector = options.detector;
    o.harris = options.harris;
    o.camera = options.camera;
    o.calibrate_intrinsics = options.calibrate_intrinsics;
    const DatasetDetection det = DetectDataset(dataset, o);
    in.poses = ObservationsFromDetection(dataset, det);
    if (options.harris) in.poses->target_source = "images, Harris corners";
    if (need_points) {
      if (point_files) {
        in.points = FixedPointsFromFiles(dataset);
      } else if (det.has_depth) {
        in.points = FixedPointsFromDetection(dataset, det);
        const TargetGeometryReport g = CompareTargetGeometry(det);
        in.target_geometry = (g.Disagrees() ? "warning: " : "") + g.summary;
      } else {
        in.points = FixedPointsFromTargetPoses(*in.poses, dataset.Target());
      }
    }
  } else {
    const bool any_target = std::any_of(dataset.samples.begin(), dataset.samples.end(),
                                        [](const io::DatasetSample& s) { return s.cam_from_target || !s.image_path.empty(); });
    if (need_poses || (need_points && !point_files)) {
      if (!any_target) {
        in.no_poses = "the dataset has no target poses (no pose_cPo files, no images)";
      } else {
        try {
          in.poses = BuildObservations(dataset, options);
        } catch (const ObservationError& e) {
          if (!point_files) throw;
          in.no_poses = e.what();
        }
      }
    }
    if (need_points) {
      if (point_files) {
        in.points = FixedPointsFromFiles(dataset);
      } else if (in.poses) {
        try {
          in.points = FixedPointsFromTargetPoses(*in.poses, dataset.Target());
        } catch (const ObservationError& e) {
          in.no_points = e.what();
        }
      } else {
        in.no_points = "no points: " + in.no_poses;
      }
    }
  }
  if (in.poses) {
    try {
      in.corners = CornersFromImages(*in.poses, dataset.Target());
    } catch (const ObservationError& e) {
      in.no_corners = e.what();
    }
  }
  in.summary = dataset.layout + ", " + ToString(dataset.setup) + ": " +
               std::to_string(dataset.samples.size()) + " samples";
  if (in.poses) in.summary += ", " + std::to_string(in.poses->samples.size()) + " with a target pose (" + in.poses->target_source + ")";
  if (in.points) in.summary += ", " + std::to_string(in.points->samples.size()) + " with fixed points (" + in.points->point_source + ")";
  return in;
}

std::string WhyNotRun(const MethodInfo& m, const DatasetInputs& in, const SolverOptions& options) {
  const std::string min_text = std::to_string(options.min_samples);
  if (m.input == MethodInput::kTargetPoses) {
    if (!m.solve) return "the registry entry has no pose solver";
    if (!in.poses) return "needs target poses (cam_from_target): " + in.no_poses;
    if (static_cast<int>(in.poses->samples.size()) < options.min_samples)
      return "only " + std::to_string(in.poses->samples.size()) + " samples have a target pose; at least " + min_text + " are needed";
    return "";
  }
  if (m.input == MethodInput::kFixedPoints) {
    if (!m.solve_points) return "the registry entry has no point solver";
    if (!in.points) return "needs fixed-point observations: " + in.no_points;
    if (NeedsPosesBesidePoints(m) && !in.points->all_have_target_pose)
      return "needs target poses (cam_from_target) in every sample besides the points: " +
             (in.no_poses.empty() ? std::string("some samples have none") : in.no_poses);
    if (static_cast<int>(in.points->samples.size()) < options.min_samples)
      return "only " + std::to_string(in.points->samples.size()) + " samples have fixed points; at least " + min_text + " are needed";
    return "";
  }
  if (m.input == MethodInput::kCorners) {
    if (!m.solve_corners) return "the registry entry has no corner solver";
    if (!in.poses) return "needs target poses from chessboard images (corner pixels): " + in.no_poses;
    if (!in.corners)
      return in.no_corners.empty() ? std::string("needs the corner pixels of chessboard images") : in.no_corners;
    if (static_cast<int>(in.corners->data.samples.size()) < options.min_samples)
      return "only " + std::to_string(in.corners->data.samples.size()) + " samples have detected corners; at least " + min_text + " are needed";
    return "";
  }
  return "compare does not know how to feed this method's input kind";
}

HandEyeResult RunMethod(const MethodInfo& m, const DatasetInputs& in, const SolverOptions& options) {
  HandEyeResult r = m.input == MethodInput::kTargetPoses ? m.solve(in.poses->samples, options)
                     : m.input == MethodInput::kCorners ? m.solve_corners(in.corners->data, options)
                                                         : m.solve_points(in.points->samples, options);
  r.method = m.name;
  return r;
}

DatasetComparison CompareOnDataset(const io::Dataset& dataset,
                                   const std::vector<const MethodInfo*>& methods,
                                   SolverOptions solver_options, const CompareOptions& options,
                                   const ProgressCallback& progress) {
  solver_options.setup = dataset.setup;
  bool need_poses = false;
  for (const MethodInfo* m : methods) need_poses = need_poses || m->input != MethodInput::kFixedPoints;
  // Points are always built: they are where every method is scored (spread, cross-validation).
  const DatasetInputs in = PrepareInputs(dataset, options.observations, need_poses, true);
  if (options.before_solving) options.before_solving(dataset, in);
  DatasetComparison c;
  c.dataset_dir = dataset.dir;
  c.name = std::filesystem::path(dataset.dir).lexically_normal().filename().string();
  if (c.name.empty()) c.name = std::filesystem::path(dataset.dir).lexically_normal().parent_path().filename().string();
  c.layout = dataset.layout;
  c.setup = dataset.setup;
  c.samples = static_cast<int>(dataset.samples.size());
  c.inputs_summary = in.summary;
  c.notes = dataset.notes;
  // Image against depth (fixed points from depth): in the report before any method's result.
  if (!in.target_geometry.empty()) c.notes.push_back(in.target_geometry);
  c.truth = dataset.truth;

  // Seed 000 Table 2: true points and test samples (DIR/test when it exists).
  const bool point_files = dataset.samples_with_points > 0;
  const std::map<int, Eigen::Vector3d> true_points = TruePointsOf(dataset, point_files, &c.truth_points_source);
  std::vector<FixedPointSample> test;
  if (in.points) test = in.points->samples;
  c.test_source = "the calibration samples (no test/ folder)";
  const std::filesystem::path test_dir = std::filesystem::path(dataset.dir) / "test";
  if (!true_points.empty() && std::filesystem::is_directory(test_dir)) {
    io::LoadOptions load;
    load.setup = dataset.setup;
    load.target = dataset.Target();
    test = BuildFixedPointObservations(io::LoadDataset(test_dir.string(), load), options.observations).samples;
    c.test_source = test_dir.string();
  }

  const int total = static_cast<int>(methods.size());
  int done = 0;
  for (const MethodInfo* m : methods) {
    MethodRun run;
    run.method = m->name;
    run.input = InputName(*m);
    const auto skipped = options.skip.find(m->name);
    run.not_run_reason = skipped != options.skip.end() ? skipped->second : WhyNotRun(*m, in, solver_options);
    if (run.not_run_reason.empty()) {
      const auto t0 = std::chrono::steady_clock::now();
      run.result = RunMethod(*m, in, solver_options);
      run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      run.ran = true;
      run.dropped_before_solving = m->input == MethodInput::kTargetPoses ? in.poses->dropped
                                   : m->input == MethodInput::kCorners   ? in.corners->dropped
                                                                         : in.points->dropped;
      if (m->input == MethodInput::kCorners) run.reprojection_options = *solver_options.reprojection;
      const HandEyeResult& r = run.result;
      if (r.usable()) {
        if (dataset.truth) run.truth_error = CompareToTruth(r, *dataset.truth);
        if (in.points) {
          run.point_spread = FixedPointSpread(in.points->samples, r.camera_mount(), dataset.setup);
          if (!true_points.empty()) {
            const int id = true_points.count(options.reference_point_id) ? options.reference_point_id : true_points.begin()->first;
            run.point_accuracy = PointAccuracyOf(test, true_points, id, r.camera_mount(), dataset.setup);
          } else {
            const auto& pts = run.point_spread->points;
            auto ref = std::find_if(pts.begin(), pts.end(), [&](const PointSpread& p) { return p.point_id == options.reference_point_id; });
            if (ref == pts.end() && !pts.empty()) ref = pts.begin();
            if (ref != pts.end())
              run.point_fluctuation = PointAccuracyOf(in.points->samples, {{ref->point_id, ref->mean_m}}, ref->point_id,
                                                      r.camera_mount(), dataset.setup);
          }
          if (options.run_crossval) {
            PointSolver solve;
            if (m->input == MethodInput::kFixedPoints) {
              solve = m->solve_points;
            } else if (m->input == MethodInput::kCorners) {
              // The corner images of the training samples, by id.
              const CornerDataset& all = in.corners->data;
              solve = [m, &all](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
                std::set<std::string> ids;
                for (const FixedPointSample& s : train) ids.insert(s.id);
                CornerDataset d{all.camera, all.points_in_target, {}};
                for (const CornerSample& s : all.samples)
                  if (ids.count(s.id)) d.samples.push_back(s);
                return m->solve_corners(d, o);
              };
            } else if (PoseSamplesOf(in.points->samples)) {
              solve = [m](const std::vector<FixedPointSample>& train, const SolverOptions& o) {
                return m->solve(*PoseSamplesOf(train), o);
              };
            }
            if (solve) {
              run.crossval = CrossValidate(in.points->samples, solve, solver_options, options.crossval);
            } else {
              CrossValidationResult cv;
              cv.message = "the fixed points carry no target pose, so this target-pose method cannot be re-run on folds";
              run.crossval = cv;
            }
          }
        }
      }
    }
    c.runs.push_back(std::move(run));
    if (progress) progress({++done, total, c.name + ": " + m->name});
  }
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    if (!c.runs[i].ran || !c.runs[i].result.usable()) continue;
    for (std::size_t j = i + 1; j < c.runs.size(); ++j) {
      if (!c.runs[j].ran || !c.runs[j].result.usable()) continue;
      const Pose& a = c.runs[i].result.camera_mount();
      const Pose& b = c.runs[j].result.camera_mount();
      c.agreement.push_back({c.runs[i].method, c.runs[j].method, RotationDistanceRad(a, b) * kDegPerRad,
                             TranslationDistanceM(a, b)});
    }
  }
  return c;
}

}  // namespace handeye::evaluation
