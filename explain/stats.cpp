#include "explain/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/forest/env.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/util/json_config.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"

namespace tpgx::explain {
namespace {

using ojson = nlohmann::ordered_json;
constexpr double kStatsInf = std::numeric_limits<double>::infinity();

// Counts through tpg::decide's observer hooks; keeps every margin for the distributions.
class StatsRecorder : public NullRecorder {
 public:
  StatsRecorder(const tpg::CompiledAgent& agent, UsageStats& stats)
      : agent_(agent), stats_(stats) {}

  void before_decision(const env::Episode& /*env*/) { smallest_margin_ = kStatsInf; }
  void on_team(std::uint32_t team) {
    ++stats_.team_visits[team];
    top_ = TopTwoBids{};
  }
  void on_program(std::uint32_t program, double /*raw_bid*/) {
    ++stats_.program_executions[program];
    count_reads(program, stats_.beam_reads_by_execution);
  }
  void on_edge(std::uint32_t /*team*/, std::uint32_t /*edge*/, double raw_bid) {
    top_.add(tpg::ranked_bid(raw_bid));
  }
  void on_winner(std::uint32_t /*team*/, std::uint32_t edge) {
    ++stats_.edge_wins[edge];
    count_reads(agent_.edges[edge].program, stats_.beam_reads_by_win);
    const double margin = top_.margin();
    visit_margins.push_back(margin);
    smallest_margin_ = std::min(smallest_margin_, margin);
  }
  void after_step(const env::Episode& /*env*/, const tpg::Decision& decision) {
    ++stats_.decisions;
    if (stats_.path_length_histogram.size() <= decision.path_length)
      stats_.path_length_histogram.resize(decision.path_length + 1, 0);
    ++stats_.path_length_histogram[decision.path_length];
    if (decision.path_length > 1) decision_margins.push_back(smallest_margin_);
  }

  std::vector<double> visit_margins, decision_margins;

 private:
  void count_reads(std::uint32_t program, std::vector<std::uint64_t>& counts) const {
    const tpg::ExecProgram& p = agent_.programs[program];
    for (std::uint32_t r = p.first_read; r < p.first_read + p.read_count; ++r)
      ++counts[agent_.read_pool[r]];
  }

  const tpg::CompiledAgent& agent_;
  UsageStats& stats_;
  TopTwoBids top_;
  double smallest_margin_ = kStatsInf;
};

std::size_t histogram_bin(double v) {
  if (v == 0) return 0;
  if (std::isinf(v)) return 14;
  if (v > 1e5) return 13;
  if (v <= 1e-6) return 1;
  // (1e(k-1), 1e k] -> bin k + 7 for k = -5..5
  const int k = static_cast<int>(std::ceil(std::log10(v) - 1e-12));
  return static_cast<std::size_t>(std::clamp(k + 7, 2, 12));
}

ojson id_list(const std::vector<std::uint32_t>& ids) { return ojson(ids); }

}  // namespace

nlohmann::ordered_json distribution_to_json(const Distribution& d) {
  static const char* const kNames[] = {"min", "p05", "p25", "median", "p75", "p95", "max"};
  ojson q = ojson::object();
  for (std::size_t i = 0; i < d.quantiles.size(); ++i)
    q[kNames[i]] = d.count ? json_double<ojson>(d.quantiles[i]) : ojson(nullptr);
  ojson h = ojson::array();
  for (std::size_t b = 0; b < d.histogram.size(); ++b)
    h.push_back(ojson{{"bin", histogram_bin_label(b)}, {"count", d.histogram[b]}});
  return ojson{{"count", d.count},
               {"zeros", d.zero_count},
               {"infinite", d.infinite_count},
               {"quantiles", std::move(q)},
               {"histogram", std::move(h)}};
}

Distribution summarise(std::vector<double> values) {
  Distribution d;
  std::sort(values.begin(), values.end());
  d.count = values.size();
  for (double v : values) {
    d.zero_count += v == 0;
    d.infinite_count += std::isinf(v);
    ++d.histogram[histogram_bin(v)];
  }
  if (!values.empty())
    for (std::size_t i = 0; i < kQuantileLevels.size(); ++i) {
      // Nearest rank: the smallest value with at least q of the values at or below it.
      const double rank = std::ceil(kQuantileLevels[i] * static_cast<double>(values.size()));
      const std::size_t index = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
      d.quantiles[i] = values[std::min(index, values.size() - 1)];
    }
  return d;
}

std::string histogram_bin_label(std::size_t bin) {
  if (bin == 0) return "0";
  if (bin == 1) return "(0, 1e-06]";
  if (bin == 13) return "(1e+05, inf)";
  if (bin == 14) return "inf";
  // (1e(k-1), 1e k] for k = bin - 7, printed as "(1e-03, 1e-02]" and "(1, 1e+01]".
  const int k = static_cast<int>(bin) - 7;
  auto decade = [](int e, char* out, std::size_t size) {
    if (e == 0)
      std::snprintf(out, size, "1");
    else
      std::snprintf(out, size, "1e%c%02d", e < 0 ? '-' : '+', std::abs(e));
  };
  char low[16], high[16], label[40];
  decade(k - 1, low, sizeof low);
  decade(k, high, sizeof high);
  std::snprintf(label, sizeof label, "(%s, %s]", low, high);
  return label;
}

std::vector<std::uint32_t> UsageStats::never_visited_teams() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t t = 0; t < team_visits.size(); ++t)
    if (structure.reachable[t] && team_visits[t] == 0) out.push_back(t);
  return out;
}

