#include "explain/trace_compare.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/forest/config.hpp"
#include "core/util/csv.hpp"
#include "explain/episode.hpp"

namespace tpgx::explain {
namespace {

bool same_double(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Walks two traces in parallel, stopping at the first difference.
class Comparer {
 public:
  std::optional<TraceDifference> found;

  bool differs() const { return found.has_value(); }
  void at_step(long step) { step_ = step; }

  void value(const std::string& field, double a, double b) {
    if (!found && !same_double(a, b)) note(field, format_double(a), format_double(b));
  }
  template <class T>
  void exact(const std::string& field, const T& a, const T& b) {
    if (!found && !(a == b)) note(field, text(a), text(b));
  }

 private:
  static std::string text(const std::string& s) { return "\"" + s + "\""; }
  static std::string text(tpg::VertexRef v) { return vertex_name(v); }
  static std::string text(Outcome o) { return outcome_name(o); }
  static std::string text(const env::EnvConfig& c) { return env::env_config_to_json(c).dump(); }
  template <class T>
  static std::string text(const T& v) {
    return std::to_string(v);
  }
  void note(const std::string& field, std::string a, std::string b) {
    found = TraceDifference{step_, field, std::move(a), std::move(b)};
  }
  long step_ = -1;
};

void compare_step(Comparer& c, const EpisodeTrace& a, const EpisodeTrace& b, std::size_t i) {
  const TraceStep& s = a.steps[i];
  const TraceStep& t = b.steps[i];
  c.at_step(static_cast<long>(i));
  c.exact("step", s.step, t.step);
  c.value("time", s.time, t.time);
  c.value("x", s.x, t.x);
  c.value("y", s.y, t.y);
  c.value("vx", s.vx, t.vx);
  c.value("vy", s.vy, t.vy);
  for (std::size_t k = 0; k < a.observation_size && !c.differs(); ++k) {
    // Names are built only for a difference: these loops are most of a comparison.
    if (!same_double(a.observation(i)[k], b.observation(i)[k]))
      c.value("observation[" + std::to_string(k) + "]", a.observation(i)[k], b.observation(i)[k]);
    if (!same_double(a.distance(i)[k], b.distance(i)[k]))
      c.value("distances[" + std::to_string(k) + "]", a.distance(i)[k], b.distance(i)[k]);
  }
  if (a.policy == TracePolicy::kPpo && b.policy == TracePolicy::kPpo)
    for (std::size_t k = 0; k < a.action_count && !c.differs(); ++k)
      if (!same_double(a.step_logits(i)[k], b.step_logits(i)[k]))
        c.value("logits[" + std::to_string(k) + "]", a.step_logits(i)[k], b.step_logits(i)[k]);
  c.exact("path length", s.visit_count, t.visit_count);
  for (std::size_t v = 0; v < s.visit_count && !c.differs(); ++v) {
    const TeamVisit& va = a.path(i)[v];
    const TeamVisit& vb = b.path(i)[v];
    const std::string at = "path[" + std::to_string(v) + "].";
    c.exact(at + "team", va.team, vb.team);
    c.exact(at + "edges count", va.bid_count, vb.bid_count);
    for (std::size_t e = 0; e < va.bid_count && !c.differs(); ++e) {
      const EdgeBid& ea = a.edges(va)[e];
      const EdgeBid& eb = b.edges(vb)[e];
      const std::string edge = at + "edges[" + std::to_string(e) + "].";
      c.exact(edge + "program", ea.program, eb.program);
      c.value(edge + "raw_bid", ea.raw_bid, eb.raw_bid);
      c.value(edge + "ranked_bid", ea.ranked_bid, eb.ranked_bid);
      c.exact(edge + "destination", ea.destination, eb.destination);
    }
    c.exact(at + "winner", va.winner, vb.winner);
    c.value(at + "margin", va.margin, vb.margin);
  }
  c.exact("programs count", s.run_count, t.run_count);
  for (std::size_t p = 0; p < s.run_count && !c.differs(); ++p) {
    const ProgramRun& ra = a.programs(i)[p];
    const ProgramRun& rb = b.programs(i)[p];
    const std::string at = "programs[" + std::to_string(p) + "].";
    c.exact(at + "program", ra.program, rb.program);
    c.value(at + "raw_bid", ra.raw_bid, rb.raw_bid);
    c.exact(at + "effective_lines", ra.effective_lines, rb.effective_lines);
    c.exact(at + "reads count", ra.read_count, rb.read_count);
    for (std::size_t r = 0; r < ra.read_count && !c.differs(); ++r) {
      const std::string read = at + "reads[" + std::to_string(r) + "].";
      c.exact(read + "beam", a.read_values(ra)[r].beam, b.read_values(rb)[r].beam);
      c.value(read + "value", a.read_values(ra)[r].value, b.read_values(rb)[r].value);
    }
  }
  c.exact("action", s.action_id, t.action_id);
  c.exact("action_vertex", s.action_vertex, t.action_vertex);
  c.exact("action_label", s.action_label, t.action_label);
  c.value("tpg_score", s.tpg_score, t.tpg_score);
  c.value("ppo_reward", s.ppo_reward, t.ppo_reward);
  c.value("ppo_return", s.ppo_return, t.ppo_return);
  c.exact("outcome", s.outcome, t.outcome);
}

}  // namespace

std::string TraceDifference::describe() const {
  return (step < 0 ? std::string("header") : "step " + std::to_string(step)) + ", field " + field +
         ": recorded " + recorded + ", replayed " + replayed;
}

std::optional<TraceDifference> first_difference(const EpisodeTrace& a, const EpisodeTrace& b) {
  Comparer c;
  c.exact("policy", a.policy == TracePolicy::kPpo ? std::string("ppo") : std::string("tpg"),
          b.policy == TracePolicy::kPpo ? std::string("ppo") : std::string("tpg"));
  c.exact("agent_hash", a.agent_hash, b.agent_hash);
  c.exact("env", a.config, b.config);
  c.exact("seed", a.seed, b.seed);
  c.exact("root", a.root, b.root);
  c.exact("root_vertex", a.root_vertex, b.root_vertex);
  c.exact("observation_size", a.observation_size, b.observation_size);
  const std::size_t common = std::min(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < common && !c.differs(); ++i) compare_step(c, a, b, i);
  c.at_step(-1);
  c.exact("steps_taken", a.steps.size(), b.steps.size());
  c.exact("outcome", a.outcome, b.outcome);
  c.value("final.time", a.final_time, b.final_time);
  c.value("final.x", a.final_x, b.final_x);
  c.value("final.y", a.final_y, b.final_y);
  c.value("final.vx", a.final_vx, b.final_vx);
  c.value("final.vy", a.final_vy, b.final_vy);
  c.value("tpg_score", a.tpg_score, b.tpg_score);
  c.value("ppo_return", a.ppo_return, b.ppo_return);
  return c.found;
}

}  // namespace tpgx::explain
