#include "core/forest/lidar_noise.hpp"

#include <algorithm>
#include <cmath>

#include "core/forest/lidar_sectors.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::forest {
namespace {
// A constant no other stream starts from, so the noise never shares draws with anything else.
constexpr std::uint64_t kNoiseStream = 0x4C6964617220E4E5ULL;
}  // namespace

void validate_lidar_noise(const LidarNoise& noise, const std::string& sigma_name,
                          const std::string& dropout_name) {
  if (!std::isfinite(noise.sigma) || noise.sigma < 0)
    throw ConfigError(sigma_name +
                      ": the noise's standard deviation must be a finite number of "
                      "metres >= 0");
  if (!(noise.dropout >= 0 && noise.dropout <= 1))
    throw ConfigError(dropout_name + ": the dropout probability must be in [0, 1]");
}

NoisyLidar::NoisyLidar(const LidarNoise& noise, int beams, double range, bool previous_scan,
                       int sector_minima)
    : noise_(noise),
      beams_(beams),
      range_(range),
      previous_scan_(previous_scan),
      sector_minima_(sector_minima),
      observation_(static_cast<std::size_t>((previous_scan ? 2 * beams : beams) + sector_minima)) {}

void NoisyLidar::reset(std::uint64_t seed) {
  rng_.reseed(hash_seq({kNoiseStream, noise_.seed, seed}));
  has_spare_ = false;
  first_scan_ = true;
}

double NoisyLidar::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2 * rng_.uniform01() - 1;
    v = 2 * rng_.uniform01() - 1;
    s = u * u + v * v;
  } while (s >= 1 || s == 0);
  const double m = std::sqrt(-2 * std::log(s) / s);
  spare_ = v * m;
  has_spare_ = true;
  return u * m;
}

const double* NoisyLidar::observe(const double* distances) {
  const auto n = static_cast<std::size_t>(beams_);
  double* const previous = observation_.data() + n;
  if (previous_scan_ && !first_scan_) std::copy_n(observation_.data(), n, previous);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = normal();
    const bool dropped = rng_.uniform01() < noise_.dropout;
    // sigma 0 adds exactly 0, so the observation is then the simulator's own, bit for bit.
    const double d = std::clamp(distances[i] + noise_.sigma * z, 0.0, range_);
    observation_[i] = dropped ? 1.0 : d / range_;
  }
  if (previous_scan_ && first_scan_) std::copy_n(observation_.data(), n, previous);
  if (sector_minima_ > 0)
    write_sector_minima(observation_.data(), beams_, sector_minima_,
                        observation_.data() + (previous_scan_ ? 2 * n : n));
  first_scan_ = false;
  return observation_.data();
}

}  // namespace tpgx::forest
