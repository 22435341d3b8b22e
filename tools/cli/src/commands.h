// Subcommand registration (internal to the CLI library).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>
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
Runner AddCompare(CLI::App& app);
Runner AddPlan(CLI::App& app);
Runner AddRepeatability(CLI::App& app);
// handeye simulate --scenario jia2024 (tools/cli/src/grid.cpp); noise_px < 0 keeps the default.
int RunSimulateJia2024(const std::string& out_dir, std::uint64_t seed, double noise_px, bool force,
                       std::ostream& out);
Runner AddDetect(CLI::App& app);

const char* Version();

}  // namespace handeye::cli
