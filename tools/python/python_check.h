// The convention and pairing check of `handeye check` on numpy arrays (handeye_module.cpp): the
// robot poses are declared base_from_flange 4x4 row-major matrices in metres, and the check scores
// every other reading of their 16 values (column-major, mm, inverted) and every pairing shifted by
// up to two samples against the target poses (or, without them, the fixed points), exactly as it
// does for a dataset (tools/cli/src/check.h).
#pragma once

#include <nlohmann/json.hpp>

#include "check.h"  // tools/cli/src
#include "handeye/evaluation/compare.h"
#include "handeye/io/dataset.h"
#include "python_arrays.h"

namespace handeye::python {

struct ArrayCheck {
  io::Dataset dataset;  // the arrays as a dataset: samples with their robot values, the setup
  cli::CheckOutcome outcome;
  bool with_target_poses = false;
};

// The check of the arrays behind `inputs` (ArrayInputs).
ArrayCheck CheckArrays(const evaluation::DatasetInputs& inputs, Setup setup);

// The record of check.json (without predicted_sigma); the fix, when the check finds the arrays
// inconsistent, says what to do to the arrays instead of which dataset.yaml lines to write.
nlohmann::json ArrayCheckJson(const ArrayCheck& check);

// InputError with the command's message (its --no-check spelled check=False, the fix for arrays)
// when the arrays clearly contradict their declared reading.
void StopIfInconsistent(const ArrayCheck& check);

}  // namespace handeye::python
