#pragma once
// Observation CSV files: one observation per line, comma-separated doubles (nan, inf, -inf
// allowed), no header. Errors name the file, the line and the column.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tpgx {

struct ObservationTable {
  std::string origin;          // the file (or text) it was read from, for errors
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

// Walks the lines of a text: '\n'-separated, a trailing '\r' dropped, numbered from 1.
class TextLines {
 public:
  explicit TextLines(std::string_view text) : text_(text) {}
  // The next line (false at the end).
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t eol = text_.find('\n', pos_);
    if (eol == std::string_view::npos) eol = text_.size();
    line = text_.substr(pos_, eol - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = eol + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }  // of the line last returned

 private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
};

// Formats a double so that it reads back bit for bit (%.17g; nan, inf, -inf).
std::string format_double(double x);

}  // namespace tpgx
