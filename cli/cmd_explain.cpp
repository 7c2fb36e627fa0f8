// tpg-explain trace / stats / why: decision traces, usage statistics, attribution (explain/).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "cli/output_path.hpp"
#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "explain/answer.hpp"
#include "explain/attribution.hpp"
#include "explain/episode.hpp"
#include "explain/importance.hpp"
#include "explain/ppo_attribution.hpp"
#include "explain/ppo_trace.hpp"
#include "explain/program_formula.hpp"
#include "explain/robustness.hpp"
#include "explain/stats.hpp"
#include "explain/trace.hpp"
#include "explain/trace_compare.hpp"
#include "explain/trace_json.hpp"
#include "explain/why_document.hpp"

namespace tpgx::cli {
namespace {

using namespace tpgx::explain;

std::string num(double v) { return short_number(v); }

std::string id_list(const std::vector<std::uint32_t>& ids, const char* prefix,
                    std::size_t cap = 40) {
  if (ids.empty()) return "none";
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < cap; ++i)
    out += (i ? ", " : "") + std::string(prefix) + std::to_string(ids[i]);
  if (ids.size() > cap) out += ", ... (" + std::to_string(ids.size()) + " in all)";
  return out;
}

// Beams as compact ranges: "0-17, 19, 21-71".
std::string beam_ranges(const std::vector<std::uint32_t>& beams) {
  std::string out;
  for (std::size_t i = 0; i < beams.size();) {
    std::size_t j = i;
    while (j + 1 < beams.size() && beams[j + 1] == beams[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(beams[i]);
    if (j > i) out += "-" + std::to_string(beams[j]);
    i = j + 1;
  }
  return out.empty() ? "none" : out;
}

// ---- trace ----------------------------------------------------------------------------------

struct TraceArgs {
  std::string agent, env, output, verify;
  std::uint64_t seed = 0;
  std::uint32_t root = 0;
};

int run_verify(const TraceArgs& a) {
  if (a.agent.empty()) throw ConfigError("trace --verify TRACE.json AGENT: the AGENT is missing");
  const EpisodeTrace recorded = load_trace(a.verify);
  const bool ppo = ppo::is_model_file(a.agent);
  if (ppo != (recorded.policy == TracePolicy::kPpo))
    throw ConfigError(a.agent + ": " + (ppo ? "a PPO model" : "a TPG agent") + ", but " + a.verify +
                      " is the trace of " + (ppo ? "a TPG agent" : "a PPO model"));
  std::unique_ptr<tpg::Agent> agent;
  std::unique_ptr<ppo::PpoModel> model;
  std::string hash;
  if (ppo) {
    model = std::make_unique<ppo::PpoModel>(ppo::load_model(a.agent));
    hash = ppo_model_hash(*model);
  } else {
    agent = std::make_unique<tpg::Agent>(load_agent_argument(a.agent));
    hash = tpg::agent_hash(*agent);
  }
  if (hash != recorded.agent_hash) {
    std::cout << "differs: header, field agent_hash: recorded " << recorded.agent_hash << ", agent "
              << a.agent << " has " << hash << "\n";
    return kFailure;
  }
  const EpisodeTrace replayed =
      ppo ? trace_ppo_episode(*model, recorded.config, recorded.seed)
          : trace_episode(*agent, recorded.config, recorded.seed, recorded.root);
  if (const auto difference = first_difference(recorded, replayed)) {
    std::cout << "differs: " << difference->describe() << "\n";
    return kFailure;
  }
  std::cout << "identical: " << replayed.steps.size() << " steps of seed " << replayed.seed
            << " replayed, outcome " << forest::outcome_name(replayed.outcome) << "\n";
  return kOk;
}

int run_trace(const TraceArgs& a) {
  refuse_output_over_input(a.output, {a.agent, a.env, a.verify});
  if (!a.verify.empty()) return run_verify(a);
  if (a.agent.empty() || a.env.empty() || a.output.empty())
    throw ConfigError(
        "trace AGENT --env ENV.json --seed S -o TRACE.json: AGENT, --env and -o are required");
  const env::EnvConfig config = env::load_env_config(a.env);
  const bool ppo = ppo::is_model_file(a.agent);
  const EpisodeTrace trace =
      ppo ? trace_ppo_episode(ppo::load_model(a.agent), config, a.seed)
          : trace_episode(load_agent_argument(a.agent), config, a.seed, a.root);
  const std::string text = trace_file_text(trace);
  write_file_atomic(a.output, text);
  std::cout << "trace: seed " << trace.seed << ", "
            << (ppo ? std::string("PPO model")
                    : "root " + std::to_string(trace.root) + " (" + vertex_name(trace.root_vertex) +
                          ")")
            << ": " << trace.steps.size() << " steps, outcome "
            << forest::outcome_name(trace.outcome) << ", TPG score " << num(trace.tpg_score)
            << "; wrote " << a.output << " (" << text.size() << " bytes)\n";
  return kOk;
}

// ---- stats ----------------------------------------------------------------------------------

struct StatsArgs {
  std::string agent, env, seeds = "0..99", output;
  std::uint32_t root = 0;
  bool json = false, no_importance = false;
};

void print_distribution(std::ostream& out, const char* name, const Distribution& d) {
  out << name << ": " << d.count << " values";
  if (d.count) {
    static const char* const kNames[] = {"min", "p05", "p25", "median", "p75", "p95", "max"};
    for (std::size_t i = 0; i < d.quantiles.size(); ++i)
      out << ", " << kNames[i] << " " << num(d.quantiles[i]);
    out << "; exactly 0: " << d.zero_count << ", +inf: " << d.infinite_count;
  }
  out << "\n";
}

std::string stats_text(const tpg::Agent& agent, const UsageStats& s) {
  std::ostringstream out;
  out << "stats: agent " << s.agent_hash.substr(0, 12) << ", root " << s.root << " ("
      << vertex_name(s.root_vertex) << "), seeds " << s.seeds.first << ".." << s.seeds.last << ": "
      << s.episodes << " episodes, " << s.decisions << " decisions\n";
  out << "outcomes: collision " << s.outcomes[1] << ", goal " << s.outcomes[2] << ", truncation "
      << s.outcomes[3] << "\n";
  out << "structure: max team depth " << s.structure.max_team_depth << "; dominator teams "
      << id_list(s.structure.dominator_teams, "T") << "; unreachable teams "
      << s.structure.unreachable_teams.size() << " of " << agent.teams.size() << "\n";
  out << "teams (reachable):\n";
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    if (!s.structure.reachable[t]) continue;
    out << "  T" << t << ": visits " << s.team_visits[t] << ", depth " << s.structure.depth[t];
    if (s.structure.immediate_dominator[t] != kUnreachable)
      out << ", immediate dominator T" << s.structure.immediate_dominator[t];
    out << "\n";
    for (std::uint32_t k = 0; k < agent.teams[t].edges.size(); ++k) {
      const tpg::Edge& e = agent.teams[t].edges[k];
      out << "    edge " << k << " (P" << e.program << ") -> " << vertex_name(e.destination)
          << ": wins " << s.edge_wins[s.edge_first[t] + k] << "\n";
    }
  }
  out << "never visited teams: " << id_list(s.never_visited_teams(), "T") << "\n";
  std::vector<std::uint32_t> never_won = s.never_winning_edges();
  out << "never winning edges: ";
  if (never_won.empty()) out << "none";
  for (std::size_t i = 0; i < never_won.size(); ++i)
    out << (i ? ", " : "") << "T" << s.edge_team[never_won[i]] << " edge "
        << never_won[i] - s.edge_first[s.edge_team[never_won[i]]];
  out << "\nnever executed programs: " << id_list(s.never_executed_programs(agent), "P") << "\n";
  out << "beams read (per decision: by program execution / by winning edge):\n";
  const double decisions = static_cast<double>(std::max<std::uint64_t>(s.decisions, 1));
  int shown = 0;
  for (std::uint32_t b = 0; b < s.beam_reads_by_execution.size(); ++b) {
    if (!s.beam_reads_by_execution[b]) continue;
    out << "  beam " << b << ": " << num(s.beam_reads_by_execution[b] / decisions) << " / "
        << num(s.beam_reads_by_win[b] / decisions) << "\n";
    ++shown;
  }
  if (!shown) out << "  none\n";
  out << "path length (vertices visited):";
  for (std::size_t k = 0; k < s.path_length_histogram.size(); ++k)
    if (s.path_length_histogram[k]) out << " " << k << ": " << s.path_length_histogram[k];
  out << "\n";
  print_distribution(out, "margin per team visit", s.visit_margin);
  print_distribution(out, "smallest margin per decision", s.decision_margin);
  if (s.importance) {
    const BeamImportance& m = *s.importance;
    const InputNames names = env_input_names(s.config);
    std::vector<std::size_t> order(m.sum_abs_shapley.size());
    for (std::size_t b = 0; b < order.size(); ++b) order[b] = b;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return m.sum_abs_shapley[x] > m.sum_abs_shapley[y];
    });
    out << "global importance (mean |Shapley| of the path margin over the " << m.decisions
        << " decisions; top: decisions where the beam contributed most):\n";
    int shown_beams = 0;
    for (std::size_t b : order) {
      if (m.sum_abs_shapley[b] == 0 || shown_beams == 12) break;
      out << "  " << names.label(b) << ": " << num(m.mean_abs_shapley(b)) << ", top in "
          << m.top_beam[b] << ", a player in " << m.players[b] << "\n";
      ++shown_beams;
    }
    if (!shown_beams) out << "  no beam contributed\n";
  }
  return out.str();
}

