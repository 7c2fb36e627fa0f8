#include "core/util/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"

namespace tpgx {

std::string format_double(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

namespace {
bool parse_cell(const std::string& cell, double& out) {
  if (cell == "nan" || cell == "NaN" || cell == "-nan") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (cell == "inf" || cell == "+inf") {
    out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (cell == "-inf") {
    out = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (cell.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && errno != ERANGE;
}
}  // namespace

ObservationTable parse_observation_csv(const std::string& text, const std::string& origin,
                                       std::size_t expected_width) {
  ObservationTable table;
  table.origin = origin;
  table.width = expected_width;
  TextLines lines(text);
  std::string_view line;
  std::string cell;
  while (lines.next(line)) {
    const std::size_t line_no = lines.number();
    if (line.empty()) continue;
    std::size_t count = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::size_t stop = comma == std::string_view::npos ? line.size() : comma;
      cell.assign(line.substr(start, stop - start));
      while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
      while (!cell.empty() && cell.back() == ' ') cell.pop_back();
      double v;
      if (!parse_cell(cell, v)) {
        throw ConfigError(origin + ": line " + std::to_string(line_no) + ", column " +
                          std::to_string(count + 1) + ": not a number: '" + cell + "'");
      }
      table.values.push_back(v);
      ++count;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (table.width == 0) table.width = count;
    if (count != table.width) {
      throw ConfigError(origin + ": line " + std::to_string(line_no) + ": " +
                        std::to_string(count) + " values, expected " + std::to_string(table.width));
    }
  }
  if (table.values.empty()) throw ConfigError(origin + ": no observations");
  return table;
}

ObservationTable read_observation_csv(const std::filesystem::path& path,
                                      std::size_t expected_width) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw ConfigError(e.what());
  }
  return parse_observation_csv(text, path.string(), expected_width);
}

}  // namespace tpgx
