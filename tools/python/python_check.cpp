#include "python_check.h"

#include <sstream>

namespace handeye::python {
namespace {

constexpr const char* kRobotSource = "the robot_poses array";

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// What to do to the arrays so that the best reading becomes the declared one (the dataset form
// writes dataset.yaml lines instead).
std::string ArrayFix(const evaluation::ConventionCheckResult& r, bool with_target_poses, Setup setup) {
  const evaluation::CandidateScore& best = *r.best();
  std::ostringstream os;
  if (best.shift != 0)
    os << "the robot pose of each sample fits the target pose of the sample " << std::abs(best.shift) << " "
       << (best.shift > 0 ? "after" : "before")
       << " it: the arrays are paired by position, so an entry is missing or extra in one of them; pair them again\n";
  const PoseReading& b = best.robot;
  const bool transposed = b.matrix_order == MatrixOrder::kColumnMajor;
  const bool scaled = b.translation_scale_to_m != 1.0;
  if (!transposed && !scaled && !b.inverted) return os.str();
  os << "the robot poses read as " << b.Describe() << "; as base_from_flange in metres they are:\n";
  const char* transpose = transposed ? ".transpose(0, 2, 1)" : "";
  if (scaled) {
    os << "  robot_poses = robot_poses" << transpose << ".copy()\n";
    os << "  robot_poses[:, :3, 3] *= " << Num(b.translation_scale_to_m) << "\n";
  } else if (transposed) {
    os << "  robot_poses = robot_poses" << transpose << "\n";
  }
  if (b.inverted) {
    os << "  robot_poses = np.linalg.inv(robot_poses)\n";
    if (with_target_poses && !transposed && !scaled)
      os << "or, if the robot poses are right and the target poses are inverted:\n  target_poses = np.linalg.inv(target_poses)\n";
    os << "or, if the camera is fixed and the robot carries the target: setup=\""
       << (setup == Setup::kEyeInHand ? "eye-to-hand" : "eye-in-hand") << "\" (inverted robot poses are the other setup's data)\n";
  }
  return os.str();
}

bool Inconsistent(const ArrayCheck& c) {
  return c.outcome.ran && c.outcome.result.verdict == evaluation::CheckVerdict::kInconsistent;
}

}  // namespace

ArrayCheck CheckArrays(const evaluation::DatasetInputs& in, Setup setup) {
  ArrayCheck c;
  io::Dataset& ds = c.dataset;
  ds.dir = "arrays";
  ds.layout = "arrays";
  ds.setup = setup;
  ds.robot_reading.format = RotationFormat::kMatrix;  // 4x4 row-major, metres, base_from_flange
  ds.robot_reading_source = kRobotSource;
  std::vector<std::pair<std::string, Pose>> robot;
  if (in.poses) {
    for (const PoseSample& s : in.poses->samples) robot.emplace_back(s.id, s.base_from_flange);
  } else if (in.points) {
    for (const FixedPointSample& s : in.points->samples) robot.emplace_back(s.id, s.base_from_flange);
  }
  for (std::size_t k = 0; k < robot.size(); ++k) {
    io::DatasetSample s;
    s.id = robot[k].first;
    s.base_from_flange = robot[k].second;
    s.pose_source = "robot_poses[" + std::to_string(k) + "]";
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) s.robot_values.push_back(robot[k].second.matrix()(i, j));
    if (in.poses) s.cam_from_target = in.poses->samples[k].cam_from_target;
    ds.samples.push_back(std::move(s));
  }
  c.with_target_poses = in.poses.has_value();
  c.outcome = cli::RunConventionCheck(ds, in);
  return c;
}

nlohmann::json ArrayCheckJson(const ArrayCheck& c) {
  nlohmann::json j = cli::ConventionCheckJson(c.outcome, c.dataset);
  if (Inconsistent(c)) j["fix"] = ArrayFix(c.outcome.result, c.with_target_poses, c.dataset.setup);
  return j;
}

void StopIfInconsistent(const ArrayCheck& c) {
  if (!Inconsistent(c)) return;
  // The command's table, with the fix for arrays in place of the dataset.yaml lines at its end.
  std::string table = cli::FormatConventionCheck(c.outcome, c.dataset);
  const std::string dataset_fix = cli::ConventionCheckJson(c.outcome, c.dataset)["fix"].get<std::string>();
  if (table.size() >= dataset_fix.size() && table.compare(table.size() - dataset_fix.size(), dataset_fix.size(), dataset_fix) == 0)
    table.resize(table.size() - dataset_fix.size());
  table += ArrayCheckJson(c)["fix"].get<std::string>();
  throw InputError("the robot poses do not fit their declared reading, " + c.dataset.robot_reading.Describe() + " (" +
                   kRobotSource + "); calibrate stopped before solving (check=False skips the check):\n" + table);
}

}  // namespace handeye::python
