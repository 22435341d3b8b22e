#include "handeye/report/plots.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace handeye::report {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteAll(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw PlotError("cannot write " + p.string());
}

// A private temporary folder, removed when it goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const fs::path p = fs::temp_directory_path() / ("handeye-plot-" + std::to_string(rd()));
      std::error_code ec;
      if (fs::create_directory(p, ec)) {
        path_ = p;
        return;
      }
    }
    throw PlotError("cannot create a temporary folder in " + fs::temp_directory_path().string());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void ReplaceAll(std::string* s, const std::string& from, const std::string& to) {
  for (std::size_t pos = 0; (pos = s->find(from, pos)) != std::string::npos; pos += to.size())
    s->replace(pos, from.size(), to);
}

int RunShell(const std::string& command) {
  const int status = std::system(command.c_str());
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string GnuplotCommand() {
  const char* env = std::getenv("HANDEYE_GNUPLOT");
  return env && *env ? env : "gnuplot";
}

bool GnuplotAvailable(std::string* why) {
  const std::string cmd = GnuplotCommand();
  if (RunShell(ShellQuote(cmd) + " --version >/dev/null 2>&1") == 0) return true;
  *why = "gnuplot ('" + cmd + "') does not run: the report's plots need it; install the Debian package "
         "gnuplot-nox (bash scripts/setup.sh does), or point HANDEYE_GNUPLOT at a gnuplot binary";
  return false;
}

std::string GnuplotQuote(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

std::string RenderSvg(const Plot& plot) {
  for (char c : plot.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      throw PlotError("plot name '" + plot.name + "' may hold only letters, digits, '-' and '_'");
  std::string why;
  if (!GnuplotAvailable(&why)) throw PlotError(why);
  TempDir tmp;
  for (const auto& [name, text] : plot.data_files) WriteAll(tmp.path() / name, text);
  std::ostringstream gp;
  gp << "set terminal svg size " << plot.width_px << "," << plot.height_px
     << " dynamic enhanced font 'DejaVu Sans,12' background '#ffffff'\n"
     << "set output 'plot.svg'\n"
     << "set encoding utf8\n"
     << plot.script << "\n";
  WriteAll(tmp.path() / "plot.gp", gp.str());
  const std::string cmd = "cd " + ShellQuote(tmp.path().string()) + " && " + ShellQuote(GnuplotCommand()) +
                          " plot.gp >gnuplot.out 2>&1";
  const int code = RunShell(cmd);
  if (code != 0 || !fs::is_regular_file(tmp.path() / "plot.svg")) {
    throw PlotError("gnuplot failed on plot '" + plot.name + "' (exit " + std::to_string(code) +
                    "): " + ReadAll(tmp.path() / "gnuplot.out"));
  }
  std::string svg = ReadAll(tmp.path() / "plot.svg");
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos) throw PlotError("gnuplot wrote no <svg> for plot '" + plot.name + "'");
  svg = svg.substr(start);
  const std::string prefix = plot.name + "_";
  ReplaceAll(&svg, "id='gp", "id='" + prefix + "gp");
  ReplaceAll(&svg, "'#gp", "'#" + prefix + "gp");
  ReplaceAll(&svg, "id=\"gnuplot_", "id=\"" + prefix + "gnuplot_");
  return svg;
}

}  // namespace handeye::report
