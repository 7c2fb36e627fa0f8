// Atomic writes: the folder forms a user types ("out", "out/", "a/b//") all name the same
// target, and names that cannot be replaced as a whole are refused before anything is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"

namespace fs = std::filesystem;

namespace {

class AtomicDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("tpgx_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static void write_marker(const fs::path& dir, const std::string& text) {
    std::ofstream(dir / "marker.txt") << text;
  }
  static std::string read_marker(const fs::path& dir) {
    std::ifstream in(dir / "marker.txt");
    std::string text;
    std::getline(in, text);
    return text;
  }
  // Entries of root_ other than `keep` (a leftover temporary would show here).
  std::size_t entries() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(root_)) n += e.path().filename() != "keep";
    return n;
  }

  fs::path root_;
};

TEST_F(AtomicDirectory, TrailingSeparatorsNameTheSameFolder) {
  for (const std::string suffix : {"", "/", "//"}) {
    const fs::path dir = (root_ / "report").string() + suffix;
    tpgx::write_directory_atomic(dir, [&](const fs::path& tmp) { write_marker(tmp, suffix); });
    ASSERT_TRUE(fs::is_directory(root_ / "report")) << "'" << dir << "'";
    EXPECT_EQ(read_marker(root_ / "report"), suffix) << "'" << dir << "'";
    EXPECT_EQ(entries(), 1u) << "a temporary was left beside the folder for '" << dir << "'";
  }
}

TEST_F(AtomicDirectory, ReplacesThePreviousContentWhole) {
  const fs::path dir = root_ / "out";
  tpgx::write_directory_atomic(dir, [](const fs::path& tmp) {
    write_marker(tmp, "first");
    std::ofstream(tmp / "only_in_first.txt") << "x";
  });
  tpgx::write_directory_atomic(dir / "", [](const fs::path& tmp) { write_marker(tmp, "second"); });
  EXPECT_EQ(read_marker(dir), "second");
  EXPECT_FALSE(fs::exists(dir / "only_in_first.txt"));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicDirectory, MissingParentAndFilesAndDotsAreBadInput) {
  int filled = 0;
  const auto fill = [&](const fs::path&) { ++filled; };
  const auto refused = [&](const fs::path& dir, const std::string& expected) {
    try {
      tpgx::write_directory_atomic(dir, fill);
      ADD_FAILURE() << "'" << dir << "' was accepted";
    } catch (const tpgx::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
          << "'" << dir << "': " << e.what();
    }
  };
  refused(root_ / "missing" / "out/", "does not exist");
  std::ofstream(root_ / "keep") << "a file";
  refused(root_ / "keep", "it is a file, not a directory");
  refused(root_ / "keep/", "it is a file, not a directory");
  refused(root_ / ".", "name a folder to create");
  refused(root_ / "..", "name a folder to create");
  EXPECT_EQ(filled, 0) << "nothing may be written for a refused target";
  EXPECT_EQ(entries(), 0u);
}

TEST(AtomicFile, MissingFolderAndDirectoryTargetsAreBadInput) {
  const fs::path dir = fs::temp_directory_path() / "tpgx_atomic_file_target";
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_THROW(tpgx::write_file_atomic(dir / "missing" / "a.json", "{}"), tpgx::ConfigError);
  EXPECT_THROW(tpgx::write_file_atomic(dir, "{}"), tpgx::ConfigError);
  tpgx::write_file_atomic(dir / "a.json", "{}");
  EXPECT_EQ(tpgx::read_file(dir / "a.json"), "{}");
  fs::remove_all(dir);
}

}  // namespace
