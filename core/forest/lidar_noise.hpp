#pragma once
// Sensor noise for robustness evaluations (eval --lidar-noise): Gaussian noise on every beam's
// distance in metres, clipped to [0, range], and beam dropout (the beam reads "nothing in
// range"). The simulator itself is untouched: the noise sits between its scan and the policy.
// Deterministic per episode: its own stream, hashed from (noise seed, forest seed), so it depends
// on nothing else (threads, other streams, the policy's actions).
#include <cstdint>
#include <string>
#include <vector>

#include "core/util/rng.hpp"

namespace tpgx::forest {

struct LidarNoise {
  double sigma = 0;        // m, standard deviation of the noise added to each distance
  double dropout = 0;      // probability that a beam reads the range (per beam and step)
  std::uint64_t seed = 0;  // mixed into every episode's stream
  bool active() const { return sigma > 0 || dropout > 0; }
};

// Throws tpgx::ConfigError naming `what` ("--lidar-noise", "--dropout") for a negative or
// non-finite sigma or a dropout outside [0, 1].
void validate_lidar_noise(const LidarNoise& noise, const std::string& sigma_name = "--lidar-noise",
                          const std::string& dropout_name = "--dropout");

// One thread's noisy view of the scans. Every step draws, per beam, one standard normal value
// and one uniform value whatever sigma and dropout are, so two noise levels see the same draws
// (common random numbers: curves over sigma are smooth).
class NoisyLidar {
 public:
  // `previous_scan`: the observation also holds the previous noisy scan after the current one
  // (ForestConfig::previous_scan), the first one repeated at an episode's first step.
  // `sector_minima`: then the minima of the noisy scan's sectors
  // (ForestConfig::lidar_sector_minima).
  NoisyLidar(const LidarNoise& noise, int beams, double range, bool previous_scan = false,
             int sector_minima = 0);
  // Starts the stream of the episode of forest `seed`.
  void reset(std::uint64_t seed);
  // The noisy observation (distance / range, in [0, 1]) of the true distances (metres, `beams`
  // values; with previous_scan, the previous noisy scan follows, then the sector minima).
  const double* observe(const double* distances);

 private:
  double normal();  // Marsaglia's polar method (sqrt and log only)

  LidarNoise noise_;
  int beams_;
  double range_;
  bool previous_scan_;
  int sector_minima_;
  bool first_scan_ = true;  // of the episode
  Rng rng_;
  bool has_spare_ = false;
  double spare_ = 0;
  std::vector<double> observation_;
};

}  // namespace tpgx::forest
