// The CSV tables dwa3d-sim writes (results.csv, points.csv, ...) read back for comparison.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dwa3d::testing {

using CsvTable = std::vector<std::vector<std::string>>;

// Every line of `p` split at the commas outside double quotes (the quotes dropped); the header
// is row 0. An unreadable file gives no rows.
CsvTable ReadCsv(const std::filesystem::path& p);

// The table of `csv` without its wall-clock columns (dwa3d_median_s, dwa3d_max_s,
// real_time_factor, wall_s, median_dwa3d_cycle_s), which differ run to run: everything else is
// the same for the same sweep on any machine (docs/sweeps.md). Cells past the header are dropped.
CsvTable DeterministicColumns(const std::filesystem::path& csv);

// Column `name` of `csv` by the row's `id` column: id -> cell.
std::map<std::string, std::string> ColumnById(const std::filesystem::path& csv,
                                              const std::string& name);

}  // namespace dwa3d::testing
