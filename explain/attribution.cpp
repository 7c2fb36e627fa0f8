#include "explain/attribution.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/tpg/decision.hpp"
#include "core/tpg/interpreter.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "explain/answer.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"
#include "explain/program_formula.hpp"

namespace tpgx::explain {

const char* const kAttributedQuantity =
    "v(S) = min over the teams t of the recorded path of clamp(r(w_t) - max over t's other edges "
    "e of r(e), -1e6, 1e6), where w_t is the edge t chose, r is the ranked bid (NaN -> -inf; "
    "equal ranked bids give 0; a lone edge gives +1e6), and bids are computed with the read "
    "beams in S at their recorded values, the read beams outside S at 1.0 (nothing in range) and "
    "every other beam at its recorded value. v > 0: every recorded winner still wins outright.";

const char* const kUnreadBeamsStatement =
    "exactly 0: no program executed in this decision reads these beams, so no change to them "
    "can change any bid of the path, the path, or the action";

namespace {

using ojson = nlohmann::ordered_json;
constexpr double kAttributionInf = std::numeric_limits<double>::infinity();

struct PathRecorder : tpg::NullObserver {
  const tpg::CompiledAgent* agent = nullptr;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> path;
  void on_winner(std::uint32_t team, std::uint32_t edge) {
    path.emplace_back(team, edge - agent->teams[team].first_edge);
  }
};

// The nearest change of action from `same` (recorded action) toward `changed` (another action),
// to adjacent doubles (searched with `action_at`), then confirmed by re-running both ends with
// `confirm` (the engine).
template <class ActionAt, class Confirm>
Crossing bisect(ActionAt& action_at, Confirm& confirm, int original, double same, double changed) {
  for (int i = 0; i < 2200; ++i) {  // enough to reach adjacent doubles anywhere in [0, 1]
    const double mid = same + (changed - same) / 2;
    if (mid == same || mid == changed) break;
    if (action_at(mid).action_id == original)
      same = mid;
    else
      changed = mid;
  }
  Crossing c;
  const tpg::Decision at = confirm(changed);
  const tpg::Decision before = confirm(same);
  if (at.action_id != original && before.action_id == original) {
    c.found = true;
    c.threshold = changed;
    c.before = same;
    c.new_action_id = at.action_id;
    c.new_action_vertex = at.action_vertex;
  }
  return c;
}

ojson crossing_json(const tpg::Agent* agent, const char* direction, const Crossing& c) {
  ojson j{{"direction", direction},
          {"threshold", json_double<ojson>(c.threshold)},
          {"before", json_double<ojson>(c.before)},
          {"new_action", c.new_action_id},
          {"new_action_vertex", c.new_action_vertex}};
  if (agent) j["new_action_label"] = c.new_action_label;
  j["confirmed"] = true;
  return j;
}

}  // namespace

std::uint64_t attribution_stream(const EpisodeTrace& trace, std::size_t step) {
  return hash_seq({trace.seed, trace.root, static_cast<std::uint64_t>(step)});
}

StepProbe::StepProbe(const tpg::CompiledAgent& agent, const EpisodeTrace& trace, std::size_t step)
    : agent_(agent), root_(trace.root_vertex), state_(agent) {
  if (step >= trace.steps.size())
    throw ConfigError("step " + std::to_string(step) + " does not exist: the trace has " +
                      std::to_string(trace.steps.size()) + " steps");
  if (trace.observation_size != agent.observation_size)
    throw ConfigError("the trace has " + std::to_string(trace.observation_size) +
                      " observation values per step but the agent reads " +
                      std::to_string(agent.observation_size));
  const auto obs = trace.observation(step);
  observation_.assign(obs.begin(), obs.end());
  read_beams_ = trace.read_beams(step);
  for (const TeamVisit& v : trace.path(step)) path_.push_back({v.team, v.winner});
  action_id_ = trace.steps[step].action_id;

  PathRecorder recorder;
  recorder.agent = &agent;
  const bool root_exists =
      root_.is_team() ? root_.index < agent.teams.size() : root_.index < agent.action_ids.size();
  bool same = root_exists;
  if (root_exists) {
    const tpg::Decision d = tpg::decide(agent_, state_, root_, observation_.data(), recorder);
    same = d.action_id == action_id_ && recorder.path.size() == path_.size();
    for (std::size_t i = 0; same && i < path_.size(); ++i)
      same = recorder.path[i].first == path_[i].team && recorder.path[i].second == path_[i].winner;
  }
  if (!same)
    throw ConfigError("trace step " + std::to_string(step) +
                      ": the agent does not make the recorded decision on the recorded "
                      "observation (is it the trace's agent? try trace --verify)");
}

tpg::Decision StepProbe::decide(const double* observation) {
  return tpg::decide(agent_, state_, root_, observation);
}

namespace {

// One team's clamped margin of its recorded winner from each edge's ranked bid (`ranked(k, edge)`
// for its k-th edge), and the weakest over the recorded path: path_margin's rule, shared.
template <class RankedBid>
double team_margin(const tpg::CompiledAgent& agent, const StepProbe::Choice& choice,
                   RankedBid&& ranked) {
  const tpg::ExecTeam& team = agent.teams[choice.team];
  double chosen = -kAttributionInf, other = -kAttributionInf;
  for (std::uint32_t k = 0; k < team.edge_count; ++k) {
    const double r = ranked(k, team.first_edge + k);
    if (k == choice.winner)
      chosen = r;
    else
      other = std::max(other, r);
  }
  const double margin = team.edge_count > 1 ? margin_between(chosen, other) : kAttributionInf;
  return std::clamp(margin, -kMarginClamp, kMarginClamp);
}

template <class RankedBid>
double weakest_margin(const tpg::CompiledAgent& agent, const std::vector<StepProbe::Choice>& path,
                      RankedBid&& ranked) {
  if (path.empty()) return 0;
  double v = kMarginClamp;
  for (const StepProbe::Choice& choice : path) v = std::min(v, team_margin(agent, choice, ranked));
  return v;
}

constexpr std::size_t kMaxCachedPlayers = 16;  // per program: 2^16 remembered bids at most

}  // namespace

double StepProbe::path_margin(const double* observation) {
  if (path_.empty()) return 0;
  state_.begin_decision(observation);
  tpg::NullObserver none;
  return weakest_margin(agent_, path_, [&](std::uint32_t /*k*/, std::uint32_t edge) {
    return tpg::ranked_bid(state_.bid(agent_, agent_.edges[edge].program, none));
  });
}

void CoalitionMargin::Subset::reserve_cache() {
  if (players.size() > kMaxCachedPlayers) return;
  values.assign(std::size_t{1} << players.size(), 0.0);
  known.assign(values.size(), 0);
}

std::size_t CoalitionMargin::Subset::key(const std::vector<char>& on) const {
  std::size_t k = 0;
  for (std::size_t j = 0; j < players.size() && j < kMaxCachedPlayers; ++j)
    k |= static_cast<std::size_t>(on[players[j]] != 0) << j;
  return k;
}

CoalitionMargin::CoalitionMargin(const StepProbe& probe, const std::vector<std::uint16_t>& players)
    : agent_(probe.agent()),
      players_(players),
      observation_(probe.observation()),
      original_(probe.observation()),
      memory_(tpg::make_memory(probe.agent())),
      teams_of_player_(players.size()) {
  std::vector<int> player_of(observation_.size(), -1);
  for (std::size_t i = 0; i < players_.size(); ++i) player_of[players_[i]] = static_cast<int>(i);
  std::vector<int> entry_of(agent_.programs.size(), -1);
  for (const StepProbe::Choice& choice : probe.path()) {
    TeamMargin team;
    team.team = choice.team;
    team.winner = choice.winner;
    const tpg::ExecTeam& code = agent_.teams[choice.team];
    std::vector<char> reads(players_.size(), 0);
    for (std::uint32_t e = code.first_edge; e < code.first_edge + code.edge_count; ++e) {
      const std::uint32_t program = agent_.edges[e].program;
      if (entry_of[program] < 0) {
        entry_of[program] = static_cast<int>(programs_.size());
        ProgramBids p;
        p.program = program;
        const tpg::ExecProgram& run = agent_.programs[program];
        for (std::uint32_t r = run.first_read; r < run.first_read + run.read_count; ++r)
          if (player_of[agent_.read_pool[r]] >= 0)
            p.players.push_back(static_cast<std::uint32_t>(player_of[agent_.read_pool[r]]));
        p.reserve_cache();
        programs_.push_back(std::move(p));
      }
      team.edge_programs.push_back(static_cast<std::uint32_t>(entry_of[program]));
      for (std::uint32_t i : programs_[static_cast<std::size_t>(entry_of[program])].players)
        reads[i] = 1;
    }
    for (std::uint32_t i = 0; i < players_.size(); ++i)
      if (reads[i]) {
        team.players.push_back(i);
        teams_of_player_[i].push_back(static_cast<std::uint32_t>(teams_.size()));
      }
    team.reserve_cache();
    teams_.push_back(std::move(team));
  }
  team_values_.assign(teams_.size(), 0.0);
}

double CoalitionMargin::bid(ProgramBids& p, const std::vector<char>& on) {
  const std::size_t key = p.key(on);
  if (!p.known.empty() && p.known[key]) return p.values[key];
  for (std::uint32_t i : p.players) {
    const std::uint16_t beam = players_[i];
    observation_[beam] = on[i] ? original_[beam] : kBeamBaseline;
  }
  const double raw =
      tpg::run_program(agent_, agent_.programs[p.program], memory_.data(), observation_.data());
  for (std::uint32_t i : p.players) observation_[players_[i]] = original_[players_[i]];
  if (!p.known.empty()) {
    p.values[key] = raw;
    p.known[key] = 1;
  }
  return raw;
}

// The team's clamped margin, by weakest_margin's rule for one team.
double CoalitionMargin::margin(TeamMargin& t, const std::vector<char>& on) {
  const std::size_t key = t.key(on);
  if (!t.known.empty() && t.known[key]) return t.values[key];
  const double value =
      team_margin(agent_, {t.team, t.winner}, [&](std::uint32_t k, std::uint32_t /*edge*/) {
        return tpg::ranked_bid(bid(programs_[t.edge_programs[k]], on));
      });
  if (!t.known.empty()) {
    t.values[key] = value;
    t.known[key] = 1;
  }
  return value;
}

double CoalitionMargin::smallest() const {
  if (teams_.empty()) return 0;  // the root is an action: path_margin's 0
  double v = kMarginClamp;
  for (double m : team_values_) v = std::min(v, m);
  return v;
}

double CoalitionMargin::operator()(const std::vector<char>& on) {
  for (std::size_t t = 0; t < teams_.size(); ++t) team_values_[t] = margin(teams_[t], on);
  return smallest();
}

double CoalitionMargin::start(const std::vector<char>& on) {
  on_ = on;
  return (*this)(on_);
}

double CoalitionMargin::switch_on(std::size_t player) {
  on_[player] = 1;
  for (std::uint32_t t : teams_of_player_[player]) team_values_[t] = margin(teams_[t], on_);
  return smallest();
}

Attribution attribute(StepProbe& probe, const AttributionOptions& options, std::uint64_t stream) {
  const std::vector<std::uint16_t>& read = probe.read_beams();
  const std::vector<double>& original = probe.observation();
  Attribution a;
  // A beam recorded at the baseline is a null player (in or out, the observation is the same):
  // its Shapley value is exactly 0 and leaving it out changes no other value.
  std::vector<std::uint16_t> beams;
  for (std::uint16_t b : read)
    if (original[b] != kBeamBaseline) beams.push_back(b);
  const std::size_t n = beams.size();
  CoalitionMargin v_of(probe, beams);
  std::vector<char> on(n, 1);
  a.value_all = v_of(on);
  std::fill(on.begin(), on.end(), 0);
  a.value_baseline = v_of(on);
  std::vector<double> phi(n, 0.0);

  if (n <= options.exact_cap) {
    // v of every coalition, then phi_i = sum over S without i of |S|!(n-|S|-1)!/n! (v(S+i) - v(S)).
    std::vector<double> v(std::size_t{1} << n);
    for (std::size_t mask = 0; mask < v.size(); ++mask) {
      for (std::size_t i = 0; i < n; ++i) on[i] = static_cast<char>((mask >> i) & 1);
      v[mask] = v_of(on);
    }
    std::vector<double> weight(n, 0.0);  // weight[s] = 1 / (n * C(n-1, s))
    for (std::size_t s = 0; s < n; ++s) {
      double choose = 1;
      for (std::size_t k = 1; k <= s; ++k)
        choose = choose * static_cast<double>(n - 1 - s + k) / static_cast<double>(k);
      weight[s] = 1.0 / (static_cast<double>(n) * choose);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t bit = std::size_t{1} << i;
      for (std::size_t mask = 0; mask < v.size(); ++mask)
        if (!(mask & bit))
          phi[i] +=
              weight[static_cast<std::size_t>(std::popcount(mask))] * (v[mask | bit] - v[mask]);
    }
  } else {
    a.exact = false;
    a.permutations = std::max<std::size_t>(options.permutations, 1);
    a.sampling_seed = hash_seq({options.seed, stream});
    Rng rng(a.sampling_seed);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t p = 0; p < a.permutations; ++p) {
      for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
      std::fill(on.begin(), on.end(), 0);
      double previous = v_of.start(on);  // the baseline's value
      for (std::size_t i : order) {
        const double current = v_of.switch_on(i);
        phi[i] += current - previous;
        previous = current;
      }
    }
    for (double& f : phi) f /= static_cast<double>(a.permutations);
  }
  a.active_beams = n;
  for (std::size_t i = 0, k = 0; i < read.size(); ++i) {
    const bool active = k < n && beams[k] == read[i];
    a.beams.push_back({read[i], original[read[i]], active ? phi[k++] : 0.0});
  }
  return a;
}

