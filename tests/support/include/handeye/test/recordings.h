// Load options of the real recordings in ../shared/datasets whose files do not say everything
// (PROVENANCE.md of each): one place for the tests that read them.
#pragma once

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

}  // namespace handeye::test
