// The real recordings of ../shared/datasets that the studies in tools/bench/ run on, with the
// dataset options of the four-recordings report (tests/cli/compare_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "handeye/io/dataset.h"

namespace handeye::bench {

struct Recording {
  std::string name;
  io::LoadOptions load;
  bool calibrate_intrinsics = false;
};

// The three chessboard recordings (target poses from images), then Jin3D (point files) when
// `with_point_files`.
inline std::vector<Recording> RealRecordings(bool with_point_files) {
  Recording panda{"visp-panda-d435-2022", {}, false};
  panda.load.board_cols = 9;
  panda.load.board_rows = 6;
  panda.load.square_m = 0.0262;
  Recording franka{"visp-franka-d435-2025", {}, false};
  Recording rwhe{"rwhe-kuka1", {}, true};
  rwhe.load.board_cols = 28;
  rwhe.load.board_rows = 17;
  std::vector<Recording> out = {panda, franka, rwhe};
  if (with_point_files) out.push_back({"jin3d-eyeinhand-d415", {}, false});
  return out;
}

}  // namespace handeye::bench
