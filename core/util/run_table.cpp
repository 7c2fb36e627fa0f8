#include "core/util/run_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string_view>

#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"

namespace tpgx {

namespace {
std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view cell = line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
    while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
    cells.emplace_back(cell);
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

bool parse_finite(const std::string& cell, double& out) {
  if (cell.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && errno != ERANGE && std::isfinite(out);
}

bool parse_seed(const std::string& cell, std::uint64_t& out) {
  if (cell.empty() || cell.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  out = std::strtoull(cell.c_str(), nullptr, 10);
  return errno != ERANGE;
}
std::string join_cells(const std::vector<std::string>& cells) {
  std::string out;
  for (const std::string& c : cells) out += (out.empty() ? "" : ",") + c;
  return out;
}

}  // namespace

RunTable parse_run_table(const std::string& text, const std::string& origin) {
  RunTable table;
  bool versioned = false, headed = false;
  std::size_t seed_column = 0, width = 0;
  std::map<std::pair<std::vector<std::string>, std::uint64_t>, std::size_t> first_line;
  TextLines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::string at = origin + ": line " + std::to_string(lines.number());
    if (!versioned) {
      if (line != kRunTableHeader)
        throw ConfigError(at + ": expected the version line '" + std::string(kRunTableHeader) +
                          "'");
      versioned = true;
      continue;
    }
    const std::size_t first = line.find_first_not_of(' ');
    if (line.empty() || (first != std::string_view::npos && line[first] == '#')) continue;
    const std::vector<std::string> cells = split(line);
    if (!headed) {
      std::set<std::string> seen;
      bool found = false;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].empty())
          throw ConfigError(at + ", column " + std::to_string(c + 1) + ": empty name");
        if (!seen.insert(cells[c]).second)
          throw ConfigError(at + ", column '" + cells[c] + "': named twice");
        if (cells[c] == "seed") {
          seed_column = c;
          found = true;
        } else {
          (found ? table.figure_columns : table.group_columns).push_back(cells[c]);
        }
      }
      if (!found) throw ConfigError(at + ": no column named 'seed'");
      width = cells.size();
      headed = true;
      continue;
    }
    if (cells.size() != width)
      throw ConfigError(at + ": " + std::to_string(cells.size()) + " cells, expected " +
                        std::to_string(width));
    RunTable::Row row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c < seed_column) {
        row.group.push_back(cells[c]);
      } else if (c == seed_column) {
        if (!parse_seed(cells[c], row.seed))
          throw ConfigError(at + ", column 'seed': not a seed: '" + cells[c] + "'");
      } else {
        double v;
        if (!parse_finite(cells[c], v))
          throw ConfigError(at + ", column '" + table.figure_columns[c - seed_column - 1] +
                            "': not a finite number: '" + cells[c] + "'");
        row.figures.push_back(v);
      }
    }
    // One run per (group, seed): a repeated one would weigh twice in every aggregate.
    const auto [it, fresh] =
        first_line.emplace(std::make_pair(row.group, row.seed), lines.number());
    if (!fresh)
      throw ConfigError(at + ", column 'seed': the run with seed " + std::to_string(row.seed) +
                        (row.group.empty() ? std::string() : " of " + join_cells(row.group)) +
                        " is already on line " + std::to_string(it->second));
    table.rows.push_back(std::move(row));
  }
  if (!versioned)
    throw ConfigError(origin + ": empty (expected '" + std::string(kRunTableHeader) + "')");
  if (!headed) throw ConfigError(origin + ": no header line");
  return table;
}

RunTable read_run_table(const std::filesystem::path& path) {
  return parse_run_table(read_file(path), path.string());
}

std::string run_table_to_csv(const RunTable& table) {
  std::string out = std::string(kRunTableHeader) + "\n";
  auto join = [&](const std::vector<std::string>& left, const std::string& middle,
                  const std::vector<std::string>& right) {
    std::string line;
    for (const std::string& s : left) line += s + ",";
    line += middle;
    for (const std::string& s : right) line += "," + s;
    out += line + "\n";
  };
  join(table.group_columns, "seed", table.figure_columns);
  for (const RunTable::Row& row : table.rows) {
    std::vector<std::string> figures;
    for (double v : row.figures) figures.push_back(format_double(v));
    join(row.group, std::to_string(row.seed), figures);
  }
  return out;
}

}  // namespace tpgx