BeamSweep::BeamSweep(const StepProbe& probe)
    : agent_(probe.agent()),
      root_(probe.root()),
      x_(probe.observation()),
      original_(probe.observation()),
      memory_(tpg::make_memory(probe.agent())),
      recorded_bid_(probe.agent().programs.size(), 0.0),
      recorded_known_(probe.agent().programs.size(), 0),
      reads_beam_(probe.agent().programs.size(), 0) {}

void BeamSweep::select(std::uint16_t beam) {
  x_[beam_] = original_[beam_];
  beam_ = beam;
  for (std::size_t p = 0; p < agent_.programs.size(); ++p) {
    const tpg::ExecProgram& code = agent_.programs[p];
    const auto first = agent_.read_pool.begin() + code.first_read;
    reads_beam_[p] = std::binary_search(first, first + code.read_count, beam);  // sorted read set
  }
}

double BeamSweep::bid(std::uint32_t program) {
  if (reads_beam_[program])
    return tpg::run_program(agent_, agent_.programs[program], memory_.data(), x_.data());
  // It does not read the beam: its bid is the one on the recorded observation.
  if (!recorded_known_[program]) {
    recorded_bid_[program] =
        tpg::run_program(agent_, agent_.programs[program], memory_.data(), original_.data());
    recorded_known_[program] = 1;
  }
  return recorded_bid_[program];
}