int run_stats(const StatsArgs& a) {
  refuse_output_over_input(a.output, {a.agent, a.env});
  const tpg::Agent agent = load_agent_argument(a.agent);
  const env::EnvConfig config = env::load_env_config(a.env);
  const SeedRange seeds = parse_seed_range(a.seeds, "--seeds");
  UsageStats stats = collect_stats(agent, config, seeds, a.root);
  if (!a.no_importance) stats.importance = collect_importance(agent, config, seeds, a.root);
  const std::string json = stats_to_json(agent, stats).dump(1) + "\n";
  if (!a.output.empty()) write_file_atomic(a.output, json);
  std::cout << (a.json ? json : stats_text(agent, stats));
  return kOk;
}

// ---- why ------------------------------------------------------------------------------------

struct WhyArgs {
  std::string trace, agent_positional, agent_option, output, observations;
  long step = -1, row = -1;
  std::uint32_t root = 0;
  std::size_t fragile = 10;
  bool json = false, fidelity = false;
};

std::string crossing_text(const Crossing& c) {
  return "at " + format_double(c.threshold) + " -> action " + std::to_string(c.new_action_id) +
         (c.new_action_label.empty() ? std::string() : " \"" + c.new_action_label + "\"") + " (" +
         format_double(c.before) + " keeps it)";
}

