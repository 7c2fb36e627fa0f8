#include "core/train/environment_mirror.hpp"

namespace tpgx::train {

std::optional<tpg::EdgeMirror> environment_mirror(const env::EnvConfig& config) {
  const forest::ForestConfig* f = config.forest();
  if (f == nullptr || f->n_lidar_beams % 2 != 0 || f->lidar_sector_minima > 0) return std::nullopt;
  const auto n = static_cast<std::uint32_t>(f->n_lidar_beams);
  tpg::EdgeMirror m;
  for (std::uint32_t block = 0; block < (f->previous_scan ? 2u : 1u); ++block)
    for (std::uint32_t i = 0; i < n; ++i) m.input.push_back(block * n + (n / 2 + n - i) % n);
  const int directions = f->nb_directions, levels = f->nb_actions / f->nb_directions;
  for (int a = 0; a < f->nb_actions; ++a) {
    const int heading = a / levels, level = a % levels;
    m.action.push_back(
        static_cast<std::uint32_t>(((directions - heading) % directions) * levels + level));
  }
  return m;
}

}  // namespace tpgx::train
