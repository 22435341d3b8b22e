// Load options of the real recordings in ../shared/datasets whose files do not say everything
// (PROVENANCE.md of each): one place for the tests that read them.
#pragma once

#include <vector>

#include "handeye/io/dataset.h"

namespace handeye::test {

// visp-panda-d435-2022: the ViSP tutorial's board is 9x6 inner corners of 26.2 mm, which its
// files do not record.
inline io::LoadOptions PandaD435_2022Load() {
  io::LoadOptions load;
  load.board_cols = 9;
  load.board_rows = 6;
  load.square_m = 0.0262;
  return load;
}

// The real recordings of ../shared/datasets, each with what its files do not say (PROVENANCE.md
// of each), as an overlay dataset.yaml adds it: the board, and the intrinsics file. The tests that
// run the command on every recording (cli/convention_check_real, cli/plan_real) read this table.
struct Recording {
  const char* name;
  const char* manifest;  // dataset.yaml of the overlay ("" when the files say everything)
  const char* camera;    // intrinsics file in the overlay, "" without
};

// rwhe-kuka1's intrinsics as its PROVENANCE.md gives them (calibrateCamera on its 27 images),
// written as intrinsics.yaml into its overlay.
inline const char* RwheKuka1Intrinsics() {
  return "image_width: 1928\nimage_height: 1208\ncamera_matrix: {rows: 3, cols: 3, data: [2057.7, 0, 959.6, 0, 2058.0, 610.3, 0, 0, 1]}\n"
         "distortion_coefficients: {rows: 5, cols: 1, data: [-0.1185, 0.1766, 0.00024, 0.00005, -0.0878]}\n";
}

inline std::vector<Recording> Recordings() {
  return {{"visp-panda-d435-2022", "target: {type: chessboard, inner_corners: [9, 6], square_size_m: 0.0262}\n", "camera.xml"},
          {"visp-franka-d435-2025", "", "franka_camera.xml"},
          {"rwhe-kuka1", "target: {type: chessboard, inner_corners: [28, 17]}\ncamera: intrinsics.yaml\n", "intrinsics.yaml"},
          {"jin3d-eyeinhand-d415", "", ""}};
}

}  // namespace handeye::test
