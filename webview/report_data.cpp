#include "webview/report_data.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "core/forest/actions.hpp"
#include "core/forest/config.hpp"
#include "core/tpg/program_analysis.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"
#include "explain/program_formula.hpp"
#include "webview/base64.hpp"
#include "webview/report_timeline.hpp"

namespace tpgx::webview {
namespace {

using ojson = nlohmann::ordered_json;
using explain::json_double;

static_assert(std::endian::native == std::endian::little,
              "the report packs doubles little-endian, as report.js reads them");

ojson exact(double v) { return json_double<ojson>(v); }
// A value only drawn, never compared: 3 decimals (a millimetre for positions and distances).
ojson drawn(double v) { return std::isfinite(v) ? ojson(std::round(v * 1000) / 1000) : exact(v); }

ojson summary_json(const ReportParts& p) {
  const explain::EpisodeTrace& t = p.trace;
  ojson j;
  j["agent_origin"] = p.agent_origin;
  j["agent_hash"] = t.agent_hash;
  j["provenance"] = p.agent ? ojson(p.agent->provenance) : ojson(nullptr);
  j["steps"] = t.steps.size();
  j["root"] = t.root;
  j["root_vertex"] = explain::vertex_name(t.root_vertex);
  if (t.has_environment) {
    j["env"] = ojson(env::env_config_to_json(t.config));
    j["seed"] = t.seed;
    j["outcome"] = forest::outcome_name(t.outcome);
    j["final"] =
        ojson{{"time", exact(t.final_time)}, {"x", exact(t.final_x)}, {"y", exact(t.final_y)}};
    j["goal_y"] = exact(t.config.goal_progress());
    j["goal_reached"] = t.outcome == forest::Outcome::Goal;
    j["tpg_score"] = exact(t.tpg_score);
    j["ppo_return"] = exact(t.ppo_return);
  }
  if (p.agent)
    j["agent_size"] = ojson{{"teams", p.agent->teams.size()},
                            {"programs", p.agent->programs.size()},
                            {"action_vertices", p.agent->actions.size()},
                            {"roots", p.agent->roots.size()}};
  return j;
}

// The static side of the paths: each team on some path with its edges [program, destination],
// and each program on their edges with [effective lines, read set, exact formula, bid] where the
// bid is the program's constant bid when it reads no beam (it never changes), else null.
void graph_tables(const ReportParts& p, ojson& teams, ojson& programs) {
  const explain::EpisodeTrace& t = p.trace;
  std::set<std::uint32_t> team_ids, program_ids;
  for (const explain::TeamVisit& v : t.visits) team_ids.insert(v.team);
  teams = ojson::object();
  for (std::uint32_t team : team_ids) {
    ojson edges = ojson::array();
    for (const tpg::Edge& e : p.agent->teams[team].edges) {
      edges.push_back(ojson::array({e.program, explain::vertex_name(e.destination)}));
      program_ids.insert(e.program);
    }
    teams[std::to_string(team)] = std::move(edges);
  }
  const explain::InputNames names = explain::trace_input_names(t);
  programs = ojson::object();
  for (std::uint32_t program : program_ids) {
    const tpg::Program& code = p.agent->programs[program];
    const tpg::ProgramAnalysis analysis = tpg::analyse_program(*p.agent, code);
    const explain::ProgramFormula formula = explain::program_formula(*p.agent, code);
    const bool constant = analysis.read_set.empty();
    programs[std::to_string(program)] = ojson::array(
        {analysis.effective_count, analysis.read_set,
         explain::formula_text(formula, names, true).one_line(),
         constant ? exact(explain::evaluate_formula(formula, nullptr)) : ojson(nullptr)});
  }
}

// Per program: it reads no beam, so its bid is in the programs table.
std::vector<char> constant_programs(const ReportParts& p) {
  std::vector<char> constant;
  if (!p.agent) return constant;
  for (const tpg::Program& code : p.agent->programs)
    constant.push_back(tpg::analyse_program(*p.agent, code).read_set.empty() ? 1 : 0);
  return constant;
}

// The steps, by column.
ojson steps_json(const ReportParts& p) {
  const explain::EpisodeTrace& t = p.trace;
  const std::size_t n = t.steps.size();
  ojson j;
  j["count"] = n;
  ojson vertex = ojson::array();
  for (const explain::TraceStep& s : t.steps) vertex.push_back(s.action_vertex);
  j["vertex"] = std::move(vertex);
  if (t.has_environment) {
    ojson x = ojson::array(), y = ojson::array(), time = ojson::array();
    for (const explain::TraceStep& s : t.steps) {
      x.push_back(drawn(s.x));
      y.push_back(drawn(s.y));
      time.push_back(drawn(s.time));
    }
    j["x"] = std::move(x);
    j["y"] = std::move(y);
    j["time"] = std::move(time);
    // Distances are only drawn: a byte per beam (range / 255 resolution).
    // Only the current scan is drawn: with previous_scan a row's second half (the scan before)
    // is the previous row's first.
    const auto beams = static_cast<std::size_t>(t.config.scan_size());
    std::vector<std::uint8_t> distances;
    distances.reserve(n * beams);
    for (std::size_t k = 0; k < n; ++k)
      for (double d : t.distance(k).first(beams))
        distances.push_back(static_cast<std::uint8_t>(
            std::lround(std::clamp(d / t.config.reading_range(), 0.0, 1.0) * 255)));
    j["distances"] = base64_encode(distances.data(), distances.size());
  }
  if (t.policy == explain::TracePolicy::kTpg) {
    // Bids: a program's bid is the same on every edge of a decision, a program that reads no
    // beam always bids the same (the programs table has it), and decisions repeat the same
    // bids often (most beams see nothing most of the time): so each step lists, for the first
    // edge of every program that reads a beam, an index into a dictionary of distinct
    // (program, bid) pairs, packed as little-endian uint16 (uint32 above 65535 pairs).
    ojson paths = ojson::array();
    std::map<std::pair<std::uint32_t, std::uint64_t>, std::uint32_t> dictionary;
    std::vector<double> values, reads;
    std::vector<std::uint32_t> indices;
    std::vector<std::uint8_t> ones;  // per read beam, a bit: its value is exactly 1.0
    std::size_t read_count = 0;
    const std::vector<char> constant = constant_programs(p);
    std::vector<std::uint64_t> seen(constant.size(), ~0ULL);
    for (std::size_t k = 0; k < n; ++k) {
      ojson path = ojson::array();
      for (const explain::TeamVisit& v : t.path(k)) {
        path.push_back(v.team);
        path.push_back(v.winner);
        for (const explain::EdgeBid& b : t.edges(v)) {
          if (seen[b.program] == k || constant[b.program]) continue;
          seen[b.program] = k;
          const std::uint64_t bits = std::isnan(b.raw_bid)
                                         ? 0x7ff8000000000000ULL
                                         : std::bit_cast<std::uint64_t>(b.raw_bid);
          const auto [it, added] = dictionary.emplace(std::pair{b.program, bits},
                                                      static_cast<std::uint32_t>(values.size()));
          if (added) values.push_back(b.raw_bid);
          indices.push_back(it->second);
        }
      }
      paths.push_back(std::move(path));
      const auto observation = t.observation(k);
      for (std::uint16_t beam : t.read_beams(k)) {
        if (read_count % 8 == 0) ones.push_back(0);
        if (observation[beam] == 1.0)
          ones.back() = static_cast<std::uint8_t>(ones.back() | (1u << (read_count % 8)));
        else
          reads.push_back(observation[beam]);
        ++read_count;
      }
    }
    j["paths"] = std::move(paths);
    j["bid_values"] = packed_doubles(values);
    const bool wide = values.size() > 65535;
    j["bid_index_bytes"] = wide ? 4 : 2;
    if (wide) {
      j["bid_index"] = base64_encode(indices.data(), indices.size() * sizeof(std::uint32_t));
    } else {
      std::vector<std::uint16_t> narrow(indices.begin(), indices.end());
      j["bid_index"] = base64_encode(narrow.data(), narrow.size() * sizeof(std::uint16_t));
    }
    j["read_ones"] = base64_encode(ones.data(), ones.size());
    j["reads"] = packed_doubles(reads);
  }
  return j;
}

// The attribution of one step: `shapley` packed for its players only (the read beams whose
// value is not the baseline: the others have exactly 0, and the page knows which they are),
// and the crossings found, [read beam index, 0 lower | 1 upper, new action vertex] each, with
// their thresholds packed in the same order (the page shows no `before`: why --json has it).
ojson explanation_json(const explain::StepExplanation& e) {
  std::vector<double> shapley, thresholds;
  ojson crossings = ojson::array();
  for (const explain::BeamAttribution& b : e.attribution.beams)
    if (b.value != explain::kBeamBaseline) shapley.push_back(b.shapley);
  for (std::size_t i = 0; i < e.thresholds.size(); ++i) {
    const explain::BeamThreshold& b = e.thresholds[i];
    for (int side = 0; side < 2; ++side) {
      const explain::Crossing& c = side == 0 ? b.lower : b.upper;
      if (!c.found) continue;
      crossings.push_back(ojson::array({i, side, c.new_action_vertex}));
      thresholds.push_back(c.threshold);
    }
  }
  return ojson{{"step", e.step},
               {"exact", e.attribution.exact},
               {"permutations", e.attribution.permutations},
               {"value_all", exact(e.attribution.value_all)},
               {"value_baseline", exact(e.attribution.value_baseline)},
               {"shapley", packed_doubles(shapley)},
               {"crossings", std::move(crossings)},
               {"thresholds", packed_doubles(thresholds)}};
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
               {"beam_reads_by_execution", s.beam_reads_by_execution},
               {"path_length_histogram", s.path_length_histogram},
               {"visit_margin", distribution_json(s.visit_margin)},
               {"decision_margin", distribution_json(s.decision_margin)},
               {"never_visited_teams", s.never_visited_teams()},
               {"never_winning_edges", s.never_winning_edges().size()}};
}

ojson ppo_json(const PpoPart& p, std::size_t beams) {
  ojson attributed = ojson::array();
  std::vector<float> ig, shapley, stderrs;
  ojson answers = ojson::array();
  for (std::size_t i = 0; i < p.attributed.size(); ++i) {
    const explain::PpoAttribution& a = p.attributions[i];
    attributed.push_back(ojson::array({p.attributed[i], a.ig_points, exact(a.ig_completeness_error),
                                       exact(a.ig_tolerance), a.has_shapley, a.permutations}));
    for (std::size_t b = 0; b < beams; ++b) {
      ig.push_back(static_cast<float>(a.integrated_gradients[b]));
      if (a.has_shapley) {
        shapley.push_back(static_cast<float>(a.shapley[b]));
        stderrs.push_back(static_cast<float>(a.shapley_stderr[b]));
      }
    }
    answers.push_back(ojson::array({p.attributed[i], p.answers[i].text}));
  }
  return ojson{{"origin", p.origin},
               {"hash", p.hash},
               {"compare", p.compare},
               {"quantity", explain::kPpoAttributedQuantity},
               {"baseline", 1.0},
               {"actions", p.actions},
               {"runner_ups", p.runner_ups},
               {"margins", packed_doubles(p.margins)},
               {"attributed", std::move(attributed)},
               {"ig", packed_floats(ig)},
               {"shapley", packed_floats(shapley)},
               {"shapley_stderr", packed_floats(stderrs)},
               {"answers", std::move(answers)}};
}

}  // namespace

