// Subcommand registration (internal to the CLI library).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <ostream>

namespace handeye::cli {

// Each Add* registers its subcommand and returns the function that runs it after parsing.
using Runner = std::function<int(std::ostream& out, std::ostream& err)>;
Runner AddCalibrate(CLI::App& app);
Runner AddSimulate(CLI::App& app);
Runner AddMethods(CLI::App& app);
Runner AddIntrinsics(CLI::App& app);
Runner AddEvaluate(CLI::App& app);
Runner AddTcp(CLI::App& app);
Runner AddDetect(CLI::App& app);

const char* Version();

}  // namespace handeye::cli