tpg::Decision BeamSweep::decide(double value) {
  x_[beam_] = value;
  tpg::Decision d;
  if (!root_.is_team()) {
    d.action_vertex = root_.index;
    d.action_id = agent_.action_ids[root_.index];
    d.path_length = 1;
    return d;
  }
  std::uint32_t team = root_.index, length = 1;
  while (true) {
    const tpg::ExecTeam& t = agent_.teams[team];
    std::uint32_t best_edge = t.first_edge;
    double best = -kAttributionInf;
    for (std::uint32_t e = t.first_edge; e < t.first_edge + t.edge_count; ++e) {
      const double ranked = tpg::ranked_bid(bid(agent_.edges[e].program));
      if (ranked >= best) {
        best = ranked;
        best_edge = e;
      }
    }
    ++length;
    const std::uint32_t dest = agent_.edges[best_edge].destination;
    if (dest & tpg::kActionBit) {
      d.action_vertex = dest & ~tpg::kActionBit;
      d.action_id = agent_.action_ids[d.action_vertex];
      d.path_length = length;
      return d;
    }
    team = dest;
  }
}

std::vector<BeamThreshold> counterfactual_thresholds(StepProbe& probe) {
  std::vector<BeamThreshold> out;
  std::vector<double> x = probe.observation();
  const int original = probe.action_id();
  BeamSweep sweep(probe);
  for (std::uint16_t beam : probe.read_beams()) {
    BeamThreshold t;
    t.beam = beam;
    t.value = x[beam];
    sweep.select(beam);
    auto action_at = [&](double value) { return sweep.decide(value); };
    auto confirm = [&](double value) {
      x[beam] = value;
      return probe.decide(x.data());
    };
    // Scan outward from the recorded value; bisect the first grid interval where it changes.
    double same = t.value;
    for (int i = kThresholdGrid; i >= 0; --i) {
      const double g = static_cast<double>(i) / kThresholdGrid;
      if (g >= t.value) continue;
      if (action_at(g).action_id != original) {
        t.lower = bisect(action_at, confirm, original, same, g);
        break;
      }
      same = g;
    }
    same = t.value;
    for (int i = 0; i <= kThresholdGrid; ++i) {
      const double g = static_cast<double>(i) / kThresholdGrid;
      if (g <= t.value) continue;
      if (action_at(g).action_id != original) {
        t.upper = bisect(action_at, confirm, original, same, g);
        break;
      }
      same = g;
    }
    x[beam] = t.value;
    out.push_back(t);
  }
  return out;
}

