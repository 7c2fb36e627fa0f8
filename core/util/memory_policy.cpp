#include "core/util/memory_policy.hpp"

#include <malloc.h>

namespace tpgx {

void keep_freed_memory() {
  // Fixed values (not the dynamic defaults) also keep allocation behaviour the same from run to
  // run, whatever was freed before.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
}

}  // namespace tpgx
