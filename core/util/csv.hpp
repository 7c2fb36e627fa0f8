#pragma once
// Observation CSV files: one observation per line, comma-separated doubles (nan, inf, -inf
// allowed), no header. Errors name the file, the line and the column.
#include <filesystem>
#include <string>
#include <vector>

namespace tpgx {

struct ObservationTable {
  std::size_t width = 0;       // values per observation
  std::vector<double> values;  // row-major, rows() * width
  std::size_t rows() const { return width ? values.size() / width : 0; }
  const double* row(std::size_t i) const { return values.data() + i * width; }
};

// Reads an observation CSV. `expected_width` 0 accepts any constant width.
ObservationTable read_observation_csv(const std::filesystem::path& path,
                                      std::size_t expected_width = 0);
// Parses CSV text (the same rules); `origin` names it in errors.
ObservationTable parse_observation_csv(const std::string& text, const std::string& origin,
                                       std::size_t expected_width = 0);

// Formats a double so that it reads back bit for bit (%.17g; nan, inf, -inf).
std::string format_double(double x);

}  // namespace tpgx
