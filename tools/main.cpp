#include <iostream>

#include "handeye/cli/cli.h"

int main(int argc, char** argv) { return handeye::cli::RunMain(argc, argv, std::cout, std::cerr); }
