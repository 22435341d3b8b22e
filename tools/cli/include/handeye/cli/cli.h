// The `handeye` command. Tools only parse and print: each subcommand is a Run* function over the
// library, testable without a process (CM exe/colmap.cc). Exit codes: 0 success, 2 bad usage or
// bad input (the message names the file and sample), 1 an internal error.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace handeye::cli {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

int RunMain(int argc, char** argv, std::ostream& out, std::ostream& err);

// The subcommands that take --out: each writes only through the output guard
// (tools/cli/src/output.h), and the output-safety test runs each of them against it.
std::vector<std::string> CommandsWithOut();

}  // namespace handeye::cli
