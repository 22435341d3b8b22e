#include "handeye/cli/cli.h"

#include <exception>
#include <map>

#include "commands.h"
#include "common.h"
#include "handeye/io/error.h"
#include "handeye/io/input_file.h"

namespace handeye::cli {
namespace {

using Runners = std::map<CLI::App*, Runner>;

// Every subcommand, registered on `app`.
void AddCommands(CLI::App& app, Runners* runners) {
  auto add = [&](Runner (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    Runner r = adder(app);
    (*runners)[app.get_subcommands({})[before]] = std::move(r);
  };
  add(&AddCalibrate);
  add(&AddSimulate);
  add(&AddMethods);
  add(&AddIntrinsics);
  add(&AddEvaluate);
  add(&AddTcp);
  add(&AddCompare);
  add(&AddPlan);
  add(&AddRepeatability);
  add(&AddDetect);
  add(&AddCheck);
  add(&AddExport);
}

// The position of the first byte of `text` that breaks UTF-8, or npos.
std::size_t InvalidUtf8At(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > n) return i;
    for (std::size_t k = 1; k < len; ++k)
      if ((s[i + k] & 0xC0) != 0x80) return i;
    const unsigned cp = len == 1 ? c
                      : len == 2 ? ((c & 0x1Fu) << 6) | (s[i + 1] & 0x3Fu)
                      : len == 3 ? ((c & 0x0Fu) << 12) | ((s[i + 1] & 0x3Fu) << 6) | (s[i + 2] & 0x3Fu)
                                 : ((c & 0x07u) << 18) | ((s[i + 1] & 0x3Fu) << 12) | ((s[i + 2] & 0x3Fu) << 6) | (s[i + 3] & 0x3Fu);
    const unsigned min = len == 2 ? 0x80 : len == 3 ? 0x800 : len == 4 ? 0x10000 : 0;
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;  // overlong, out of range, surrogate
    i += len;
  }
  return std::string::npos;
}

}  // namespace

const char* Version() { return HANDEYE_VERSION; }

std::vector<std::string> CommandsWithOut() {
  CLI::App app;
  Runners runners;
  AddCommands(app, &runners);
  std::vector<std::string> names;
  for (CLI::App* sub : app.get_subcommands({}))
    if (sub->get_option_no_throw("--out")) names.push_back(sub->get_name());
  return names;
}

int RunMain(int argc, char** argv, std::ostream& out, std::ostream& err) {
  io::ClearInputLog();  // the inputs of this run only (the output guard reads the log)
  // Every argument ends up in messages, result.json and reports: it must be text. A path with
  // bytes that are not UTF-8 is refused here, naming the argument, rather than failing deep down.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::size_t bad = InvalidUtf8At(arg);
    if (bad == std::string::npos) continue;
    std::string shown;
    for (unsigned char c : arg.substr(0, 200)) shown += (c >= 0x20 && c < 0x7F) ? std::string(1, static_cast<char>(c)) : "?";
    err << "handeye: argument " << i << " ('" << shown << "') is not valid UTF-8 text (byte " << bad + 1
        << "); handeye needs file names and values it can write into its reports: rename the file or folder\n";
    return kExitBadInput;
  }
  CLI::App app{"handeye: hand-eye calibration of robot arms that carry a camera", "handeye"};
  app.set_version_flag("--version", std::string("handeye ") + Version());
  app.require_subcommand(1);
  Runners runners;
  AddCommands(app, &runners);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help on a subcommand
      app.exit(e, out, err);
      return kExitOk;
    }
    err << "handeye: " << e.what() << "\n";
    err << "Run 'handeye --help' or 'handeye <command> --help' for usage.\n";
    return kExitBadInput;
  }
  for (auto& [sub, run] : runners) {
    if (!sub->parsed()) continue;
    try {
      return run(out, err);
    } catch (const InputError& e) {
      err << "handeye " << sub->get_name() << ": " << e.what() << "\n";
      return kExitBadInput;
    } catch (const io::IoError& e) {
      err << "handeye " << sub->get_name() << ": " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      err << "handeye " << sub->get_name() << ": internal error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  err << "handeye: no command given\n";
  return kExitBadInput;
}

}  // namespace handeye::cli
