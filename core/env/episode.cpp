#include "core/env/episode.hpp"

namespace tpgx::env {

std::unique_ptr<Episode> make_episode(const EnvConfig& config) {
  if (const forest::ForestConfig* c = config.forest()) return std::make_unique<ForestEpisode>(*c);
  return std::make_unique<CorridorEpisode>(*config.corridor());
}

}  // namespace tpgx::env