std::vector<FragileStep> fragile_steps(const EpisodeTrace& trace, std::size_t count) {
  std::vector<FragileStep> all;
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const auto path = trace.path(i);
    if (path.empty()) continue;
    const TeamVisit* weakest = &path[0];
    for (const TeamVisit& v : path)
      if (v.margin < weakest->margin) weakest = &v;
    all.push_back({static_cast<std::uint32_t>(i), weakest->margin, weakest->team,
                   trace.steps[i].action_id, trace.steps[i].action_label});
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const FragileStep& a, const FragileStep& b) { return a.margin < b.margin; });
  if (all.size() > count) all.resize(count);
  return all;
}

std::vector<FidelityRow> fidelity_check(const tpg::CompiledAgent& agent, const EpisodeTrace& trace,
                                        std::size_t max_k, const AttributionOptions& options,
                                        std::size_t max_steps) {
  constexpr int kRandomDraws = 16;
  std::vector<FidelityRow> rows(max_k);
  std::vector<double> top_changes(max_k, 0), random_changes(max_k, 0);
  std::vector<std::size_t> steps;
  const std::size_t n = trace.steps.size();
  if (max_steps && n > max_steps) {
    for (std::size_t i = 0; i < max_steps; ++i) steps.push_back(i * n / max_steps);
  } else {
    for (std::size_t i = 0; i < n; ++i) steps.push_back(i);
  }
  for (std::size_t step : steps) {
    StepProbe probe(agent, trace, step);
    const std::size_t beams = probe.read_beams().size();
    if (beams < 2) continue;
    const Attribution a = attribute(probe, options, attribution_stream(trace, step));
    std::vector<std::size_t> ranked(beams);
    std::iota(ranked.begin(), ranked.end(), 0);
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t i, std::size_t j) {
      return std::abs(a.beams[i].shapley) > std::abs(a.beams[j].shapley);
    });
    Rng rng(hash_seq({options.seed, attribution_stream(trace, step), 0xF1DE11u}));
    auto changes = [&](const std::vector<std::size_t>& chosen, std::size_t k) {
      std::vector<double> x = probe.observation();
      for (std::size_t i = 0; i < k; ++i) x[a.beams[chosen[i]].beam] = kBeamBaseline;
      return probe.decide(x.data()).action_id != probe.action_id();
    };
    for (std::size_t k = 1; k <= max_k && k < beams; ++k) {
      FidelityRow& row = rows[k - 1];
      ++row.steps;
      top_changes[k - 1] += changes(ranked, k);
      std::vector<std::size_t> pick(beams);
      int changed = 0;
      for (int draw = 0; draw < kRandomDraws; ++draw) {
        std::iota(pick.begin(), pick.end(), 0);
        for (std::size_t i = 0; i < k; ++i) std::swap(pick[i], pick[i + rng.below(beams - i)]);
        changed += changes(pick, k);
      }
      random_changes[k - 1] += static_cast<double>(changed) / kRandomDraws;
    }
  }
  for (std::size_t k = 0; k < max_k; ++k) {
    rows[k].k = k + 1;
    if (rows[k].steps) {
      rows[k].top_change_rate = top_changes[k] / static_cast<double>(rows[k].steps);
      rows[k].random_change_rate = random_changes[k] / static_cast<double>(rows[k].steps);
    }
  }
  return rows;
}

