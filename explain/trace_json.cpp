#include "explain/trace_json.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
#include "explain/episode.hpp"
#include "explain/json_values.hpp"

namespace tpgx::explain {
namespace {

using ojson = nlohmann::ordered_json;

ojson number(double v) { return json_double<ojson>(v); }

ojson doubles(std::span<const double> values) {
  ojson a = ojson::array();
  for (double v : values) a.push_back(number(v));
  return a;
}

// A float32 logit as the shortest decimal that reads back to the same float.
ojson float_number(float v) {
  if (!std::isfinite(v)) return number(v);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, v);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

// Version 2: what can be derived is left out (the observation is distances / lidar_range, a
// ranked bid is the raw bid with NaN -> -inf, a margin comes from the ranked bids, a run's bid
// from its edges, a read value from the observation) and derived again on reading, exactly as
// the recorder computes it.
ojson step_json(const EpisodeTrace& t, std::size_t i) {
  const TraceStep& s = t.steps[i];
  ojson j;
  j["step"] = s.step;
  j["time"] = number(s.time);
  j["x"] = number(s.x);
  j["y"] = number(s.y);
  j["vx"] = number(s.vx);
  j["vy"] = number(s.vy);
  j["distances"] = doubles(t.distance(i));
  if (t.policy == TracePolicy::kPpo) {
    ojson logits = ojson::array();
    for (float v : t.step_logits(i)) logits.push_back(float_number(v));
    j["logits"] = std::move(logits);
  } else {
    ojson path = ojson::array();
    for (const TeamVisit& v : t.path(i)) {
      ojson edges = ojson::array();
      for (const EdgeBid& b : t.edges(v))
        edges.push_back(ojson::array({b.program, number(b.raw_bid), vertex_name(b.destination)}));
      path.push_back(ojson{{"team", v.team}, {"edges", std::move(edges)}, {"winner", v.winner}});
    }
    j["path"] = std::move(path);
    ojson programs = ojson::array();
    for (const ProgramRun& r : t.programs(i)) {
      ojson beams = ojson::array();
      for (const BeamRead& b : t.read_values(r)) beams.push_back(b.beam);
      programs.push_back(ojson::array({r.program, r.effective_lines, std::move(beams)}));
    }
    j["programs"] = std::move(programs);
    j["action_vertex"] = s.action_vertex;
  }
  j["action"] = s.action_id;
  j["action_label"] = s.action_label;
  j["tpg_score"] = number(s.tpg_score);
  j["ppo_reward"] = number(s.ppo_reward);
  j["ppo_return"] = number(s.ppo_return);
  j["outcome"] = forest::outcome_name(s.outcome);
  return j;
}

// The document without its steps (they are written one per line).
ojson header_json(const EpisodeTrace& t) {
  ojson j = document_header(kTraceFormatName, kTraceFormatVersion, t.agent_hash);
  j["policy"] = t.policy == TracePolicy::kPpo ? "ppo" : "tpg";
  j["env"] = ojson(env::env_config_to_json(t.config));
  j["seed"] = t.seed;
  if (t.policy == TracePolicy::kTpg) {
    j["root"] = t.root;
    j["root_vertex"] = vertex_name(t.root_vertex);
  }
  j["observation_size"] = t.observation_size;
  if (t.policy == TracePolicy::kPpo) j["action_count"] = t.action_count;
  j["outcome"] = forest::outcome_name(t.outcome);
  j["steps_taken"] = t.steps.size();
  j["final"] = uav_state_json(t.final_time, t.final_x, t.final_y, t.final_vx, t.final_vy);
  j["tpg_score"] = number(t.tpg_score);
  j["ppo_return"] = number(t.ppo_return);
  return j;
}

tpg::VertexRef parse_vertex(const JsonReader& r) {
  const std::string s = r.string();
  if (s.size() >= 2 && (s[0] == 'T' || s[0] == 'A') &&
      s.find_first_not_of("0123456789", 1) == std::string::npos && s.size() <= 11) {
    const unsigned long long index = std::stoull(s.substr(1));
    if (index <= UINT32_MAX)
      return {s[0] == 'T' ? tpg::VertexRef::kTeam : tpg::VertexRef::kAction,
              static_cast<std::uint32_t>(index)};
  }
  r.fail("expected a vertex \"T<team>\" or \"A<action vertex>\", found \"" + s + "\"");
}

forest::Outcome parse_outcome(const JsonReader& r) {
  forest::Outcome o;
  if (!outcome_from_name(r.string(), o))
    r.fail("expected \"running\", \"collision\", \"goal\" or \"truncation\"");
  return o;
}

std::uint32_t u32(const JsonReader& r) {
  return static_cast<std::uint32_t>(r.integer(0, UINT32_MAX));
}

void read_doubles(const JsonReader& r, std::size_t n, std::vector<double>& out) {
  r.array_size(n);
  for (std::size_t k = 0; k < n; ++k) out.push_back(r.at(k).number());
}

// The fields every step version shares: the UAV state before the decision ...
TraceStep& read_step_state(const JsonReader& r, EpisodeTrace& t) {
  TraceStep& s = t.steps.emplace_back();
  s.step = u32(r["step"]);
  s.time = r["time"].number();
  s.x = r["x"].number();
  s.y = r["y"].number();
  s.vx = r["vx"].number();
  s.vy = r["vy"].number();
  // Before every decision the UAV is inside the area (leaving it ends the episode).
  if (!t.has_environment) return s;
  if (const forest::ForestConfig* c = t.config.forest()) {
    if (!(s.x >= c->x_lim.min && s.x <= c->x_lim.max))
      r["x"].fail("the UAV is outside env.x_lim before a decision");
    if (!(s.y >= c->y_lim.min && s.y <= c->y_lim.max))
      r["y"].fail("the UAV is outside env.y_lim before a decision");
  } else if (const corridor::CorridorConfig* c = t.config.corridor()) {
    if (!(std::abs(s.x) <= c->width / 2))
      r["x"].fail("the agent is outside the corridor (|x| > env.width / 2) before a decision");
    if (!(s.y >= 0 && s.y <= c->length))
      r["y"].fail("the agent is outside [0, env.length] before a decision");
  }
  return s;
}

// ... and what the action led to.
void read_step_result(const JsonReader& r, TraceStep& s) {
  s.action_label = r["action_label"].string();
  s.tpg_score = r["tpg_score"].number();
  s.ppo_reward = r["ppo_reward"].number();
  s.ppo_return = r["ppo_return"].number();
  s.outcome = parse_outcome(r["outcome"]);
}

// Version 1: every field spelled out (docs/trace-format.md, "Version 1").
void read_step_v1(const JsonReader& r, EpisodeTrace& t) {
  static const char* const kKeys[] = {
      "step",         "time",      "x",          "y",          "vx",      "vy",
      "observation",  "distances", "path",       "programs",   "action",  "action_vertex",
      "action_label", "tpg_score", "ppo_reward", "ppo_return", "outcome", nullptr};
  r.allow_only(kKeys);
  TraceStep& s = read_step_state(r, t);
  read_doubles(r["observation"], t.observation_size, t.observations);
  read_doubles(r["distances"], t.observation_size, t.distances);

  const JsonReader path = r["path"];
  s.first_visit = static_cast<std::uint32_t>(t.visits.size());
  s.visit_count = static_cast<std::uint32_t>(path.array_size());
  for (std::size_t v = 0; v < s.visit_count; ++v) {
    const JsonReader visit = path.at(v);
    static const char* const kVisitKeys[] = {"team", "edges", "winner", "margin", nullptr};
    visit.allow_only(kVisitKeys);
    TeamVisit tv;
    tv.team = u32(visit["team"]);
    if (v == 0 && t.root_vertex.is_team() && tv.team != t.root_vertex.index)
      visit["team"].fail("a decision starts at root_vertex (team " +
                         std::to_string(t.root_vertex.index) + ")");
    const JsonReader edges = visit["edges"];
    tv.first_bid = static_cast<std::uint32_t>(t.bids.size());
    tv.bid_count = static_cast<std::uint32_t>(edges.array_size());
    if (tv.bid_count == 0) edges.fail("a visited team has at least one edge");
    for (std::size_t e = 0; e < tv.bid_count; ++e) {
      const JsonReader edge = edges.at(e);
      edge.array_size(4);
      t.bids.push_back(
          {u32(edge.at(0)), edge.at(1).number(), edge.at(2).number(), parse_vertex(edge.at(3))});
    }
    tv.winner = static_cast<std::uint32_t>(visit["winner"].integer(0, tv.bid_count - 1));
    tv.margin = visit["margin"].number();
    t.visits.push_back(tv);
  }

  const JsonReader programs = r["programs"];
  s.first_run = static_cast<std::uint32_t>(t.runs.size());
  s.run_count = static_cast<std::uint32_t>(programs.array_size());
  for (std::size_t p = 0; p < s.run_count; ++p) {
    const JsonReader run = programs.at(p);
    run.array_size(4);
    ProgramRun pr{u32(run.at(0)), run.at(1).number(), u32(run.at(2)),
                  static_cast<std::uint32_t>(t.reads.size()), 0};
    const JsonReader reads = run.at(3);
    pr.read_count = static_cast<std::uint32_t>(reads.array_size());
    for (std::size_t b = 0; b < pr.read_count; ++b) {
      const JsonReader read = reads.at(b);
      read.array_size(2);
      t.reads.push_back({static_cast<std::uint16_t>(read.at(0).integer(0, t.observation_size - 1)),
                         read.at(1).number()});
    }
    t.runs.push_back(pr);
  }
  s.action_id = static_cast<int>(r["action"].integer(0, t.config.nb_actions() - 1));
  s.action_vertex = u32(r["action_vertex"]);
  read_step_result(r, s);
}

// Version 2 (docs/trace-format.md): reads what the writer wrote and derives the rest exactly as
// the recorder computed it.
void read_step_v2(const JsonReader& r, EpisodeTrace& t) {
  const bool ppo = t.policy == TracePolicy::kPpo;
  static const char* const kTpgKeys[] = {"step",
                                         "time",
                                         "x",
                                         "y",
                                         "vx",
                                         "vy",
                                         "distances",
                                         "path",
                                         "programs",
                                         "action",
                                         "action_vertex",
                                         "action_label",
                                         "tpg_score",
                                         "ppo_reward",
                                         "ppo_return",
                                         "outcome",
                                         nullptr};
  static const char* const kPpoKeys[] = {"step",       "time",         "x",         "y",
                                         "vx",         "vy",           "distances", "logits",
                                         "action",     "action_label", "tpg_score", "ppo_reward",
                                         "ppo_return", "outcome",      nullptr};
  r.allow_only(ppo ? kPpoKeys : kTpgKeys);
  TraceStep& s = read_step_state(r, t);
  const std::size_t first = t.distances.size();
  read_doubles(r["distances"], t.observation_size, t.distances);
  // The environment's observation is exactly this division (core/forest/env.cpp).
  for (std::size_t k = first; k < t.distances.size(); ++k)
    t.observations.push_back(t.distances[k] / t.config.reading_range());
  s.first_visit = static_cast<std::uint32_t>(t.visits.size());
  s.first_run = static_cast<std::uint32_t>(t.runs.size());
  s.action_id = static_cast<int>(r["action"].integer(0, t.config.nb_actions() - 1));
  if (ppo) {
    const JsonReader logits = r["logits"];
    logits.array_size(t.action_count);
    for (std::size_t k = 0; k < t.action_count; ++k) {
      const double v = logits.at(k).number();
      if (std::isfinite(v) && std::abs(v) > 3.5e38) logits.at(k).fail("not a float32 value");
      t.logits.push_back(static_cast<float>(v));
    }
    s.action_vertex = static_cast<std::uint32_t>(s.action_id);
  } else {
    const JsonReader path = r["path"];
    s.visit_count = static_cast<std::uint32_t>(path.array_size());
    for (std::size_t v = 0; v < s.visit_count; ++v) {
      const JsonReader visit = path.at(v);
      static const char* const kVisitKeys[] = {"team", "edges", "winner", nullptr};
      visit.allow_only(kVisitKeys);
      TeamVisit tv;
      tv.team = u32(visit["team"]);
      const JsonReader edges = visit["edges"];
      tv.first_bid = static_cast<std::uint32_t>(t.bids.size());
      tv.bid_count = static_cast<std::uint32_t>(edges.array_size());
      if (tv.bid_count == 0) edges.fail("a visited team has at least one edge");
      TopTwoBids top;
      for (std::size_t e = 0; e < tv.bid_count; ++e) {
        const JsonReader edge = edges.at(e);
        edge.array_size(3);
        const double raw = edge.at(1).number();
        t.bids.push_back({u32(edge.at(0)), raw, tpg::ranked_bid(raw), parse_vertex(edge.at(2))});
        top.add(t.bids.back().ranked_bid);
      }
      tv.winner = static_cast<std::uint32_t>(visit["winner"].integer(0, tv.bid_count - 1));
      tv.margin = top.margin();
      t.visits.push_back(tv);
    }
    const JsonReader programs = r["programs"];
    s.run_count = static_cast<std::uint32_t>(programs.array_size());
    const std::span<const double> observation = t.observation(t.steps.size() - 1);
    for (std::size_t p = 0; p < s.run_count; ++p) {
      const JsonReader run = programs.at(p);
      run.array_size(3);
      ProgramRun pr{u32(run.at(0)), 0, u32(run.at(1)), static_cast<std::uint32_t>(t.reads.size()),
                    0};
      // A program runs once per decision, for the edges that carry it: its bid is theirs.
      bool on_path = false;
      const std::size_t first_bid =
          s.visit_count ? t.visits[s.first_visit].first_bid : t.bids.size();
      for (std::size_t b = first_bid; b < t.bids.size() && !on_path; ++b)
        if (t.bids[b].program == pr.program) {
          pr.raw_bid = t.bids[b].raw_bid;
          on_path = true;
        }
      if (!on_path)
        run.at(0).fail("program " + std::to_string(pr.program) +
                       " is on no edge of the step's path");
      const JsonReader beams = run.at(2);
      pr.read_count = static_cast<std::uint32_t>(beams.array_size());
      for (std::size_t b = 0; b < pr.read_count; ++b) {
        const auto beam =
            static_cast<std::uint16_t>(beams.at(b).integer(0, t.observation_size - 1));
        t.reads.push_back({beam, observation[beam]});
      }
      t.runs.push_back(pr);
    }
    s.action_vertex = u32(r["action_vertex"]);
  }
  read_step_result(r, s);
}

}  // namespace

bool outcome_from_name(const std::string& name, forest::Outcome& outcome) {
  for (forest::Outcome o : {forest::Outcome::Running, forest::Outcome::Collision,
                            forest::Outcome::Goal, forest::Outcome::Truncated}) {
    if (name == forest::outcome_name(o)) {
      outcome = o;
      return true;
    }
  }
  return false;
}

nlohmann::ordered_json trace_to_json(const EpisodeTrace& trace) {
  ojson doc = header_json(trace);
  ojson steps = ojson::array();
  for (std::size_t i = 0; i < trace.steps.size(); ++i) steps.push_back(step_json(trace, i));
  doc["steps"] = std::move(steps);
  return doc;
}

std::string trace_file_text(const EpisodeTrace& trace) {
  std::string text = header_json(trace).dump();
  text.pop_back();  // the closing brace: the steps follow
  text += ",\"steps\":[";
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    text += i ? ",\n" : "\n";
    text += step_json(trace, i).dump();
  }
  text += "\n]}\n";
  return text;
}

