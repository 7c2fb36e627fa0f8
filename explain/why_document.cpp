#include "explain/why_document.hpp"

namespace tpgx::explain {

WhyDocument why_document(const tpg::Agent* agent, const EpisodeTrace& trace,
                         const StepExplanation& e, const std::vector<FragileStep>& fragile,
                         const std::vector<FidelityRow>& fidelity) {
  WhyDocument d;
  // The certified radius needs the agent and metres: a forest trace's, not recorded
  // observations of another environment.
  if (agent && trace.has_environment) d.radius = DecisionCertifier(*agent, trace).certify(e.step);
  d.answer = answer_decision(trace, e, trace_input_names(trace),
                             d.radius ? std::optional<double>(d.radius->radius) : std::nullopt);
  d.json = why_to_json(agent, trace, e, fragile, fidelity, &d.answer);
  if (d.radius) d.json["certified_radius"] = certified_radius_json(*d.radius);
  return d;
}

}  // namespace tpgx::explain
