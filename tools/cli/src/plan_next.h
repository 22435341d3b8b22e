// The pose planner in the tools (evaluation/planner.h; docs/PLANNING.md): `handeye plan
// --next N --dataset DIR`, and the "is the data enough" report of `handeye calibrate` and `handeye
// check` (`--tolerance 0.1deg,0.5mm`).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "common.h"
#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/planner.h"
#include "handeye/io/dataset.h"

namespace handeye::cli {

struct Tolerance {
  double rotation_deg = 0.0;
  double translation_m = 0.0;
  std::string Text() const;  // "0.1 deg, 0.5 mm"
};
// "0.1deg,0.5mm" (either order; deg or rad, mm, cm or m; each part once). InputError naming
// --tolerance otherwise.
Tolerance ParseToleranceFlag(const std::string& text);

// A method's result with the planner's model of it.
struct PlanOnData {
  const MethodInfo* method = nullptr;
  HandEyeResult result;
  evaluation::PlanModel model;
  std::vector<evaluation::PlanStation> stations;
};

// The method the planner uses when none is named: reprojection when the dataset has corner pixels
// (images, intrinsics, board), else closed-loop when it has fixed points. nullptr with `why`.
const MethodInfo* DefaultPlanMethod(const evaluation::DatasetInputs& inputs, std::string* why);
// The planner's model of `result` (a method with an uncertainty: reprojection, yang2025, method-b,
// closed-loop) on `inputs`; empty with `why` when it has none.
std::optional<PlanOnData> ModelOfResult(const MethodInfo& method, const HandEyeResult& result,
                                        const evaluation::DatasetInputs& inputs, const SolverOptions& options,
                                        std::string* why);
// Every robot pose the recording holds: the poses the robot has shown it reaches.
std::vector<Pose> ReachablePoses(const io::Dataset& dataset);

// "is the data enough": the method's 1-sigma against the tolerance and, when not met, how many
// planned poses would meet it (PlanNextPoses with next 0). One line, and its JSON record.
struct ToleranceVerdict {
  std::string line;
  nlohmann::json json;
};
ToleranceVerdict JudgeTolerance(const PlanOnData& plan, const std::vector<Pose>& reachable, const Tolerance& tolerance,
                                const std::string& dataset_dir);
// `calibrate --tolerance`: JudgeTolerance for every usable result with a 1-sigma (results[i] of
// methods[i]), its line written to `table`; the JSON record of each (null where none).
std::vector<nlohmann::json> JudgeTolerances(const Tolerance& tolerance, const std::vector<const MethodInfo*>& methods,
                                            const std::vector<HandEyeResult>& results,
                                            const evaluation::DatasetInputs& inputs, const SolverOptions& options,
                                            const io::Dataset& dataset, std::ostream& table);

// `handeye plan --next N` / `--tolerance` (the mode of `handeye plan` that starts from a dataset).
struct NextPlanArgs {
  DatasetFlags data;
  int next = 0;
  std::string tolerance;
  std::string criterion;  // empty: d without --tolerance, a with it
  int candidates = evaluation::PlanOptions{}.candidates;
  std::string box;
  std::uint64_t seed = 1;
  bool calibrate_intrinsics = false;
  bool from_images = false;
  bool no_check = false;
  ReprojectionFlags reprojection;
  PointNoiseFlags noise;
  std::vector<CLI::Option*> options;  // the flags of this mode, to refuse them in the grid mode
  CLI::Option* next_option = nullptr;
  CLI::Option* tolerance_option = nullptr;
  void Register(CLI::App* sub);
  bool Selected() const;  // --next or --tolerance given
};
// `method`, `intrinsics`, `output` and `border_px` are the plan command's shared flags.
int RunNextPlan(const NextPlanArgs& args, const std::string& method, const std::string& intrinsics,
                const OutputFlags& output, double border_px, std::ostream& out);

}  // namespace handeye::cli
