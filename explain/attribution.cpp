#include "explain/attribution.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/tpg/decision.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"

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
constexpr double kInf = std::numeric_limits<double>::infinity();

struct PathRecorder : tpg::NullObserver {
  const tpg::CompiledAgent* agent = nullptr;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> path;
  void on_winner(std::uint32_t team, std::uint32_t edge) {
    path.emplace_back(team, edge - agent->teams[team].first_edge);
  }
};

std::uint64_t attribution_stream(const EpisodeTrace& trace, std::size_t step) {
  return hash_seq({trace.seed, trace.root, static_cast<std::uint64_t>(step)});
}

// The nearest change of action from `same` (recorded action) toward `changed` (another action),
// to adjacent doubles, then confirmed by re-running both ends.
template <class ActionAt>
Crossing bisect(ActionAt& action_at, int original, double same, double changed) {
  for (int i = 0; i < 2200; ++i) {  // enough to reach adjacent doubles anywhere in [0, 1]
    const double mid = same + (changed - same) / 2;
    if (mid == same || mid == changed) break;
    if (action_at(mid).action_id == original)
      same = mid;
    else
      changed = mid;
  }
  Crossing c;
  const tpg::Decision at = action_at(changed);
  const tpg::Decision before = action_at(same);
  if (at.action_id != original && before.action_id == original) {
    c.found = true;
    c.threshold = changed;
    c.before = same;
    c.new_action_id = at.action_id;
    c.new_action_vertex = at.action_vertex;
  }
  return c;
}

ojson crossing_json(const tpg::Agent* agent, const forest::ForestConfig& config,
                    const char* direction, const Crossing& c) {
  ojson j{{"direction", direction},
          {"threshold", json_double<ojson>(c.threshold)},
          {"before", json_double<ojson>(c.before)},
          {"new_action", c.new_action_id},
          {"new_action_vertex", c.new_action_vertex}};
  if (agent) j["new_action_label"] = action_vertex_label(*agent, config, c.new_action_vertex);
  j["confirmed"] = true;
  return j;
}

}  // namespace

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

double StepProbe::path_margin(const double* observation) {
  if (path_.empty()) return 0;
  state_.begin_decision(observation);
  tpg::NullObserver none;
  double v = kMarginClamp;
  for (const Choice& choice : path_) {
    const tpg::ExecTeam& team = agent_.teams[choice.team];
    double chosen = -kInf, other = -kInf;
    for (std::uint32_t k = 0; k < team.edge_count; ++k) {
      const double r =
          tpg::ranked_bid(state_.bid(agent_, agent_.edges[team.first_edge + k].program, none));
      if (k == choice.winner)
        chosen = r;
      else
        other = std::max(other, r);
    }
    const double margin = team.edge_count > 1 ? margin_between(chosen, other) : kInf;
    v = std::min(v, std::clamp(margin, -kMarginClamp, kMarginClamp));
  }
  return v;
}

