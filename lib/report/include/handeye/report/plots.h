// Plots of the comparison report, drawn by gnuplot's SVG terminal (DESIGN.md section 5: a real
// plotting engine, not hand-made SVG). The report layer writes each plot's data into a temporary
// folder, runs `gnuplot` there as a subprocess, and reads the SVG back. Nothing is printed: a
// missing or failing gnuplot is a PlotError whose message says what to install or what gnuplot said.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

namespace handeye::report {

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Plot {
  // File-name stem (plots/<name>.svg) and the prefix of every id inside the SVG, so that several
  // plots can be inlined in one HTML page without id clashes. Letters, digits, '-' and '_' only.
  std::string name;
  std::string title;  // the caption under the figure in the HTML page
  std::string section;  // the report section that shows it (a dataset's stem, "mc", "touch")
  // gnuplot commands after the terminal and output lines (which the runner writes). Data files are
  // referred to by their bare names (the script runs in the folder that holds them).
  std::string script;
  std::map<std::string, std::string> data_files;  // name -> contents
  int width_px = 720, height_px = 400;
};

// Where gnuplot is: $HANDEYE_GNUPLOT when set, else "gnuplot" on PATH.
std::string GnuplotCommand();
// True when `GnuplotCommand()` runs; else false with the reason and how to install it.
bool GnuplotAvailable(std::string* why);

// Runs gnuplot on `plot` and returns the SVG (XML prolog removed, ids prefixed with plot.name).
// Throws PlotError.
std::string RenderSvg(const Plot& plot);

// Quotes `text` for a gnuplot string in single quotes (doubles every ').
std::string GnuplotQuote(const std::string& text);

}  // namespace handeye::report
