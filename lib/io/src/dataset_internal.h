// Private to the dataset loader (dataset.cpp, dataset_target.cpp).
#pragma once

#include <set>
#include <string>

#include "handeye/io/dataset.h"

namespace handeye::io::internal {

// The chessboard facts of a folder, highest priority first: options, manifest,
// chessboard-data.txt, squaresize.txt (docs/FORMATS.md section 3): sets ds->board,
// ds->board_source and the notes about conflicts and missing facts.
void MergeBoardFacts(const std::string& dir, const std::set<std::string>& file_set, const Manifest& manifest,
                     const LoadOptions& options, bool point_only, Dataset* ds);

}  // namespace handeye::io::internal
