#include "webview/report_timeline.hpp"

#include <vector>

#include "core/forest/actions.hpp"
#include "explain/json_values.hpp"
#include "webview/report_data.hpp"

namespace tpgx::webview {
namespace {

using ojson = nlohmann::ordered_json;
using explain::json_double;

ojson whatif_json(const explain::EpisodeTrace& trace, const explain::WhatifResult& w) {
  std::vector<double> importance;  // per examined step
  importance.reserve(w.steps.size());
  for (const explain::StepWhatif& s : w.steps) importance.push_back(s.importance);
  ojson critical = ojson::array();  // [step, importance, best action, agent among the best]
  for (std::uint32_t i : w.critical) {
    const explain::StepWhatif& s = w.steps[i];
    critical.push_back(ojson::array(
        {s.step, json_double<ojson>(s.importance), s.best_action,
         trace.config.action_label(s.best_action),
         forest::outcome_name(s.alternatives[static_cast<std::size_t>(s.best_action)].outcome),
         s.agent_among_best}));
  }
  const explain::PointOfNoReturn& p = w.point_of_no_return;
  ojson pnr = nullptr;
  if (p.applies) {
    pnr = ojson{{"step", p.found ? ojson(p.step) : ojson(nullptr)},
                {"at_or_before", p.at_or_before},
                {"last_step_rescuable", p.last_step_rescuable},
                {"last_rescue_step", p.has_rescue ? ojson(p.last_rescue_step) : ojson(nullptr)},
                {"rescue_action", p.has_rescue ? ojson(p.rescue_action) : ojson(nullptr)},
                {"rescue_label",
                 p.has_rescue ? ojson(trace.config.action_label(p.rescue_action)) : ojson(nullptr)},
                {"last_goal_step", p.has_goal_rescue ? ojson(p.last_goal_step) : ojson(nullptr)}};
  }
  return ojson{{"hold", w.hold},
               {"first_step", w.first_step},
               {"last_step", w.last_step},
               {"statement", explain::kImportanceStatement},
               {"importance", packed_doubles(importance)},
               {"critical", std::move(critical)},
               {"point_of_no_return", std::move(pnr)}};
}

}  // namespace

ojson timeline_json(const explain::EpisodeTrace& trace,
                    const explain::RobustnessSummary* robustness,
                    const explain::WhatifResult* whatif) {
  ojson j;
  j["range"] = json_double<ojson>(trace.config.reading_range());
  if (robustness) {
    std::vector<double> radius;  // per step, metres (+inf: any reading of the read beams)
    radius.reserve(robustness->steps.size());
    for (const explain::CertifiedRadius& r : robustness->steps) radius.push_back(r.radius);
    j["radius"] = packed_doubles(radius);
    j["radius_statement"] = explain::kCertifiedRadiusStatement;
  } else {
    j["radius"] = nullptr;
  }
  j["whatif"] = whatif ? whatif_json(trace, *whatif) : ojson(nullptr);
  return j;
}

}  // namespace tpgx::webview