// The formulas of a decision's programs, each written once: "P12: s1 = ...; bid = ...".
std::string formula_line(const tpg::Agent& agent, std::uint32_t program, const InputNames& names) {
  if (program >= agent.programs.size()) return "";
  return formula_text(program_formula(agent, agent.programs[program]), names, false).one_line();
}

std::string why_text(const tpg::Agent* agent, const EpisodeTrace& t, const StepExplanation& e,
                     const DecisionAnswer& answer, const std::vector<FragileStep>& fragile,
                     const std::vector<FidelityRow>& fidelity) {
  const TraceStep& s = t.steps[e.step];
  const InputNames names = trace_input_names(t);
  std::ostringstream out;
  out << answer.text << "\n\n";
  if (t.has_environment) {
    out << "step " << e.step << " of " << t.steps.size() << " (seed " << t.seed << ", root "
        << t.root << "): t " << num(s.time) << " s, UAV at (" << num(s.x) << ", " << num(s.y)
        << "), velocity (" << num(s.vx) << ", " << num(s.vy) << ")\n";
  } else {
    out << "row " << e.step << " of " << t.steps.size() << " recorded observations (root " << t.root
        << "); no simulator: state, trajectory, LiDAR fan and what-if rollouts are left out\n";
  }
  out << "action " << s.action_id << (s.action_label.empty() ? "" : " \"" + s.action_label + "\"")
      << "\n";
  out << "path:\n";
  for (const TeamVisit& v : t.path(e.step)) {
    out << "  T" << v.team << " (margin " << num(v.margin) << ")\n";
    std::uint32_t k = 0;
    for (const EdgeBid& b : t.edges(v)) {
      out << "    edge " << k << " P" << b.program << ": bid " << num(b.raw_bid);
      if (!(b.raw_bid == b.ranked_bid)) out << " (ranked " << num(b.ranked_bid) << ")";
      out << " -> " << vertex_name(b.destination) << (k == v.winner ? "   <- winner" : "") << "\n";
      if (agent) out << "      " << formula_line(*agent, b.program, names) << "\n";
      ++k;
    }
  }
  const auto obs = t.observation(e.step);
  out << "beams read (" << e.read_beams.size() << "):\n";
  for (std::size_t i = 0; i < e.read_beams.size(); ++i) {
    const std::uint16_t b = e.read_beams[i];
    out << "  " << names.label(b) << ": " << num(obs[b]);
    if (t.has_environment) out << " (" << num(t.distance(e.step)[b]) << " m)";
    if (e.has_agent) out << ", Shapley " << num(e.attribution.beams[i].shapley);
    out << "\n";
  }
  out << "every other beam (" << beam_ranges(e.unread_beams) << "): attribution "
      << kUnreadBeamsStatement << "\n";
  if (!e.has_agent) {
    out << "attribution and thresholds: pass the trace's AGENT to compute them\n";
  } else {
    const Attribution& a = e.attribution;
    double sum = 0;
    for (const BeamAttribution& b : a.beams) sum += b.shapley;
    out << "attribution: Shapley values ("
        << (a.exact ? std::string("exact")
                    : "sampled, " + std::to_string(a.permutations) + " permutations, seed " +
                          std::to_string(a.sampling_seed))
        << ", over the " << a.active_beams
        << " read beams not at 1.0; beams at 1.0 get exactly 0) of " << kAttributedQuantity << "\n";
    out << "  v(recorded) = " << num(a.value_all)
        << ", v(read beams at 1.0) = " << num(a.value_baseline)
        << ", sum of Shapley values = " << num(sum) << "\n";
    out << "thresholds (each beam alone, others at their recorded values; confirmed by "
           "re-running):\n";
    for (const BeamThreshold& th : e.thresholds) {
      out << "  " << names.label(th.beam) << " (" << num(th.value) << "): ";
      if (!th.lower.found && !th.upper.found) {
        out << "no change within [0, 1]\n";
        continue;
      }
      out << "lowering: " << (th.lower.found ? crossing_text(th.lower) : "no change")
          << "; raising: " << (th.upper.found ? crossing_text(th.upper) : "no change") << "\n";
    }
  }
  out << "most fragile " << (t.has_environment ? "steps" : "rows")
      << " (smallest margin on the path):\n";
  for (const FragileStep& f : fragile)
    out << "  " << (t.has_environment ? "step " : "row ") << f.step << ": margin " << num(f.margin)
        << " at T" << f.team << ", action " << f.action_id
        << (f.action_label.empty() ? "" : " \"" + f.action_label + "\"") << "\n";
  if (!fidelity.empty()) {
    out << "fidelity (set k beams to 1.0; how often the action changes):\n";
    for (const FidelityRow& r : fidelity)
      out << "  k " << r.k << ": top-k by |Shapley| " << num(r.top_change_rate) << ", random k "
          << num(r.random_change_rate) << " over " << r.steps << " steps\n";
  }
  return out.str();
}

