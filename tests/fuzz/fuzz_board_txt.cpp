// Board facts: chessboard-data.txt (ViSP 2025 apps) and squaresize.txt (RWHE-Calib).
#include <cmath>

#include "fuzz_support.h"
#include "handeye/io/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handeye;
  const std::string path = fuzz::WriteInput(data, size, "board.txt");
  fuzz::Expect([&] {
    const io::BoardFacts b = io::ReadChessboardDataTxt(path);
    if (b.square_m && !(std::isfinite(*b.square_m) && *b.square_m > 0)) fuzz::Fail("square size");
    if (b.cols && *b.cols <= 0) fuzz::Fail("cols");
    if (b.rows && *b.rows <= 0) fuzz::Fail("rows");
  });
  fuzz::Expect([&] {
    const double s = io::ReadSquareSizeTxt(path);
    if (!(std::isfinite(s) && s > 0)) fuzz::Fail("square size");
  });
  return 0;
}
