#include "explain/importance.hpp"

#include <cmath>

#include "core/tpg/agent_file.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"

namespace tpgx::explain {

BeamImportance::BeamImportance(std::size_t beams)
    : sum_abs_shapley(beams, 0.0), players(beams, 0), top_beam(beams, 0), samples(beams) {}

double BeamImportance::mean_abs_shapley(std::size_t beam) const {
  return decisions ? sum_abs_shapley[beam] / static_cast<double>(decisions) : 0.0;
}

void BeamImportance::add(const Attribution& a) {
  ++decisions;
  const BeamAttribution* top = nullptr;
  for (const BeamAttribution& b : a.beams) {
    if (b.value == kBeamBaseline) continue;  // a null player: exactly 0, not a player
    sum_abs_shapley[b.beam] += std::abs(b.shapley);
    ++players[b.beam];
    samples[b.beam].emplace_back(b.value, b.shapley);
    if (!top || std::abs(b.shapley) > std::abs(top->shapley)) top = &b;
  }
  if (top) {
    ++decisions_with_players;
    ++top_beam[top->beam];
  }
}

void BeamImportance::thin_samples() {
  for (auto& s : samples) {
    if (s.size() <= kImportanceSamples) continue;
    const std::size_t stride = (s.size() + kImportanceSamples - 1) / kImportanceSamples;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < s.size(); i += stride) s[kept++] = s[i];
    s.resize(kept);
  }
}

BeamImportance collect_importance(const tpg::Agent& agent, const env::EnvConfig& config,
                                  SeedRange seeds, std::uint32_t root) {
  check_agent_fits(agent, config);
  (void)root_vertex(agent, root);
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  const std::string hash = tpg::agent_hash(agent);
  BeamImportance importance(static_cast<std::size_t>(agent.observation_size));
  EpisodeTrace trace;
  const AttributionOptions options;
  for (std::uint64_t seed = seeds.first;; ++seed) {
    trace_episode_into(trace, agent, compiled, hash, config, seed, root);
    for (std::size_t k = 0; k < trace.steps.size(); ++k) {
      StepProbe probe(compiled, trace, k);
      importance.add(attribute(probe, options, attribution_stream(trace, k)));
    }
    if (seed == seeds.last) break;
  }
  importance.thin_samples();
  return importance;
}

BeamImportance importance_of(std::size_t beams, const std::vector<StepExplanation>& explanations,
                             std::uint64_t decisions) {
  BeamImportance importance(beams);
  for (const StepExplanation& e : explanations)
    if (e.has_agent) importance.add(e.attribution);
  importance.decisions = decisions;
  importance.thin_samples();
  return importance;
}

nlohmann::ordered_json importance_json(const BeamImportance& m) {
  using ojson = nlohmann::ordered_json;
  ojson beams = ojson::array();
  for (std::size_t b = 0; b < m.sum_abs_shapley.size(); ++b) {
    ojson samples = ojson::array();
    for (const auto& [value, shapley] : m.samples[b])
      samples.push_back(ojson::array({json_double<ojson>(value), json_double<ojson>(shapley)}));
    beams.push_back(ojson{{"beam", b},
                          {"mean_abs_shapley", json_double<ojson>(m.mean_abs_shapley(b))},
                          {"players", m.players[b]},
                          {"top_beam_decisions", m.top_beam[b]},
                          {"samples", std::move(samples)}});
  }
  return ojson{{"quantity", "Shapley values of the path margin (docs/explain.md), baseline 1.0"},
               {"decisions", m.decisions},
               {"decisions_with_players", m.decisions_with_players},
               {"samples_per_beam_at_most", kImportanceSamples},
               {"beams", std::move(beams)}};
}

}  // namespace tpgx::explain