// The step's certified radius beside the nearest action change the thresholds found.
std::string certified_radius_text(const EpisodeTrace& t, const StepExplanation& e,
                                  const CertifiedRadius& r) {
  std::ostringstream out;
  out << "certified radius: " << num(r.radius) << " m";
  if (r.limited)
    out << " (the proof fails above it at T" << r.limiting_team << ", edge " << r.limiting_edge
        << ")";
  out << ": " << kCertifiedRadiusStatement << "\n";
  double nearest = std::numeric_limits<double>::infinity();
  for (const BeamThreshold& th : e.thresholds)
    for (const Crossing* c : {&th.lower, &th.upper})
      if (c->found) nearest = std::min(nearest, std::abs(c->threshold - th.value));
  if (std::isfinite(nearest))
    out << "  the nearest single-beam change of action found is "
        << num(nearest * t.config.reading_range()) << " m away\n";
  return out.str();
}

// The agent of `why`: given once (positional or --agent), or not at all.
std::string why_agent_path(const WhyArgs& a) {
  if (!a.agent_positional.empty() && !a.agent_option.empty() &&
      a.agent_positional != a.agent_option)
    throw ConfigError("why: two different agents given (" + a.agent_positional + ", " +
                      a.agent_option + ")");
  return a.agent_option.empty() ? a.agent_positional : a.agent_option;
}

