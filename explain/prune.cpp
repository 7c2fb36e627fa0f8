#include "explain/prune.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "core/env/episode.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/program_analysis.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"
#include "explain/interval_bounds.hpp"
#include "explain/json_values.hpp"

namespace tpgx::explain {

using tpg::Agent;
using tpg::VertexRef;

namespace {

std::set<std::uint16_t> beams_read(const Agent& a) {
  std::set<std::uint16_t> beams;
  for (const tpg::Program& p : a.programs)
    for (std::uint16_t b : tpg::analyse_program(a, p).read_set) beams.insert(b);
  return beams;
}

// What any root reaches; unused programs and action vertices go too.
Agent reachable(const Agent& a) { return tpg::extract_reachable(a, a.roots); }

Agent strip_introns(const Agent& a) {
  Agent out = a;
  for (tpg::Program& p : out.programs) {
    const tpg::ProgramAnalysis an = tpg::analyse_program(a, p);
    std::vector<tpg::Line> kept;
    for (std::size_t l = 0; l < p.lines.size(); ++l)
      if (an.effective[l]) kept.push_back(p.lines[l]);
    p.lines = std::move(kept);
  }
  return out;
}

Agent remove_interval_losers(const Agent& a) { return remove_edges(a, interval_losers(a)); }

}  // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>> interval_losers(const Agent& a) {
  std::vector<BidInterval> bounds;
  bounds.reserve(a.programs.size());
  for (const tpg::Program& p : a.programs) bounds.push_back(program_bid_bounds(a, p));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> losers;
  for (std::uint32_t t = 0; t < a.teams.size(); ++t) {
    const auto& edges = a.teams[t].edges;
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
      const double hi_e = bounds[edges[e].program].ranked_hi();
      bool dominated = false;
      for (std::uint32_t f = 0; f < edges.size() && !dominated; ++f) {
        if (f == e) continue;
        const double lo_f = bounds[edges[f].program].ranked_lo();
        dominated = f > e ? lo_f >= hi_e : lo_f > hi_e;
      }
      if (dominated) losers.emplace_back(t, e);
    }
  }
  return losers;
}

namespace {

// A non-root team with one edge always follows it: its parents' edges can point past it.
Agent collapse_single_edge_teams(const Agent& a, std::size_t& collapsed) {
  Agent out = a;
  std::set<std::uint32_t> roots;
  for (VertexRef r : a.roots)
    if (r.is_team()) roots.insert(r.index);
  bool changed = true;
  std::set<std::uint32_t> gone;
  while (changed) {
    changed = false;
    for (tpg::Team& team : out.teams)
      for (tpg::Edge& e : team.edges) {
        while (e.destination.is_team() && !roots.count(e.destination.index) &&
               out.teams[e.destination.index].edges.size() == 1) {
          gone.insert(e.destination.index);
          e.destination = out.teams[e.destination.index].edges[0].destination;
          changed = true;
        }
      }
  }
  collapsed = gone.size();
  return out;
}

TierReport step_report(const std::string& name, const Agent& before, const Agent& after) {
  const AgentSize b = measure(before), a = measure(after);
  TierReport r;
  r.tier = name;
  r.removed_teams = b.teams - a.teams;
  r.removed_edges = b.edges - a.edges;
  r.removed_programs = b.programs - a.programs;
  r.removed_lines = b.lines - a.lines;
  const auto was = beams_read(before), now = beams_read(after);
  for (std::uint16_t beam : was)
    if (!now.count(beam)) r.beams_no_longer_read.push_back(beam);
  r.after = a;
  return r;
}

void apply(PruneResult& result, const std::string& name, Agent next) {
  result.tiers.push_back(step_report(name, result.agent, next));
  result.agent = std::move(next);
}

void exact_steps(PruneResult& r) {
  apply(r, "exact: unreachable teams and programs", reachable(r.agent));
  apply(r, "exact: intron lines", strip_introns(r.agent));
  apply(r, "exact: edges that can never win (interval bounds)",
        reachable(remove_interval_losers(r.agent)));
  std::size_t collapsed = 0;
  Agent next = reachable(collapse_single_edge_teams(r.agent, collapsed));
  apply(r, "exact: one-edge teams collapsed", std::move(next));
  r.tiers.back().collapsed_teams = collapsed;
}

void record_provenance(PruneResult& r, const Agent& source, const nlohmann::json& extra) {
  nlohmann::json tiers = nlohmann::json::array();
  for (const TierReport& t : r.tiers) tiers.push_back(t.tier);
  r.agent.provenance = {{"tool", "tpg-explain"},
                        {"method", "prune"},
                        {"source_agent_hash", tpg::agent_hash(source)},
                        {"tiers", tiers},
                        {"source_provenance", source.provenance}};
  for (auto it = extra.begin(); it != extra.end(); ++it) r.agent.provenance[it.key()] = it.value();
}

// Records the raw bids of the first visited team (the root) of a decision.
struct RootBids {
  std::vector<double>* out;
  bool first_team_done = false;
  std::uint32_t teams = 0;
  void on_team(std::uint32_t) { ++teams; }
  void on_program(std::uint32_t, double) {}
  void on_edge(std::uint32_t, std::uint32_t, double raw) {
    if (teams == 1) out->push_back(raw);
  }
  void on_winner(std::uint32_t, std::uint32_t) {}
};

}  // namespace

