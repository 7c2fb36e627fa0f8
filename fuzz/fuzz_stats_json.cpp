// libFuzzer entry for fuzz_stats_json; the checks live in fuzz_loaders.hpp (shared with the
// regression test).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tpgx::fuzz::run_stats_json(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