int explain_and_print(const WhyArgs& a, const tpg::Agent* agent, const EpisodeTrace& trace,
                      std::size_t step) {
  const std::vector<FragileStep> fragile = fragile_steps(trace, a.fragile);
  const StepExplanation e = explain_step(agent, trace, step);
  std::vector<FidelityRow> fidelity;
  if (a.fidelity) {
    if (!agent) throw ConfigError("why --fidelity needs the trace's AGENT");
    fidelity = fidelity_check(tpg::compile_agent(*agent), trace, 3, {});
  }
  const WhyDocument d = why_document(agent, trace, e, fragile, fidelity);
  std::string text = why_text(agent, trace, e, d.answer, fragile, fidelity);
  if (d.radius) text += certified_radius_text(trace, e, *d.radius);
  const nlohmann::ordered_json& doc = d.json;
  const std::string json = doc.dump(1) + "\n";
  if (!a.output.empty()) write_file_atomic(a.output, json);
  std::cout << (a.json ? json : text);
  return kOk;
}

// why AGENT --observations OBS.csv --row K: a decision on a recorded observation of any
// environment (no trace, no simulator).
int run_why_observations(const WhyArgs& a) {
  // The first positional is the agent here; the second (if any) must be the same agent.
  WhyArgs b = a;
  b.agent_positional = a.trace;
  if (!a.agent_positional.empty() && a.agent_positional != a.trace)
    throw ConfigError("why --observations: give one AGENT (found " + a.trace + " and " +
                      a.agent_positional + ")");
  const std::string agent_path = why_agent_path(b);
  const ObservationTable table = read_observation_csv(a.observations);
  const tpg::Agent agent = load_agent_for_observations(agent_path, table.width);
  const EpisodeTrace trace = trace_observations(agent, table, a.root);
  if (trace.steps.empty()) throw ConfigError(a.observations + ": no observation row");
  std::size_t row = 0;
  if (a.row >= 0) {
    row = static_cast<std::size_t>(a.row);
  } else {
    const std::vector<FragileStep> fragile = fragile_steps(trace, 1);
    if (!fragile.empty()) row = fragile.front().step;
  }
  if (row >= trace.steps.size())
    throw ConfigError("--row: " + std::to_string(row) + " is beyond " + a.observations + " (" +
                      std::to_string(trace.steps.size()) + " rows, 0 to " +
                      std::to_string(trace.steps.size() - 1) + ")");
  return explain_and_print(a, &agent, trace, row);
}

