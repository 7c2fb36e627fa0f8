#pragma once
// Where the GEGELATI fixtures are: $TPGX_GEGELATI_FIXTURES, else ../shared/fixtures/gegelati.
// Absent fixtures skip the test with a message, unless TPGX_REQUIRE_FIXTURES is set (CI), where
// they fail it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tpgx::testing {

inline std::filesystem::path gegelati_fixture_dir() {
  if (const char* env = std::getenv("TPGX_GEGELATI_FIXTURES"); env && *env) return env;
  return TPGX_DEFAULT_FIXTURES;
}

inline bool fixtures_required() {
  const char* env = std::getenv("TPGX_REQUIRE_FIXTURES");
  return env && *env && std::string(env) != "0";
}

// Use at the top of a test: skips (or fails in CI) when the fixture folder is missing.
#define TPGX_REQUIRE_GEGELATI_FIXTURES()                                                   \
  do {                                                                                     \
    const auto dir_ = ::tpgx::testing::gegelati_fixture_dir();                             \
    if (!std::filesystem::exists(dir_ / "gegelati_full.dot")) {                            \
      if (::tpgx::testing::fixtures_required())                                            \
        FAIL() << "GEGELATI fixtures are required (TPGX_REQUIRE_FIXTURES) but missing at " \
               << dir_;                                                                    \
      GTEST_SKIP() << "GEGELATI fixtures not found at " << dir_                            \
                   << " (set TPGX_GEGELATI_FIXTURES); skipping";                           \
    }                                                                                      \
  } while (0)

// Rows of a CSV file with a header line, as strings.
inline std::vector<std::vector<std::string>> read_csv_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

}  // namespace tpgx::testing
