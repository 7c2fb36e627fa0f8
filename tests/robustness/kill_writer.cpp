// Helper for test_kill_during_write: rewrites one target forever, alternating two known contents,
// until it is killed (or COUNT writes, when given). Usage: kill_writer file|dir PATH BYTES [COUNT]
// Content k (0 or 1) is BYTES bytes of content_byte(k, i); see kill_write_content.hpp.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "core/util/atomic_file.hpp"
#include "tests/robustness/kill_write_content.hpp"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::cerr << "usage: kill_writer file|dir PATH BYTES [COUNT]\n";
    return 2;
  }
  const std::string mode = argv[1];
  const std::filesystem::path path = argv[2];
  const std::size_t bytes = std::strtoull(argv[3], nullptr, 10);
  const std::string contents[2] = {tpgx::testing::kill_write_content(0, bytes),
                                   tpgx::testing::kill_write_content(1, bytes)};
  const long count = argc == 5 ? std::strtol(argv[4], nullptr, 10) : -1;
  for (unsigned k = 0, done = 0; count < 0 || done < count; k ^= 1u, ++done) {
    if (mode == "file") {
      tpgx::write_file_atomic(path, contents[k]);
    } else {
      tpgx::write_directory_atomic(path, [&](const std::filesystem::path& tmp) {
        // Two files, so a half-swapped folder (one old, one new) would show.
        tpgx::write_file_atomic(tmp / "a.bin", contents[k]);
        tpgx::write_file_atomic(tmp / "b.bin", contents[k]);
      });
    }
  }
  return 0;
}
