#include "handeye/test/csv.h"

#include <fstream>
#include <sstream>

namespace handeye::test {

std::vector<std::map<std::string, std::string>> ReadCsvRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string f; k < header.size() && std::getline(ls, f, ','); ++k) row[header[k]] = f;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace handeye::test
