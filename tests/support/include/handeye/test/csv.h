// Reading the CSV tables the tools write, for tests: a header line, then one map per row.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace handeye::test {

// Rows of the CSV file at `path`, each keyed by the header's column names. Fields are split at
// every comma (no quote handling): compare only columns before any quoted free-text column.
std::vector<std::map<std::string, std::string>> ReadCsvRows(const std::string& path);

}  // namespace handeye::test
