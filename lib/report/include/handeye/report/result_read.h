// Reading a result.json back (docs/FORMATS.md#result-json): `handeye evaluate` and any later
// comparison take the estimate from the file `handeye calibrate` wrote, never from a second
// parser. The reader trusts nothing: a matrix that is not finite, not rigid (last row 0 0 0 1) or
// whose rotation is not orthonormal is rejected, so a hand-edited or corrupted file cannot turn
// into a silent answer.
#pragma once

#include <optional>
#include <string>

#include "handeye/geometry/pose.h"
#include "handeye/geometry/setup.h"

namespace handeye::report {

struct ResultRecord {
  std::string method;   // "method" (default: the caller's fallback name)
  std::string setup;    // "setup" as written ("eye-in-hand" / "eye-to-hand"), may be empty
  std::string status;   // ToString(SolveStatus) as written
  std::string message;
  bool usable = false;
  // flange_from_cam (eye-in-hand) or base_from_cam (eye-to-hand); identity unless usable.
  Pose camera_mount = Pose::Identity();
  // base_from_target (eye-in-hand) or flange_from_target (eye-to-hand), when the file has it (every
  // usable result `handeye calibrate` writes does), checked as the camera mount.
  std::optional<Pose> target_mount;
  // "input" as written: "target poses", "corner pixels" or "fixed points" (whose target mount is
  // the position of the lowest point id, its rotation not estimated); may be empty.
  std::string input;
  std::string dataset;       // "dataset" as written, may be empty
  std::string tool_version;  // "tool_version" as written, may be empty
};

// Parses the text of a result.json. `file` names it in every error; `fallback_method` is used when
// the file has no "method". When the record is usable, the camera mount of `setup` must be present.
// io::IoError for malformed JSON, a field of the wrong type, a missing mount, or a mount matrix
// that is non-finite, not 4x4, not rigid or not a rotation (1e-6).
ResultRecord ParseResultJson(const std::string& text, const std::string& file, Setup setup,
                             const std::string& fallback_method = "");
// Reads `path` (io::ReadFileToString) and parses it.
ResultRecord ReadResultJson(const std::string& path, Setup setup,
                            const std::string& fallback_method = "");
// The same, in the setup the file says ("setup"; io::IoError when it is missing or unknown): for
// readers that have no dataset to take the setup from (`handeye export`).
ResultRecord ReadResultJsonInItsSetup(const std::string& path, const std::string& fallback_method = "");

}  // namespace handeye::report
