#pragma once
// Graphviz (libcgraph, libgvc) keeps global state and is not thread-safe. Every use in the
// project, core's GEGELATI import and render's pictures alike, holds this one lock, from building
// a graph to freeing it.
#include <mutex>

namespace tpgx {

std::mutex& graphviz_mutex();

}  // namespace tpgx
