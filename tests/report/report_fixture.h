// A small comparison report for the report tests: the bundled eye-in-hand dataset with three
// methods (one screening method for Fig. 6), one method marked as not runnable, a 3-trial Monte
// Carlo at two noise levels, a repeatability table and touch-point errors.
#pragma once

#include "handeye/report/compare_report.h"

namespace handeye::test {

// Built once per process (the runs take about a second).
const report::CompareReport& SmallReport();

}  // namespace handeye::test