void save_trace(const EpisodeTrace& trace, const std::filesystem::path& path) {
  write_file_atomic(path, trace_file_text(trace));
}

EpisodeTrace trace_from_json(const nlohmann::json& doc, const std::string& origin) {
  const JsonReader r(doc, origin);
  if (!doc.is_object()) r.fail("a trace is a JSON object");
  if (r["format"].string() != kTraceFormatName)
    r["format"].fail(std::string("expected \"") + kTraceFormatName + "\"");
  const std::int64_t version = r["version"].integer(1, INT32_MAX);
  if (version != 1 && version != kTraceFormatVersion)
    r["version"].fail("version " + std::to_string(version) + " is not supported (this tool reads " +
                      "1 to " + std::to_string(kTraceFormatVersion) + ")");
  static const char* const kKeysV1[] = {
      "format", "version",     "agent_hash",       "env",     "seed",
      "root",   "root_vertex", "observation_size", "outcome", "steps_taken",
      "final",  "tpg_score",   "ppo_return",       "steps",   nullptr};
  static const char* const kKeysV2[] = {
      "format", "version",     "agent_hash",       "policy",       "env",     "seed",
      "root",   "root_vertex", "observation_size", "action_count", "outcome", "steps_taken",
      "final",  "tpg_score",   "ppo_return",       "steps",        nullptr};
  r.allow_only(version == 1 ? kKeysV1 : kKeysV2);
  EpisodeTrace t;
  if (version >= 2) {
    const std::string policy = r["policy"].string();
    if (policy == "ppo")
      t.policy = TracePolicy::kPpo;
    else if (policy != "tpg")
      r["policy"].fail("expected \"tpg\" or \"ppo\"");
  }
  const bool ppo = t.policy == TracePolicy::kPpo;
  t.agent_hash = r["agent_hash"].string();
  if (!t.agent_hash.empty() &&
      (t.agent_hash.size() != 64 ||
       t.agent_hash.find_first_not_of("0123456789abcdef") != std::string::npos))
    r["agent_hash"].fail("expected 64 lowercase hex digits (an agent's SHA-256)");
  t.config = env::env_config_from_json(r["env"].json(), origin + " (field 'env')");
  t.seed = r["seed"].uint64();
  if (ppo) {
    if (r.has("root") || r.has("root_vertex"))
      r[r.has("root") ? "root" : "root_vertex"].fail("a PPO trace has no root");
    t.action_count = static_cast<std::uint32_t>(r["action_count"].integer(1, 65535));
    if (t.action_count != static_cast<std::uint32_t>(t.config.nb_actions()))
      r["action_count"].fail("must equal env.nb_actions (" + std::to_string(t.config.nb_actions()) +
                             ")");
  } else {
    if (r.has("action_count")) r["action_count"].fail("only a PPO trace has action_count");
    t.root = u32(r["root"]);
    t.root_vertex = parse_vertex(r["root_vertex"]);
  }
  t.observation_size = static_cast<std::uint32_t>(r["observation_size"].integer(1, 65535));
  if (t.observation_size != static_cast<std::uint32_t>(t.config.observation_size())) {
    r["observation_size"].fail("must equal the environment's " +
                               t.config.observation_description() + " (" +
                               std::to_string(t.config.observation_size()) + ")");
  }
  t.outcome = parse_outcome(r["outcome"]);
  const JsonReader final_state = r["final"];
  static const char* const kFinalKeys[] = {"time", "x", "y", "vx", "vy", nullptr};
  final_state.allow_only(kFinalKeys);
  t.final_time = final_state["time"].number();
  t.final_x = final_state["x"].number();
  t.final_y = final_state["y"].number();
  t.final_vx = final_state["vx"].number();
  t.final_vy = final_state["vy"].number();
  t.tpg_score = r["tpg_score"].number();
  t.ppo_return = r["ppo_return"].number();

  const JsonReader steps = r["steps"];
  const std::size_t n = steps.array_size();
  if (r["steps_taken"].uint64() != n)
    r["steps_taken"].fail("says " + std::to_string(r["steps_taken"].uint64()) +
                          " but 'steps' has " + std::to_string(n));
  t.steps.reserve(n);
  t.observations.reserve(n * t.observation_size);
  t.distances.reserve(n * t.observation_size);
  if (ppo) t.logits.reserve(n * t.action_count);
  for (std::size_t i = 0; i < n; ++i) {
    if (version == 1)
      read_step_v1(steps.at(i), t);
    else
      read_step_v2(steps.at(i), t);
  }
  return t;
}

EpisodeTrace load_trace(const std::filesystem::path& path) {
  return trace_from_json(load_json_file(path), path.string());
}

}  // namespace tpgx::explain
