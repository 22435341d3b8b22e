#include "handeye/cli/cli.h"

#include <exception>
#include <map>

#include "commands.h"
#include "common.h"
#include "handeye/io/error.h"

namespace handeye::cli {

const char* Version() { return HANDEYE_VERSION; }

int RunMain(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"handeye: hand-eye calibration of robot arms that carry a camera", "handeye"};
  app.set_version_flag("--version", std::string("handeye ") + Version());
  app.require_subcommand(1);
  std::map<CLI::App*, Runner> runners;
  auto add = [&](Runner (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    Runner r = adder(app);
    runners[app.get_subcommands({})[before]] = std::move(r);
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
