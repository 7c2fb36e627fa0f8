#include "webview/report_data.hpp"

#include <cmath>

#include "core/forest/config.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"
#include "webview/report_timeline.hpp"

namespace tpgx::webview {
namespace {

using ojson = nlohmann::ordered_json;
using explain::json_double;

ojson exact(double v) { return json_double<ojson>(v); }
// A value only drawn, never compared: 3 decimals (a millimetre for positions and distances).
ojson drawn(double v) { return std::isfinite(v) ? ojson(std::round(v * 1000) / 1000) : exact(v); }

ojson summary_json(const ReportParts& p) {
  const explain::EpisodeTrace& t = p.trace;
  ojson j;
  j["agent_origin"] = p.agent_origin;
  j["agent_hash"] = t.agent_hash;
  j["provenance"] = ojson(p.agent.provenance);
  j["env"] = ojson(forest::forest_config_to_json(t.config));
  j["seed"] = t.seed;
  j["root"] = t.root;
  j["root_vertex"] = explain::vertex_name(t.root_vertex);
  j["outcome"] = forest::outcome_name(t.outcome);
  j["steps"] = t.steps.size();
  j["final"] =
      ojson{{"time", exact(t.final_time)}, {"x", exact(t.final_x)}, {"y", exact(t.final_y)}};
  j["goal_y"] = exact(t.config.goal_y());
  j["goal_reached"] = t.outcome == forest::Outcome::Goal;
  j["tpg_score"] = exact(t.tpg_score);
  j["ppo_return"] = exact(t.ppo_return);
  j["agent_size"] = ojson{{"teams", p.agent.teams.size()},
                          {"programs", p.agent.programs.size()},
                          {"action_vertices", p.agent.actions.size()},
                          {"roots", p.agent.roots.size()}};
  return j;
}

// [x, y, action_id, action_vertex, path, distances, reads, tpg_score, time]
ojson step_json(const explain::EpisodeTrace& t, std::size_t k) {
  const explain::TraceStep& s = t.steps[k];
  ojson path = ojson::array();
  for (const explain::TeamVisit& v : t.path(k)) {
    ojson edges = ojson::array();
    for (const explain::EdgeBid& b : t.edges(v))
      edges.push_back(ojson::array(
          {b.program, exact(b.raw_bid), exact(b.ranked_bid), explain::vertex_name(b.destination)}));
    path.push_back(ojson::array({v.team, v.winner, exact(v.margin), std::move(edges)}));
  }
  ojson distances = ojson::array();
  for (double d : t.distance(k)) distances.push_back(drawn(d));
  ojson reads = ojson::array();
  const auto observation = t.observation(k);
  for (std::uint16_t beam : t.read_beams(k))
    reads.push_back(ojson::array({beam, exact(observation[beam])}));
  return ojson::array({drawn(s.x), drawn(s.y), s.action_id, s.action_vertex, std::move(path),
                       std::move(distances), std::move(reads), exact(s.tpg_score), drawn(s.time)});
}

// null, or [threshold, before, new_action_id, new_action_vertex]
ojson crossing_json(const explain::Crossing& c) {
  if (!c.found) return nullptr;
  return ojson::array({exact(c.threshold), exact(c.before), c.new_action_id, c.new_action_vertex});
}

ojson explanation_json(const explain::StepExplanation& e) {
  ojson beams = ojson::array();
  for (const explain::BeamAttribution& b : e.attribution.beams)
    beams.push_back(ojson::array({b.beam, exact(b.value), exact(b.shapley)}));
  ojson thresholds = ojson::array();
  for (const explain::BeamThreshold& b : e.thresholds)
    thresholds.push_back(ojson::array({b.beam, crossing_json(b.lower), crossing_json(b.upper)}));
  return ojson{{"step", e.step},
               {"exact", e.attribution.exact},
               {"permutations", e.attribution.permutations},
               {"value_all", exact(e.attribution.value_all)},
               {"value_baseline", exact(e.attribution.value_baseline)},
               {"beams", std::move(beams)},
               {"thresholds", std::move(thresholds)}};
}

ojson distribution_json(const explain::Distribution& d) {
  ojson quantiles = ojson::array();
  for (double q : d.quantiles) quantiles.push_back(exact(q));
  return ojson{{"count", d.count},
               {"zero", d.zero_count},
               {"infinite", d.infinite_count},
               {"quantiles", std::move(quantiles)}};
}

ojson stats_json(const explain::UsageStats& s) {
  ojson outcomes = ojson::object();
  for (forest::Outcome o :
       {forest::Outcome::Collision, forest::Outcome::Goal, forest::Outcome::Truncated})
    outcomes[forest::outcome_name(o)] = s.outcomes[static_cast<std::size_t>(o)];
  std::uint64_t reachable = 0;
  for (char r : s.structure.reachable) reachable += r ? 1 : 0;
  return ojson{{"seeds", ojson::array({s.seeds.first, s.seeds.last})},
               {"episodes", s.episodes},
               {"decisions", s.decisions},
               {"outcomes", std::move(outcomes)},
               {"reachable_teams", reachable},
               {"team_visits", s.team_visits},
               {"edge_first", s.edge_first},
               {"edge_wins", s.edge_wins},
               {"program_executions", s.program_executions},
               {"beam_reads_by_execution", s.beam_reads_by_execution},
               {"beam_reads_by_win", s.beam_reads_by_win},
               {"path_length_histogram", s.path_length_histogram},
               {"visit_margin", distribution_json(s.visit_margin)},
               {"decision_margin", distribution_json(s.decision_margin)},
               {"never_visited_teams", s.never_visited_teams()},
               {"never_winning_edges", s.never_winning_edges().size()}};
}

}  // namespace

ojson report_data(const ReportParts& p) {
  const explain::EpisodeTrace& t = p.trace;
  ojson j;
  j["format"] = kReportDataFormat;
  j["version"] = kReportDataVersion;
  j["summary"] = summary_json(p);
  j["lidar"] = ojson{{"beams", t.observation_size}, {"range", exact(t.config.lidar_range)}};
  const render::Viewport& v = p.image_view;
  j["image"] = ojson{{"file", p.image_file},
                     {"width", v.width},
                     {"height", v.height},
                     {"min", ojson::array({exact(v.min.x), exact(v.min.y)})},
                     {"max", ojson::array({exact(v.max.x), exact(v.max.y)})}};
  ojson actions = ojson::array();  // per action vertex: [action id, label]
  for (std::uint32_t a = 0; a < p.agent.actions.size(); ++a)
    actions.push_back(
        ojson::array({p.agent.actions[a].id, explain::action_vertex_label(p.agent, t.config, a)}));
  j["actions"] = std::move(actions);
  ojson steps = ojson::array();
  for (std::size_t k = 0; k < t.steps.size(); ++k) steps.push_back(step_json(t, k));
  j["steps"] = std::move(steps);
  ojson fragile = ojson::array();  // [step, margin, team]
  for (const explain::FragileStep& f : p.fragile)
    fragile.push_back(ojson::array({f.step, exact(f.margin), f.team}));
  j["fragile"] = std::move(fragile);
  ojson explanations = ojson::array();
  for (const explain::StepExplanation& e : p.explanations)
    explanations.push_back(explanation_json(e));
  j["attribution"] = ojson{{"quantity", explain::kAttributedQuantity},
                           {"unread", explain::kUnreadBeamsStatement},
                           {"baseline", exact(explain::kBeamBaseline)},
                           {"steps", std::move(explanations)}};
  j["stats"] = stats_json(p.stats);
  j["timeline"] = timeline_json(t, p.robustness, p.whatif);
  j["graph_svg"] = p.graph_svg;
  return j;
}

}  // namespace tpgx::webview