std::string ppo_why_text(const EpisodeTrace& t, std::size_t step, const PpoAttribution& a,
                         const PpoAnswer& answer, const std::vector<PpoFragileStep>& fragile) {
  const TraceStep& s = t.steps[step];
  const InputNames names = trace_input_names(t);
  std::ostringstream out;
  out << answer.text << "\n\n";
  out << "step " << step << " of " << t.steps.size() << " (seed " << t.seed << ", PPO model): t "
      << num(s.time) << " s, UAV at (" << num(s.x) << ", " << num(s.y) << ")\n";
  out << "action " << s.action_id << " \"" << s.action_label << "\", runner-up " << a.runner_up
      << "; logit margin F(x) = " << num(a.value) << ", F(baseline) = " << num(a.value_baseline)
      << "\n";
  out << "attribution of " << kPpoAttributedQuantity << "\n";
  out << "Integrated Gradients: "
      << (a.ig_exact ? "exact over " + std::to_string(a.ig_regions) + " linear regions"
                     : std::to_string(a.ig_points) + " points")
      << ", completeness error " << num(a.ig_completeness_error) << " (tolerance "
      << num(a.ig_tolerance) << ", " << (a.ig_within_tolerance ? "met" : "NOT met") << ")\n";
  if (a.has_shapley)
    out << "Shapley values: " << a.permutations << " antithetic permutations over " << a.players
        << " beams not at 1.0 (seed " << a.sampling_seed << ")\n";
  out << "beams (value, distance, IG" << (a.has_shapley ? ", Shapley +- standard error" : "")
      << "), largest |IG| first:\n";
  std::vector<std::size_t> order(a.integrated_gradients.size());
  for (std::size_t b = 0; b < order.size(); ++b) order[b] = b;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return std::abs(a.integrated_gradients[x]) > std::abs(a.integrated_gradients[y]);
  });
  for (std::size_t b : order) {
    if (a.integrated_gradients[b] == 0 && (!a.has_shapley || a.shapley[b] == 0)) continue;
    out << "  " << names.label(b) << ": " << num(t.observation(step)[b]) << " ("
        << num(t.distance(step)[b]) << " m), IG " << num(a.integrated_gradients[b]);
    if (a.has_shapley)
      out << ", Shapley " << num(a.shapley[b]) << " +- " << num(a.shapley_stderr[b]);
    out << "\n";
  }
  out << "beams at 1.0 (nothing in range) get exactly 0 from both methods\n";
  out << "most fragile steps (smallest logit margin):\n";
  for (const PpoFragileStep& f : fragile)
    out << "  step " << f.step << ": margin " << num(f.margin) << ", action " << f.action_id
        << " \"" << f.action_label << "\"\n";
  return out.str();
}

int run_why_ppo(const WhyArgs& a, const EpisodeTrace& trace, const std::string& model_path) {
  if (model_path.empty())
    throw ConfigError(a.trace + ": a PPO trace; give its model to explain a step");
  if (a.fidelity) throw ConfigError("why --fidelity: TPG traces only");
  if (!ppo::is_model_file(model_path))
    throw ConfigError(model_path + ": " + a.trace + " is a PPO trace; give its PPO model");
  const ppo::PpoModel model = ppo::load_model(model_path);
  const std::string hash = ppo_model_hash(model);
  if (hash != trace.agent_hash)
    throw ConfigError(model_path + ": model hash " + hash + " is not the trace's (" +
                      trace.agent_hash + ")");
  if (trace.steps.empty()) throw ConfigError(a.trace + ": the trace has no step");
  const std::vector<PpoFragileStep> fragile = ppo_fragile_steps(trace, a.fragile);
  std::size_t step = fragile.empty() ? 0 : fragile.front().step;
  if (a.step >= 0) step = static_cast<std::size_t>(a.step);
  if (step >= trace.steps.size())
    throw ConfigError("step " + std::to_string(step) + " does not exist: the trace has " +
                      std::to_string(trace.steps.size()) + " steps");
  PpoPolicyProbe probe(model);
  const PpoAttribution attribution =
      attribute_ppo(probe, trace.observation(step).data(), {},
                    hash_seq({trace.seed, static_cast<std::uint64_t>(step)}));
  if (attribution.action != trace.steps[step].action_id)
    throw ConfigError(a.trace + ": the model does not choose the recorded action at step " +
                      std::to_string(step) + " (try trace --verify)");
  const PpoAnswer answer = ppo_answer(trace, step, attribution, trace_input_names(trace));
  const std::string json =
      ppo_why_to_json(trace, step, attribution, answer, fragile).dump(1) + "\n";
  if (!a.output.empty()) write_file_atomic(a.output, json);
  std::cout << (a.json ? json : ppo_why_text(trace, step, attribution, answer, fragile));
  return kOk;
}