StepExplanation explain_step(const tpg::Agent* agent, const EpisodeTrace& trace, std::size_t step,
                             const AttributionOptions& options) {
  if (step >= trace.steps.size())
    throw ConfigError("step " + std::to_string(step) + " does not exist: the trace has " +
                      std::to_string(trace.steps.size()) + " steps (0 to " +
                      std::to_string(trace.steps.size() - 1) + ")");
  StepExplanation e;
  e.step = static_cast<std::uint32_t>(step);
  e.read_beams = trace.read_beams(step);
  for (std::uint32_t b = 0, r = 0; b < trace.observation_size; ++b) {
    if (r < e.read_beams.size() && e.read_beams[r] == b)
      ++r;
    else
      e.unread_beams.push_back(b);
  }
  if (!agent) return e;
  const tpg::CompiledAgent compiled = tpg::compile_agent(*agent);
  StepProbe probe(compiled, trace, step);
  e.has_agent = true;
  e.attribution = attribute(probe, options, attribution_stream(trace, step));
  e.thresholds = counterfactual_thresholds(probe);
  for (BeamThreshold& t : e.thresholds)
    for (Crossing* c : {&t.lower, &t.upper})
      if (c->found) c->new_action_label = trace_action_label(*agent, trace, c->new_action_vertex);
  return e;
}