Attribution attribute(StepProbe& probe, const AttributionOptions& options, std::uint64_t stream) {
  const std::vector<std::uint16_t>& read = probe.read_beams();
  const std::vector<double>& original = probe.observation();
  Attribution a;
  std::vector<double> x = original;
  a.value_all = probe.path_margin(x.data());
  for (std::uint16_t b : read) x[b] = kBeamBaseline;
  a.value_baseline = probe.path_margin(x.data());
  // A beam recorded at the baseline is a null player (in or out, the observation is the same):
  // its Shapley value is exactly 0 and leaving it out changes no other value.
  std::vector<std::uint16_t> beams;
  for (std::uint16_t b : read)
    if (original[b] != kBeamBaseline) beams.push_back(b);
  const std::size_t n = beams.size();
  std::vector<double> phi(n, 0.0);

  if (n <= options.exact_cap) {
    // v of every coalition, then phi_i = sum over S without i of |S|!(n-|S|-1)!/n! (v(S+i) - v(S)).
    std::vector<double> v(std::size_t{1} << n);
    for (std::size_t mask = 0; mask < v.size(); ++mask) {
      for (std::size_t i = 0; i < n; ++i)
        x[beams[i]] = (mask >> i) & 1 ? original[beams[i]] : kBeamBaseline;
      v[mask] = probe.path_margin(x.data());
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
      for (std::uint16_t b : beams) x[b] = kBeamBaseline;
      double previous = a.value_baseline;
      for (std::size_t i : order) {
        x[beams[i]] = original[beams[i]];
        const double current = probe.path_margin(x.data());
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

std::vector<BeamThreshold> counterfactual_thresholds(StepProbe& probe) {
  std::vector<BeamThreshold> out;
  std::vector<double> x = probe.observation();
  const int original = probe.action_id();
  for (std::uint16_t beam : probe.read_beams()) {
    BeamThreshold t;
    t.beam = beam;
    t.value = x[beam];
    auto action_at = [&](double value) {
      x[beam] = value;
      return probe.decide(x.data());
    };
    // Scan outward from the recorded value; bisect the first grid interval where it changes.
    double same = t.value;
    for (int i = kThresholdGrid; i >= 0; --i) {
      const double g = static_cast<double>(i) / kThresholdGrid;
      if (g >= t.value) continue;
      if (action_at(g).action_id != original) {
        t.lower = bisect(action_at, original, same, g);
        break;
      }
      same = g;
    }
    same = t.value;
    for (int i = 0; i <= kThresholdGrid; ++i) {
      const double g = static_cast<double>(i) / kThresholdGrid;
      if (g <= t.value) continue;
      if (action_at(g).action_id != original) {
        t.upper = bisect(action_at, original, same, g);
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
  return e;
}

nlohmann::ordered_json why_to_json(const tpg::Agent* agent, const EpisodeTrace& trace,
                                   const StepExplanation& e,
                                   const std::vector<FragileStep>& fragile,
                                   const std::vector<FidelityRow>& fidelity) {
  const TraceStep& s = trace.steps[e.step];
  ojson j = document_header(kWhyFormatName, kWhyFormatVersion, trace.agent_hash);
  j["seed"] = trace.seed;
  j["root"] = trace.root;
  j["step"] = e.step;
  j["state"] = uav_state_json(s.time, s.x, s.y, s.vx, s.vy);
  j["action"] = ojson{{"id", s.action_id}, {"vertex", s.action_vertex}, {"label", s.action_label}};
  ojson path = ojson::array();
  for (const TeamVisit& v : trace.path(e.step)) {
    ojson edges = ojson::array();
    std::uint32_t k = 0;
    for (const EdgeBid& b : trace.edges(v))
      edges.push_back(ojson{{"edge", k++},
                            {"program", b.program},
                            {"raw_bid", json_double<ojson>(b.raw_bid)},
                            {"ranked_bid", json_double<ojson>(b.ranked_bid)},
                            {"destination", vertex_name(b.destination)}});
    path.push_back(ojson{{"team", v.team},
                         {"winner", v.winner},
                         {"margin", json_double<ojson>(v.margin)},
                         {"edges", std::move(edges)}});
  }
  j["path"] = std::move(path);

  const auto observation = trace.observation(e.step);
  const auto distance = trace.distance(e.step);
  ojson read = ojson::array();
  for (std::size_t i = 0; i < e.read_beams.size(); ++i) {
    const std::uint16_t b = e.read_beams[i];
    ojson beam{{"beam", b},
               {"value", json_double<ojson>(observation[b])},
               {"distance", json_double<ojson>(distance[b])}};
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
      if (t.lower.found) crossings.push_back(crossing_json(agent, trace.config, "lower", t.lower));
      if (t.upper.found) crossings.push_back(crossing_json(agent, trace.config, "upper", t.upper));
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
