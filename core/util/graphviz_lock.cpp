#include "core/util/graphviz_lock.hpp"

namespace tpgx {

std::mutex& graphviz_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace tpgx
