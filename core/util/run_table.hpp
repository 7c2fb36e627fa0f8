#pragma once
// Per-run figures: one CSV row per training run (docs/run-table-format.md). Columns left of
// `seed` name the run's group (e.g. setting, mode), columns right of it are its figures (e.g.
// accuracy on a seed range). `tpg-explain seed-stats` aggregates them over the seeds of a group.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tpgx {

inline constexpr const char* kRunTableHeader = "# tpg-explain-runs 1";

struct RunTable {
  std::vector<std::string> group_columns;
  std::vector<std::string> figure_columns;
  struct Row {
    std::vector<std::string> group;
    std::uint64_t seed = 0;
    std::vector<double> figures;  // finite numbers
  };
  std::vector<Row> rows;
};

// Throws tpgx::ConfigError naming `origin`, the line and the column.
RunTable parse_run_table(const std::string& text, const std::string& origin);
RunTable read_run_table(const std::filesystem::path& path);
// Writes a table that parse_run_table reads back equal (figures exactly, as %.17g).
std::string run_table_to_csv(const RunTable& table);

}  // namespace tpgx
