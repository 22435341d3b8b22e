// handeye methods: the method list with the input each needs.
#include "commands.h"
#include "handeye/cli/cli.h"
#include "handeye/solvers/registry.h"

namespace handeye::cli {

Runner AddMethods(CLI::App& app) {
  app.add_subcommand("methods", "List the calibration methods and the input each needs");
  return [](std::ostream& out, std::ostream&) {
    for (const MethodInfo& m : Methods()) {
      out << m.name << "\n  " << m.description << "\n  needs: " << m.needs << "\n";
      if (!m.notes.empty()) out << "  note: " << m.notes << "\n";
      out << "  uncertainty: "
          << (m.uncertainty.empty() ? "none (no covariance is computed; result.json uncertainty.available is false)"
                                    : m.uncertainty)
          << "\n";
    }
    return kExitOk;
  };
}

}  // namespace handeye::cli
