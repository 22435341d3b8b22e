// The convention check in the tools (evaluation/convention_check.h): `handeye check`, and the same
// check before `handeye calibrate` and `handeye compare` solve (docs/CLI.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "handeye/evaluation/compare.h"
#include "handeye/evaluation/convention_check.h"
#include "handeye/io/dataset.h"

namespace handeye::cli {

struct CheckOutcome {
  bool ran = false;
  std::string not_run;  // why the check could not run (no target poses, too few points)
  evaluation::ConventionCheckResult result;
};

// The check of `dataset` with the target poses (or points) of `inputs`.
CheckOutcome RunConventionCheck(const io::Dataset& dataset, const evaluation::DatasetInputs& inputs);

// The ranked table (`rows` candidates, plus the declared one when it ranks lower), the measured
// noise, what the data lacks and cannot tell, and the manifest lines of the fix when there is one.
std::string FormatConventionCheck(const CheckOutcome& check, const io::Dataset& dataset, int rows = 10);
// One line for the head of calibrate's output.
std::string ConventionCheckSummary(const CheckOutcome& check);
nlohmann::json ConventionCheckJson(const CheckOutcome& check, const io::Dataset& dataset);

// InputError (exit 2) with the table and the fix when the declared reading is clearly
// inconsistent and another reading is consistent; `override_flag` is named in the message.
void StopIfInconsistent(const CheckOutcome& check, const io::Dataset& dataset, const std::string& command,
                        const std::string& override_flag);

}  // namespace handeye::cli