AgentSize measure(const Agent& a) {
  AgentSize s;
  s.teams = a.teams.size();
  for (const tpg::Team& t : a.teams) s.edges += t.edges.size();
  s.programs = a.programs.size();
  for (const tpg::Program& p : a.programs) {
    s.lines += p.lines.size();
    s.effective_lines += static_cast<std::size_t>(tpg::analyse_program(a, p).effective_count);
  }
  s.beams_read = beams_read(a).size();
  return s;
}

Agent remove_edges(const Agent& a,
                   const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  Agent out = a;
  std::set<std::pair<std::uint32_t, std::uint32_t>> doomed(edges.begin(), edges.end());
  for (std::uint32_t t = 0; t < out.teams.size(); ++t) {
    std::vector<tpg::Edge> kept;
    for (std::uint32_t e = 0; e < a.teams[t].edges.size(); ++e)
      if (!doomed.count({t, e})) kept.push_back(a.teams[t].edges[e]);
    out.teams[t].edges = std::move(kept);
  }
  // Teams left without edges were never visited; drop them and every edge that led to them.
  bool changed = true;
  std::set<std::uint32_t> empty;
  while (changed) {
    changed = false;
    for (std::uint32_t t = 0; t < out.teams.size(); ++t)
      if (out.teams[t].edges.empty() && empty.insert(t).second) changed = true;
    for (tpg::Team& team : out.teams) {
      const auto before = team.edges.size();
      std::erase_if(team.edges, [&](const tpg::Edge& e) {
        return e.destination.is_team() && empty.count(e.destination.index);
      });
      changed = changed || team.edges.size() != before;
    }
  }
  std::vector<VertexRef> roots;
  for (VertexRef r : out.roots)
    if (!(r.is_team() && empty.count(r.index))) roots.push_back(r);
  out.roots = roots;
  return tpg::extract_reachable(out, out.roots);
}

PruneResult prune_exact(const Agent& agent) {
  PruneResult r;
  r.before = measure(agent);
  r.agent = agent;
  exact_steps(r);
  tpg::validate_agent(r.agent);
  record_provenance(r, agent, nlohmann::json::object());
  return r;
}

Verification verify_same_decisions(const Agent& original, std::uint32_t original_root,
                                   const Agent& pruned, std::uint32_t pruned_root,
                                   const env::EnvConfig& config, SeedRange verify) {
  const tpg::CompiledAgent a = tpg::compile_agent(original), b = tpg::compile_agent(pruned);
  tpg::DecisionState sa(a), sb(b);
  Verification v;
  v.seeds = verify;
  const std::unique_ptr<env::Episode> episode = env::make_episode(config);
  env::Episode& env = *episode;
  for (std::uint64_t seed = verify.first; seed <= verify.last; ++seed) {
    env.reset(seed);
    ++v.episodes;
    while (!env.done()) {
      const tpg::Decision da = tpg::decide(a, sa, original.roots[original_root], env.observation());
      const tpg::Decision db = tpg::decide(b, sb, pruned.roots[pruned_root], env.observation());
      ++v.steps;
      if (da.action_id != db.action_id) {
        Divergence d;
        d.seed = seed;
        d.step = static_cast<std::uint32_t>(env.steps());
        d.original_action = da.action_id;
        d.pruned_action = db.action_id;
        d.team = original.roots[original_root].index;
        RootBids ra{&d.original_bids}, rb{&d.pruned_bids};
        tpg::decide(a, sa, original.roots[original_root], env.observation(), ra);
        tpg::decide(b, sb, pruned.roots[pruned_root], env.observation(), rb);
        v.divergence = d;
        return v;
      }
      env.step(da.action_id);
    }
    if (seed == verify.last) break;  // no overflow at UINT64_MAX
  }
  return v;
}