int run_why(const WhyArgs& a) {
  refuse_output_over_input(a.output, {a.trace, a.agent_positional, a.agent_option, a.observations});
  if (!a.observations.empty()) return run_why_observations(a);
  if (a.row >= 0)
    throw ConfigError("why --row needs --observations OBS.csv (use --step for a trace)");
  const EpisodeTrace trace = load_trace(a.trace);
  const std::string agent_path = why_agent_path(a);
  if (trace.policy == TracePolicy::kPpo) return run_why_ppo(a, trace, agent_path);
  if (!agent_path.empty() && ppo::is_model_file(agent_path))
    throw ConfigError(agent_path + ": a PPO model, but " + a.trace + " is a TPG agent's trace");
  std::unique_ptr<tpg::Agent> agent;
  if (!agent_path.empty())
    agent = std::make_unique<tpg::Agent>(load_trace_agent(agent_path, trace));
  if (trace.steps.empty()) throw ConfigError(a.trace + ": the trace has no step");
  std::size_t step = 0;
  if (a.step >= 0) {
    step = static_cast<std::size_t>(a.step);
  } else {
    const std::vector<FragileStep> fragile = fragile_steps(trace, 1);
    if (!fragile.empty()) step = fragile.front().step;
  }
  return explain_and_print(a, agent.get(), trace, step);
}

void register_explain_commands(CLI::App& app, Registry& registry) {
  auto trace_args = std::make_shared<TraceArgs>();
  CLI::App* trace =
      registry.add(app, "trace", "Record one episode's decisions (or --verify a trace)",
                   [trace_args] { return run_trace(*trace_args); });
  trace->add_option("agent", trace_args->agent,
                    "Agent (.json, or a GEGELATI .dot file), or a PPO model (.json)");
  trace->add_option("--env", trace_args->env, "Environment config (JSON)");
  trace->add_option("--seed", trace_args->seed, "Forest seed")->check(integer_in(0));
  trace->add_option("--root", trace_args->root, "Root index (default 0)")
      ->check(integer_in(0, 2147483647));
  trace->add_option("-o,--output", trace_args->output, "Trace file to write");
  trace->add_option(
      "--verify", trace_args->verify,
      "Replay TRACE.json with AGENT: exit 0 if identical, 1 naming the first difference");

  auto stats_args = std::make_shared<StatsArgs>();
  CLI::App* stats = registry.add(app, "stats", "Usage statistics of one root over many episodes",
                                 [stats_args] { return run_stats(*stats_args); });
  stats->add_option("agent", stats_args->agent, "Agent (.json, or a GEGELATI .dot file)")
      ->required();
  stats->add_option("--env", stats_args->env, "Environment config (JSON)")->required();
  stats->add_option("--seeds", stats_args->seeds, "Forest seeds A..B, inclusive (default 0..99)");
  stats->add_option("--root", stats_args->root, "Root index (default 0)")
      ->check(integer_in(0, 2147483647));
  stats->add_flag("--json", stats_args->json, "Print the JSON document instead of text");
  stats->add_flag("--no-importance", stats_args->no_importance,
                  "Leave out the global beam importance (Shapley values of every decision)");
  stats->add_option("-o,--output", stats_args->output, "Also write the JSON document to FILE");

  auto why_args = std::make_shared<WhyArgs>();
  CLI::App* why = registry.add(
      app, "why", "Explain one decision of a trace: path, beams, attribution, thresholds",
      [why_args] { return run_why(*why_args); });
  why->add_option("trace", why_args->trace,
                  "Trace file (from `trace`); with --observations, the AGENT")
      ->required();
  why->add_option("agent", why_args->agent_positional,
                  "The trace's agent (needed for attribution)");
  why->add_option("--observations", why_args->observations,
                  "OBS.csv: explain a decision on recorded observations of any environment "
                  "(one row per observation, no header); the first argument is then the AGENT");
  why->add_option("--row", why_args->row,
                  "With --observations: the row to explain (default: the most fragile)");
  why->add_option("--root", why_args->root, "With --observations: the root index (default 0)")
      ->check(integer_in(0, 2147483647));
  why->add_option("--agent", why_args->agent_option, "The trace's agent (same as the positional)");
  why->add_option("--step", why_args->step, "Step index (default: the most fragile step)")
      ->check(integer_in(0, 2147483647));
  why->add_option("--fragile", why_args->fragile, "How many fragile steps to list (default 10)");
  why->add_flag("--fidelity", why_args->fidelity, "Also run the fidelity check over the episode");
  why->add_flag("--json", why_args->json, "Print the JSON document instead of text");
  why->add_option("-o,--output", why_args->output, "Also write the JSON document to FILE");
}

const CommandRegistrar kExplainCommands(40, register_explain_commands);

}  // namespace
}  // namespace tpgx::cli