nlohmann::ordered_json why_to_json(const tpg::Agent* agent, const EpisodeTrace& trace,
                                   const StepExplanation& e,
                                   const std::vector<FragileStep>& fragile,
                                   const std::vector<FidelityRow>& fidelity,
                                   const DecisionAnswer* answer) {
  const TraceStep& s = trace.steps[e.step];
  const InputNames names = trace_input_names(trace);
  ojson j = document_header(kWhyFormatName, kWhyFormatVersion, trace.agent_hash);
  j["seed"] = trace.seed;
  j["root"] = trace.root;
  j["step"] = e.step;
  if (trace.has_environment) {
    j["state"] = uav_state_json(s.time, s.x, s.y, s.vx, s.vy);
  } else {
    j["source"] = "observations";  // a recorded row: no simulator, so no state
    j["state"] = nullptr;
  }
  j["action"] = ojson{{"id", s.action_id}, {"vertex", s.action_vertex}, {"label", s.action_label}};
  if (answer) j["answer"] = answer_json(*answer);
  ojson path = ojson::array();
  for (const TeamVisit& v : trace.path(e.step)) {
    ojson edges = ojson::array();
    std::uint32_t k = 0;
    for (const EdgeBid& b : trace.edges(v)) {
      ojson edge{{"edge", k++},
                 {"program", b.program},
                 {"raw_bid", json_double<ojson>(b.raw_bid)},
                 {"ranked_bid", json_double<ojson>(b.ranked_bid)},
                 {"destination", vertex_name(b.destination)}};
      if (agent && b.program < agent->programs.size())
        edge["formula"] = formula_json(program_formula(*agent, agent->programs[b.program]), names);
      edges.push_back(std::move(edge));
    }
    path.push_back(ojson{{"team", v.team},
                         {"winner", v.winner},
                         {"margin", json_double<ojson>(v.margin)},
                         {"edges", std::move(edges)}});
  }
  j["path"] = std::move(path);

  const auto observation = trace.observation(e.step);
  ojson read = ojson::array();
  for (std::size_t i = 0; i < e.read_beams.size(); ++i) {
    const std::uint16_t b = e.read_beams[i];
    ojson beam{{"beam", b},
               {"name", names.label(b)},
               {"value", json_double<ojson>(observation[b])},
               {"distance", trace.has_environment ? json_double<ojson>(trace.distance(e.step)[b])
                                                  : ojson(nullptr)}};
    if (e.has_agent) beam["shapley"] = json_double<ojson>(e.attribution.beams[i].shapley);
    read.push_back(std::move(beam));
  }
  j["read_beams"] = std::move(read);
  j["unread_beams"] =
      ojson{{"beams", e.unread_beams}, {"attribution", 0}, {"statement", kUnreadBeamsStatement}};

  if (e.has_agent) {
    const Attribution& a = e.attribution;
    double sum = 0;
    for (const BeamAttribution& b : a.beams) sum += b.shapley;
    ojson attr{{"quantity", kAttributedQuantity},
               {"baseline", kBeamBaseline},
               {"margin_clamp", kMarginClamp},
               {"method", a.exact ? "exact" : "permutation sampling"},
               {"players", a.active_beams}};
    if (!a.exact) {
      attr["permutations"] = a.permutations;
      attr["sampling_seed"] = a.sampling_seed;
    }
    attr["value_all"] = json_double<ojson>(a.value_all);
    attr["value_baseline"] = json_double<ojson>(a.value_baseline);
    attr["shapley_sum"] = json_double<ojson>(sum);
    j["attribution"] = std::move(attr);
    ojson thresholds = ojson::array();
    for (const BeamThreshold& t : e.thresholds) {
      ojson crossings = ojson::array();
      if (t.lower.found) crossings.push_back(crossing_json(agent, "lower", t.lower));
      if (t.upper.found) crossings.push_back(crossing_json(agent, "upper", t.upper));
      ojson row{{"beam", t.beam}, {"value", json_double<ojson>(t.value)}};
      if (crossings.empty()) row["note"] = "no change within [0, 1]";
      row["crossings"] = std::move(crossings);
      thresholds.push_back(std::move(row));
    }
    j["thresholds"] = std::move(thresholds);
  } else {
    j["attribution"] = nullptr;
    j["thresholds"] = nullptr;
  }
  ojson frag = ojson::array();
  for (const FragileStep& f : fragile)
    frag.push_back(ojson{{"step", f.step},
                         {"margin", json_double<ojson>(f.margin)},
                         {"team", f.team},
                         {"action", f.action_id},
                         {"action_label", f.action_label}});
  j["fragile_steps"] = std::move(frag);
  if (!fidelity.empty()) {
    ojson rows = ojson::array();
    for (const FidelityRow& r : fidelity)
      rows.push_back(ojson{{"k", r.k},
                           {"steps", r.steps},
                           {"top_change_rate", r.top_change_rate},
                           {"random_change_rate", r.random_change_rate}});
    j["fidelity"] = std::move(rows);
  }
  return j;
}

}  // namespace tpgx::explain