std::vector<std::uint32_t> UsageStats::never_winning_edges() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t e = 0; e < edge_wins.size(); ++e)
    if (structure.reachable[edge_team[e]] && edge_wins[e] == 0) out.push_back(e);
  return out;
}

std::vector<std::uint32_t> UsageStats::never_executed_programs(const tpg::Agent& agent) const {
  std::vector<char> candidate(agent.programs.size(), 0);
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t)
    if (structure.reachable[t])
      for (const tpg::Edge& e : agent.teams[t].edges) candidate[e.program] = 1;
  std::vector<std::uint32_t> out;
  for (std::uint32_t p = 0; p < agent.programs.size(); ++p)
    if (candidate[p] && program_executions[p] == 0) out.push_back(p);
  return out;
}

UsageStats collect_stats(const tpg::Agent& agent, const env::EnvConfig& config, SeedRange seeds,
                         std::uint32_t root) {
  check_agent_fits(agent, config);
  UsageStats s;
  s.agent_hash = tpg::agent_hash(agent);
  s.config = config;
  s.seeds = seeds;
  s.root = root;
  s.root_vertex = root_vertex(agent, root);
  s.structure = analyse_structure(agent, s.root_vertex);
  const tpg::CompiledAgent compiled = tpg::compile_agent(agent);
  s.team_visits.assign(agent.teams.size(), 0);
  s.edge_wins.assign(compiled.edges.size(), 0);
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    s.edge_first.push_back(compiled.teams[t].first_edge);
    s.edge_team.insert(s.edge_team.end(), compiled.teams[t].edge_count, t);
  }
  s.program_executions.assign(agent.programs.size(), 0);
  s.beam_reads_by_execution.assign(agent.observation_size, 0);
  s.beam_reads_by_win.assign(agent.observation_size, 0);

  tpg::DecisionState state(compiled);
  StatsRecorder recorder(compiled, s);
  env::with_episode(config, [&](auto& env) {
    for (std::uint64_t seed = seeds.first;; ++seed) {
      const Outcome outcome = play_episode(compiled, state, env, seed, s.root_vertex, recorder);
      ++s.outcomes[static_cast<std::size_t>(outcome)];
      ++s.episodes;
      if (seed == seeds.last) break;
    }
  });
  s.visit_margin = summarise(std::move(recorder.visit_margins));
  s.decision_margin = summarise(std::move(recorder.decision_margins));
  return s;
}

