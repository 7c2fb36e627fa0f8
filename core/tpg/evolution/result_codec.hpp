#pragma once
// The bytes of an evaluation job's result as processes exchange them (job_distribution.hpp):
// little-endian fixed-width fields, doubles bit for bit, so a result decodes to exactly what its
// process computed.
#include <cstdint>
#include <string>
#include <vector>

#include "core/tpg/evolution/evaluation_episode.hpp"

namespace tpgx::tpg {

std::string encode_result(const EpisodeResult& result);
// Throws std::runtime_error for bytes that are not a whole result of `observation_size` values
// (and, after them, `nb_action_counts` action counts: 0 unless the run counts actions).
EpisodeResult decode_result(const std::string& bytes, std::size_t observation_size,
                            std::size_t nb_action_counts = 0);

std::string encode_scores(const std::vector<double>& scores);
std::vector<double> decode_scores(const std::string& bytes);

}  // namespace tpgx::tpg
