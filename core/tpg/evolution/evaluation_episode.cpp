#include "core/tpg/evolution/evaluation_episode.hpp"

#include <cmath>

namespace tpgx::tpg {

namespace {
// Collects the raw bids of one decision, for the archive.
struct BidRecorder {
  std::vector<std::pair<std::uint32_t, double>>* out;
  void on_team(std::uint32_t) {}
  void on_program(std::uint32_t program, double raw) { out->emplace_back(program, raw); }
  void on_edge(std::uint32_t, std::uint32_t, double) {}
  void on_winner(std::uint32_t, std::uint32_t) {}
};

// Counts edge evaluations down to the next recorded one.
struct ExecutionRecorder {
  const CompiledAgent* compiled;
  double probability;
  Rng* rng;
  std::uint64_t countdown;
  std::vector<std::pair<std::uint32_t, double>>* out;
  void on_team(std::uint32_t) {}
  void on_program(std::uint32_t, double) {}
  void on_edge(std::uint32_t, std::uint32_t edge, double raw) {
    if (--countdown > 0) return;
    out->emplace_back(compiled->edges[edge].program, raw);
    countdown = geometric_gap(probability, *rng);
  }
  void on_winner(std::uint32_t, std::uint32_t) {}
};
}  // namespace

std::size_t EpisodeResult::record_count() const {
  std::size_t n = 0;
  for (const auto& b : bids) n += b.size();
  return n;
}

void EpisodeResult::forget_records() {
  std::vector<std::vector<double>>().swap(observations);
  std::vector<std::vector<std::pair<std::uint32_t, double>>>().swap(bids);
}

std::uint64_t geometric_gap(double p, Rng& rng) {
  if (p >= 1.0) return 1;
  if (p <= 0.0) return UINT64_MAX;
  // P(gap > m) = P(U <= (1 - p)^m) = (1 - p)^m for U uniform in (0, 1].
  const double u = 1.0 - rng.uniform01();
  const double k = std::floor(std::log(u) / std::log1p(-p));
  return k >= 1.8e19 ? UINT64_MAX : 1 + static_cast<std::uint64_t>(k);
}

void run_sampled_episode(const CompiledAgent& compiled, DecisionState& state,
                         LearningEnvironment& env, VertexRef root, std::uint64_t forest_seed,
                         int max_actions, std::size_t reservoir, Rng& rng, EpisodeResult& out) {
  std::vector<std::pair<std::uint32_t, double>> scratch;
  env.reset(forest_seed);
  std::uint64_t step = 0;
  bool done = false;
  while (!done && step < static_cast<std::uint64_t>(max_actions)) {
    ++step;
    // Reservoir sampling over the job's decisions (slot chosen before deciding).
    std::size_t slot = SIZE_MAX;
    if (reservoir > 0) {
      if (step <= reservoir)
        slot = static_cast<std::size_t>(step - 1);
      else if (const std::uint64_t k = rng.below(step); k < reservoir)
        slot = static_cast<std::size_t>(k);
    }
    Decision d;
    if (slot == SIZE_MAX) {
      d = decide(compiled, state, root, env.observation());
    } else {
      scratch.clear();
      BidRecorder recorder{&scratch};
      const double* obs = env.observation();
      d = decide(compiled, state, root, obs, recorder);
      if (slot >= out.observations.size()) {
        out.observations.emplace_back(obs, obs + compiled.observation_size);
        out.bids.push_back(scratch);
      } else {
        out.observations[slot].assign(obs, obs + compiled.observation_size);
        out.bids[slot] = scratch;
      }
    }
    if (!out.action_counts.empty()) ++out.action_counts[d.action_id];
    done = env.step(d.action_id);
  }
  out.score = env.score();
  out.steps = step;
}

void run_recorded_episode(const CompiledAgent& compiled, DecisionState& state,
                          LearningEnvironment& env, VertexRef root, std::uint64_t forest_seed,
                          int max_actions, double probability, Rng& rng, EpisodeResult& out) {
  std::vector<std::pair<std::uint32_t, double>> scratch;
  ExecutionRecorder recorder{&compiled, probability, &rng, geometric_gap(probability, rng),
                             &scratch};
  env.reset(forest_seed);
  std::uint64_t step = 0;
  bool done = false;
  while (!done && step < static_cast<std::uint64_t>(max_actions)) {
    ++step;
    scratch.clear();
    const double* obs = env.observation();
    const Decision d = decide(compiled, state, root, obs, recorder);
    if (!scratch.empty()) {
      out.observations.emplace_back(obs, obs + compiled.observation_size);
      out.bids.push_back(scratch);
    }
    done = env.step(d.action_id);
  }
  out.score = env.score();
  out.steps = step;
}

}  // namespace tpgx::tpg