PruneResult prune_verified(const Agent& agent, const env::EnvConfig& config, SeedRange corpus,
                           SeedRange verify, std::uint32_t root) {
  if (root >= agent.roots.size())
    throw ConfigError("--root: " + std::to_string(root) + " does not exist (the agent has " +
                      std::to_string(agent.roots.size()) + " roots)");
  PruneResult r;
  r.before = measure(agent);
  r.agent = tpg::extract_policy(agent, agent.roots[root]);
  r.tiers.push_back(step_report("exact: policy of root " + std::to_string(root), agent, r.agent));
  exact_steps(r);
  if (r.agent.roots[0].is_team()) {
    const UsageStats stats = collect_stats(r.agent, config, corpus, 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> never;
    for (std::uint32_t edge : stats.never_winning_edges()) {
      const std::uint32_t team = stats.edge_team[edge];
      never.emplace_back(team, edge - stats.edge_first[team]);
    }
    apply(r, "verified: edges that never won on the corpus", remove_edges(r.agent, never));
    std::size_t collapsed = 0;
    Agent next = reachable(collapse_single_edge_teams(r.agent, collapsed));
    apply(r, "exact: one-edge teams collapsed", std::move(next));
    r.tiers.back().collapsed_teams = collapsed;
  }
  tpg::validate_agent(r.agent);
  r.verification = verify_same_decisions(agent, root, r.agent, 0, config, verify);
  record_provenance(r, agent,
                    {{"corpus_seeds", {corpus.first, corpus.last}},
                     {"verify_seeds", {verify.first, verify.last}},
                     {"verified_identical", !r.verification->divergence.has_value()},
                     {"environment", env::env_config_to_json(config)}});
  return r;
}

namespace {
nlohmann::ordered_json size_json(const AgentSize& s) {
  return {{"teams", s.teams},
          {"edges", s.edges},
          {"programs", s.programs},
          {"lines", s.lines},
          {"effective_lines", s.effective_lines},
          {"beams_read", s.beams_read}};
}
}  // namespace

nlohmann::ordered_json prune_report_json(const PruneResult& r, const std::string& source_hash) {
  nlohmann::ordered_json doc;
  doc["format"] = "tpg-explain-prune-report";
  doc["version"] = 1;
  doc["source_agent_hash"] = source_hash;
  doc["pruned_agent_hash"] = tpg::agent_hash(r.agent);
  doc["before"] = size_json(r.before);
  doc["after"] = size_json(measure(r.agent));
  nlohmann::ordered_json tiers = nlohmann::ordered_json::array();
  for (const TierReport& t : r.tiers)
    tiers.push_back({{"step", t.tier},
                     {"removed_teams", t.removed_teams},
                     {"removed_edges", t.removed_edges},
                     {"removed_programs", t.removed_programs},
                     {"removed_lines", t.removed_lines},
                     {"collapsed_teams", t.collapsed_teams},
                     {"beams_no_longer_read", t.beams_no_longer_read},
                     {"after", size_json(t.after)}});
  doc["steps"] = tiers;
  if (r.verification) {
    const Verification& v = *r.verification;
    nlohmann::ordered_json vj = {{"seeds", {v.seeds.first, v.seeds.last}},
                                 {"episodes", v.episodes},
                                 {"steps", v.steps},
                                 {"identical", !v.divergence.has_value()}};
    if (v.divergence) {
      const Divergence& d = *v.divergence;
      nlohmann::ordered_json ob = nlohmann::ordered_json::array(),
                             pb = nlohmann::ordered_json::array();
      for (double x : d.original_bids) ob.push_back(json_double<nlohmann::ordered_json>(x));
      for (double x : d.pruned_bids) pb.push_back(json_double<nlohmann::ordered_json>(x));
      vj["first_divergence"] = {{"seed", d.seed},
                                {"step", d.step},
                                {"team", d.team},
                                {"original_action", d.original_action},
                                {"pruned_action", d.pruned_action},
                                {"original_root_bids", ob},
                                {"pruned_root_bids", pb}};
    }
    doc["verification"] = vj;
  }
  return doc;
}

std::string prune_report_text(const PruneResult& r) {
  std::ostringstream out;
  auto size = [&](const AgentSize& s) {
    out << s.teams << " teams, " << s.edges << " edges, " << s.programs << " programs, " << s.lines
        << " lines (" << s.effective_lines << " effective), " << s.beams_read << " beams read";
  };
  out << "before: ";
  size(r.before);
  out << "\n";
  for (const TierReport& t : r.tiers) {
    out << "  " << t.tier << ": -" << t.removed_teams << " teams, -" << t.removed_edges
        << " edges, -" << t.removed_programs << " programs, -" << t.removed_lines << " lines";
    if (t.collapsed_teams) out << " (" << t.collapsed_teams << " teams collapsed)";
    if (!t.beams_no_longer_read.empty()) {
      out << "; beams no longer read:";
      for (std::uint16_t b : t.beams_no_longer_read) out << " " << b;
    }
    out << "\n";
  }
  out << "after:  ";
  size(measure(r.agent));
  out << "\n";
  if (r.verification) {
    const Verification& v = *r.verification;
    if (!v.divergence) {
      out << "verification: identical on " << v.episodes << " episodes (" << v.steps
          << " steps, seeds " << v.seeds.first << ".." << v.seeds.last << ")\n";
    } else {
      const Divergence& d = *v.divergence;
      out << "verification FAILED: seed " << d.seed << ", step " << d.step << ": original action "
          << d.original_action << ", pruned action " << d.pruned_action << "; root team " << d.team
          << " bids original [";
      for (double x : d.original_bids) out << " " << format_double(x);
      out << " ] pruned [";
      for (double x : d.pruned_bids) out << " " << format_double(x);
      out << " ]\n";
    }
  }
  return out.str();
}

}  // namespace tpgx::explain
