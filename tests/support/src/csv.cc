#include "dwa3d/test/csv.h"

#include <fstream>
#include <set>

namespace dwa3d::testing {

CsvTable ReadCsv(const std::filesystem::path& p) {
  CsvTable rows;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row(1);
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        row.emplace_back();
      } else {
        row.back() += c;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

CsvTable DeterministicColumns(const std::filesystem::path& csv) {
  const std::set<std::string> clock = {"dwa3d_median_s", "dwa3d_max_s", "real_time_factor",
                                       "wall_s", "median_dwa3d_cycle_s"};
  CsvTable rows = ReadCsv(csv);
  if (rows.empty()) return rows;
  const std::vector<std::string> header = rows[0];
  for (auto& row : rows) {
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < row.size() && i < header.size(); ++i) {
      if (!clock.count(header[i])) kept.push_back(row[i]);
    }
    row = std::move(kept);
  }
  return rows;
}

std::map<std::string, std::string> ColumnById(const std::filesystem::path& csv,
                                              const std::string& name) {
  const CsvTable rows = ReadCsv(csv);
  std::map<std::string, std::string> out;
  if (rows.empty()) return out;
  std::size_t id = 0, col = 0;
  for (std::size_t i = 0; i < rows[0].size(); ++i) {
    if (rows[0][i] == "id") id = i;
    if (rows[0][i] == name) col = i;
  }
  for (std::size_t r = 1; r < rows.size(); ++r) out[rows[r].at(id)] = rows[r].at(col);
  return out;
}

}  // namespace dwa3d::testing
