// The target facts of a dataset folder (dataset.h): the chessboard facts merged from the command
// line, dataset.yaml, chessboard-data.txt and squaresize.txt, and those two files' readers.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "dataset_internal.h"
#include "handeye/io/error.h"
#include "handeye/io/file_util.h"
#include "handeye/io/input_file.h"
#include "handeye/io/text_scan.h"
#include "io_util.h"

namespace handeye::io {
namespace {

using internal::JoinPath;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

struct BoardMerge {
  std::optional<int> cols, rows;
  std::optional<double> square_m;
  std::string cols_source, square_source;
};

bool SameSquare(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// Lower-priority facts fill gaps; disagreements become notes.
void MergeBoard(BoardMerge* m, const BoardFacts& f, const std::string& source,
                std::vector<std::string>* notes) {
  if (f.cols && f.rows) {
    if (!m->cols) {
      m->cols = f.cols;
      m->rows = f.rows;
      m->cols_source = source;
    } else if (*m->cols != *f.cols || *m->rows != *f.rows) {
      notes->push_back(source + " says the board has " + std::to_string(*f.cols) + "x" +
                       std::to_string(*f.rows) + " inner corners; using " +
                       std::to_string(*m->cols) + "x" + std::to_string(*m->rows) + " from " +
                       m->cols_source);
    }
  }
  if (f.square_m) {
    if (!m->square_m) {
      m->square_m = f.square_m;
      m->square_source = source;
    } else if (!SameSquare(*m->square_m, *f.square_m)) {
      notes->push_back(source + " says the square size is " + FormatDouble(*f.square_m) +
                       " m; using " + FormatDouble(*m->square_m) + " m from " + m->square_source);
    }
  }
}

// At most 60 characters of `text`, for a message.
std::string Shown(const std::string& text) {
  const std::string t = Trim(text);
  return t.size() <= 60 ? t : t.substr(0, 60) + "... (" + std::to_string(t.size()) + " characters)";
}

double ParseLength(const std::string& text, const std::string& path, const std::string& what) {
  double v = 0;
  std::string unit;
  if (!ScanLength(text, {"m", "mm", "cm"}, false, &v, &unit) || !(v > 0)) {
    throw IoError(path, "", what + " must be a positive length with a unit (m, cm or mm), found '" +
                                Shown(text) + "'");
  }
  return unit == "m" ? v : unit == "cm" ? 1e-2 * v : 1e-3 * v;
}

}  // namespace

namespace internal {

// Chessboard facts, highest priority first: options, manifest, chessboard-data.txt,
// squaresize.txt (docs/FORMATS.md section 3).
void MergeBoardFacts(const std::string& dir, const std::set<std::string>& file_set, const Manifest& manifest,
                     const LoadOptions& options, bool point_only, Dataset* ds) {
  BoardMerge board;
  if (options.board_cols || options.board_rows) {
    if (!options.board_cols || !options.board_rows) {
      throw IoError(dir, "", "give both board columns and rows (inner corners), not just one");
    }
  }
  BoardFacts from_options{options.board_cols, options.board_rows, options.square_m};
  MergeBoard(&board, from_options, "the command line", &ds->notes);
  if (manifest.board) {
    BoardFacts f;
    if (manifest.board->cols > 0) {
      f.cols = manifest.board->cols;
      f.rows = manifest.board->rows;
    }
    if (manifest.board->square_m > 0) f.square_m = manifest.board->square_m;
    MergeBoard(&board, f, "dataset.yaml", &ds->notes);
  }
  if (file_set.count("chessboard-data.txt")) {
    MergeBoard(&board, ReadChessboardDataTxt(JoinPath(dir, "chessboard-data.txt")), "chessboard-data.txt",
               &ds->notes);
  }
  if (file_set.count("squaresize.txt")) {
    BoardFacts f;
    f.square_m = ReadSquareSizeTxt(JoinPath(dir, "squaresize.txt"));
    MergeBoard(&board, f, "squaresize.txt", &ds->notes);
  }
  if (board.cols || board.square_m) {
    BoardSpec spec;
    spec.cols = board.cols.value_or(0);
    spec.rows = board.rows.value_or(0);
    spec.square_m = board.square_m.value_or(0.0);
    ds->board = spec;
    if (board.cols_source == board.square_source) {
      ds->board_source = board.cols_source;
    } else {
      ds->board_source = (board.cols ? "inner corners from " + board.cols_source : "inner corners unknown") +
                        std::string(", ") +
                        (board.square_m ? "square size from " + board.square_source : "square size unknown");
    }
    if (!board.cols) {
      ds->notes.push_back("board inner corners unknown: give them on the command line or as "
                         "target.inner_corners in dataset.yaml");
    }
    if (!board.square_m) {
      ds->notes.push_back("board square size unknown: give it on the command line or as "
                         "target.square_size_m in dataset.yaml");
    }
  } else if (!point_only) {
    ds->notes.push_back("no board geometry in the folder: give it on the command line or in dataset.yaml");
  }
}

}  // namespace internal

BoardFacts ReadChessboardDataTxt(const std::string& path) {
  const std::string text = ReadInputFile(path, InputKind::kSmallText);
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!Trim(line).empty()) lines.push_back(Trim(line));
  }
  if (lines.size() != 3) {
    throw IoError(path, "", "expected 3 lines ('Chessboard', '<cols> x <rows>', 'square size: <s> m'), found " +
                                std::to_string(lines.size()));
  }
  if (Lower(lines[0]) != "chessboard") {
    throw IoError(path, "", "line 1: target type '" + lines[0] + "' is not supported (expected Chessboard)");
  }
  long cols = 0, rows = 0;
  if (!ScanBoardSize(lines[1], &cols, &rows)) {
    throw IoError(path, "", "line 2: expected '<cols> x <rows>' inner corners, found '" + Shown(lines[1]) + "'");
  }
  // At least 2 x 2 inner corners (BoardSpec::IsValid); more than 9999 is no printed board.
  if (cols < 2 || rows < 2 || cols > 9999 || rows > 9999) {
    throw IoError(path, "", "line 2: inner corners must be 2 to 9999 per side, found '" + Shown(lines[1]) + "'");
  }
  BoardFacts f;
  f.cols = static_cast<int>(cols);
  f.rows = static_cast<int>(rows);
  // "square size: <s> m", any case, blanks around the words and the colon.
  std::string rest = Lower(lines[2]);
  bool ok = rest.rfind("square", 0) == 0;
  if (ok) rest = Trim(rest.substr(6));
  ok = ok && rest.rfind("size", 0) == 0;
  if (ok) rest = Trim(rest.substr(4));
  ok = ok && !rest.empty() && rest[0] == ':';
  if (!ok) throw IoError(path, "", "line 3: expected 'square size: <s> m', found '" + Shown(lines[2]) + "'");
  f.square_m = ParseLength(lines[2].substr(lines[2].find(':') + 1), path, "line 3: square size");
  return f;
}

double ReadSquareSizeTxt(const std::string& path) {
  return ParseLength(ReadInputFile(path, InputKind::kSmallText), path, "square size");
}

}  // namespace handeye::io