nlohmann::ordered_json stats_to_json(const tpg::Agent& agent, const UsageStats& s) {
  ojson j = document_header(kStatsFormatName, kStatsFormatVersion, s.agent_hash);
  j["env"] = ojson(env::env_config_to_json(s.config));
  j["root"] = s.root;
  j["root_vertex"] = vertex_name(s.root_vertex);
  j["seeds"] = ojson{{"first", s.seeds.first}, {"last", s.seeds.last}};
  j["episodes"] = s.episodes;
  j["decisions"] = s.decisions;
  ojson outcomes = ojson::object();
  for (forest::Outcome o :
       {forest::Outcome::Collision, forest::Outcome::Goal, forest::Outcome::Truncated})
    outcomes[forest::outcome_name(o)] = s.outcomes[static_cast<std::size_t>(o)];
  j["outcomes"] = std::move(outcomes);
  j["structure"] = ojson{{"max_team_depth", s.structure.max_team_depth},
                         {"dominator_teams", id_list(s.structure.dominator_teams)},
                         {"unreachable_teams", id_list(s.structure.unreachable_teams)}};

  ojson teams = ojson::array();
  for (std::uint32_t t = 0; t < agent.teams.size(); ++t) {
    ojson team{{"team", t},
               {"reachable", static_cast<bool>(s.structure.reachable[t])},
               {"visits", s.team_visits[t]}};
    team["depth"] =
        s.structure.depth[t] == kUnreachable ? ojson(nullptr) : ojson(s.structure.depth[t]);
    const int idom = s.structure.immediate_dominator[t];
    team["immediate_dominator"] = idom == kUnreachable ? ojson(nullptr) : ojson(idom);
    teams.push_back(std::move(team));
  }
  j["teams"] = std::move(teams);

  ojson edges = ojson::array();
  for (std::uint32_t e = 0; e < s.edge_wins.size(); ++e) {
    const std::uint32_t t = s.edge_team[e], k = e - s.edge_first[t];
    const tpg::Edge& edge = agent.teams[t].edges[k];
    edges.push_back(ojson{{"team", t},
                          {"edge", k},
                          {"program", edge.program},
                          {"destination", vertex_name(edge.destination)},
                          {"wins", s.edge_wins[e]}});
  }
  j["edges"] = std::move(edges);

  ojson programs = ojson::array();
  for (std::uint32_t p = 0; p < agent.programs.size(); ++p) {
    const tpg::ProgramAnalysis a = tpg::analyse_program(agent, agent.programs[p]);
    programs.push_back(ojson{{"program", p},
                             {"executions", s.program_executions[p]},
                             {"effective_lines", a.effective_count},
                             {"lines", agent.programs[p].lines.size()},
                             {"read_set", a.read_set}});
  }
  j["programs"] = std::move(programs);

  const double decisions = static_cast<double>(std::max<std::uint64_t>(s.decisions, 1));
  ojson beams = ojson::array();
  for (std::uint32_t b = 0; b < s.beam_reads_by_execution.size(); ++b)
    beams.push_back(
        ojson{{"beam", b},
              {"reads_by_execution", s.beam_reads_by_execution[b]},
              {"reads_by_win", s.beam_reads_by_win[b]},
              {"execution_reads_per_decision", s.beam_reads_by_execution[b] / decisions},
              {"win_reads_per_decision", s.beam_reads_by_win[b] / decisions}});
  j["beams"] = std::move(beams);

  j["never_visited_teams"] = id_list(s.never_visited_teams());
  ojson never_won = ojson::array();
  for (std::uint32_t e : s.never_winning_edges())
    never_won.push_back(
        ojson{{"team", s.edge_team[e]}, {"edge", e - s.edge_first[s.edge_team[e]]}});
  j["never_winning_edges"] = std::move(never_won);
  j["never_executed_programs"] = id_list(s.never_executed_programs(agent));

  ojson lengths = ojson::object();
  double total = 0;
  for (std::size_t k = 0; k < s.path_length_histogram.size(); ++k) {
    if (!s.path_length_histogram[k]) continue;
    lengths[std::to_string(k)] = s.path_length_histogram[k];
    total += static_cast<double>(k * s.path_length_histogram[k]);
  }
  j["path_length"] = ojson{{"histogram", std::move(lengths)}, {"mean", total / decisions}};
  j["visit_margin"] = distribution_to_json(s.visit_margin);
  j["decision_margin"] = distribution_to_json(s.decision_margin);
  j["importance"] = s.importance ? importance_json(*s.importance) : ojson(nullptr);
  return j;
}

}  // namespace tpgx::explain
