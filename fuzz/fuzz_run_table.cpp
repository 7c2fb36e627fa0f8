// libFuzzer entry for fuzz_run_table; the checks live in fuzz_loaders.hpp (shared with the
// regression test).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tpgx::fuzz::run_run_table(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
