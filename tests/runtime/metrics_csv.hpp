#pragma once
// metrics.csv as the runtime tests read it: every line split at commas (the runtime
// writes no quoted cells); row 0 is the header.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ho2_test {

inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string>& cells = rows.emplace_back();
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  }
  return rows;
}

}  // namespace ho2_test