std::string packed_doubles(const std::vector<double>& values) {
  return base64_encode(values.data(), values.size() * sizeof(double));
}

std::string packed_floats(const std::vector<float>& values) {
  return base64_encode(values.data(), values.size() * sizeof(float));
}

ojson report_data(const ReportParts& p) {
  const explain::EpisodeTrace& t = p.trace;
  const bool tpg = t.policy == explain::TracePolicy::kTpg;
  ojson j;
  j["format"] = kReportDataFormat;
  j["version"] = kReportDataVersion;
  j["kind"] = tpg ? "tpg" : "ppo";
  j["source"] = t.has_environment ? "episode" : "observations";
  j["notes"] = p.notes;
  j["summary"] = summary_json(p);
  const explain::InputNames names = explain::trace_input_names(t);
  j["names"] = ojson{{"prefix", names.prefix}, {"directions", names.directions}};
  // The LiDAR fan is drawn on the forest's trajectory picture only.
  j["lidar"] = t.has_environment ? ojson{{"beams", t.config.scan_size()},
                                         {"range", exact(t.config.reading_range())}}
                                 : ojson(nullptr);
  // With previous_scan or sector minima the agent reads more than the scan: "inputs" (written
  // only then) counts what it reads.
  if (t.has_environment && t.config.observation_size() != t.config.scan_size())
    j["lidar"]["inputs"] = t.observation_size;
  // What to draw: the forest's beams cover a full turn (no field, so its data stay as they
  // were); the corridor's a half fan from right to left (docs/corridor-format.md).
  if (t.has_environment && t.config.corridor()) j["lidar"]["fan_degrees"] = 180;
  if (p.image) {
    const render::Viewport& v = p.image->second;
    j["image"] = ojson{{"file", p.image->first},
                       {"width", v.width},
                       {"height", v.height},
                       {"min", ojson::array({exact(v.min.x), exact(v.min.y)})},
                       {"max", ojson::array({exact(v.max.x), exact(v.max.y)})}};
  } else {
    j["image"] = nullptr;
  }
  ojson actions = ojson::array();  // per action vertex (PPO: per action id): [action id, label]
  if (p.agent) {
    for (std::uint32_t a = 0; a < p.agent->actions.size(); ++a)
      actions.push_back(
          ojson::array({p.agent->actions[a].id, explain::trace_action_label(*p.agent, t, a)}));
  } else {
    for (int a = 0; a < t.config.nb_actions(); ++a)
      actions.push_back(ojson::array({a, t.config.action_label(a)}));
  }
  j["actions"] = std::move(actions);
  if (tpg && p.agent) {
    ojson teams, programs;
    graph_tables(p, teams, programs);
    j["teams"] = std::move(teams);
    j["programs"] = std::move(programs);
  }
  j["steps"] = steps_json(p);
  ojson fragile = ojson::array();  // [step, margin, team]
  for (const explain::FragileStep& f : p.fragile)
    fragile.push_back(ojson::array({f.step, exact(f.margin), f.team}));
  j["fragile"] = std::move(fragile);
  if (tpg) {
    ojson explanations = ojson::array();
    for (const explain::StepExplanation& e : p.explanations)
      explanations.push_back(explanation_json(e));
    j["attribution"] = ojson{{"quantity", explain::kAttributedQuantity},
                             {"unread", explain::kUnreadBeamsStatement},
                             {"baseline", exact(explain::kBeamBaseline)},
                             {"steps", std::move(explanations)}};
    ojson answers = ojson::array();  // [step, paragraph]
    for (const explain::DecisionAnswer& a : p.answers)
      answers.push_back(ojson::array({a.step, a.text}));
    j["answers"] = std::move(answers);
  } else {
    j["attribution"] = nullptr;
    j["answers"] = ojson::array();
  }
  j["stats"] = p.stats ? stats_json(*p.stats) : ojson(nullptr);
  if (!p.graph_svg.empty())
    j["graph"] = ojson{{"default", p.graph_svg},
                       {"default_kind", p.graph_kind},
                       {"default_teams", p.graph_teams},
                       {"whole", p.whole_graph_svg},
                       {"whole_teams", p.whole_graph_teams}};
  else
    j["graph"] = nullptr;
  j["importance"] = p.importance_svg.empty()
                        ? ojson(nullptr)
                        : ojson{{"svg", p.importance_svg}, {"scope", p.importance_scope}};
  if (p.ppo) {
    ojson ppo = ppo_json(*p.ppo, t.observation_size);
    std::size_t agree = 0;
    for (std::size_t k = 0; k < t.steps.size() && k < p.ppo->actions.size(); ++k)
      agree += p.ppo->actions[k] == t.steps[k].action_id;
    ppo["agree"] = agree;
    j["ppo"] = std::move(ppo);
  } else {
    j["ppo"] = nullptr;
  }
  j["timeline"] =
      p.robustness || p.whatif ? timeline_json(t, p.robustness, p.whatif) : ojson(nullptr);
  return j;
}

}  // namespace tpgx::webview
