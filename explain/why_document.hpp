#pragma once
// The `why` document of one step of a TPG agent's trace, as every front end gives it (the CLI's
// `why --json` and the Python module's Agent.why): the explanation, the answer paragraph with the
// step's certified radius (when the agent is known and the trace is a forest episode), the fragile
// steps and the fidelity rows. One place, so the front ends cannot drift apart.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "explain/answer.hpp"
#include "explain/attribution.hpp"
#include "explain/robustness.hpp"

namespace tpgx::explain {

struct WhyDocument {
  nlohmann::ordered_json json;
  DecisionAnswer answer;
  std::optional<CertifiedRadius> radius;  // absent without the agent or without an environment
};

WhyDocument why_document(const tpg::Agent* agent, const EpisodeTrace& trace,
                         const StepExplanation& explanation,
                         const std::vector<FragileStep>& fragile,
                         const std::vector<FidelityRow>& fidelity);

}  // namespace tpgx::explain
