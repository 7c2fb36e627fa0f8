#include "explain/trace_json.hpp"

#include <cstring>

#include "core/forest/config.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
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

ojson step_json(const EpisodeTrace& t, std::size_t i) {
  const TraceStep& s = t.steps[i];
  ojson j;
  j["step"] = s.step;
  j["time"] = number(s.time);
  j["x"] = number(s.x);
  j["y"] = number(s.y);
  j["vx"] = number(s.vx);
  j["vy"] = number(s.vy);
  j["observation"] = doubles(t.observation(i));
  j["distances"] = doubles(t.distance(i));
  ojson path = ojson::array();
  for (const TeamVisit& v : t.path(i)) {
    ojson edges = ojson::array();
    for (const EdgeBid& b : t.edges(v))
      edges.push_back(ojson::array(
          {b.program, number(b.raw_bid), number(b.ranked_bid), vertex_name(b.destination)}));
    path.push_back(ojson{{"team", v.team},
                         {"edges", std::move(edges)},
                         {"winner", v.winner},
                         {"margin", number(v.margin)}});
  }
  j["path"] = std::move(path);
  ojson programs = ojson::array();
  for (const ProgramRun& r : t.programs(i)) {
    ojson reads = ojson::array();
    for (const BeamRead& b : t.read_values(r))
      reads.push_back(ojson::array({b.beam, number(b.value)}));
    programs.push_back(
        ojson::array({r.program, number(r.raw_bid), r.effective_lines, std::move(reads)}));
  }
  j["programs"] = std::move(programs);
  j["action"] = s.action_id;
  j["action_vertex"] = s.action_vertex;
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
  j["env"] = ojson(forest::forest_config_to_json(t.config));
  j["seed"] = t.seed;
  j["root"] = t.root;
  j["root_vertex"] = vertex_name(t.root_vertex);
  j["observation_size"] = t.observation_size;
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

void read_step(const JsonReader& r, EpisodeTrace& t) {
  static const char* const kKeys[] = {
      "step",         "time",      "x",          "y",          "vx",      "vy",
      "observation",  "distances", "path",       "programs",   "action",  "action_vertex",
      "action_label", "tpg_score", "ppo_reward", "ppo_return", "outcome", nullptr};
  r.allow_only(kKeys);
  TraceStep& s = t.steps.emplace_back();
  s.step = u32(r["step"]);
  s.time = r["time"].number();
  s.x = r["x"].number();
  s.y = r["y"].number();
  s.vx = r["vx"].number();
  s.vy = r["vy"].number();
  // Before every decision the UAV is inside the area (leaving it ends the episode).
  const forest::ForestConfig& c = t.config;
  if (!(s.x >= c.x_lim.min && s.x <= c.x_lim.max))
    r["x"].fail("the UAV is outside env.x_lim before a decision");
  if (!(s.y >= c.y_lim.min && s.y <= c.y_lim.max))
    r["y"].fail("the UAV is outside env.y_lim before a decision");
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
  s.action_id = static_cast<int>(r["action"].integer(0, t.config.nb_actions - 1));
  s.action_vertex = u32(r["action_vertex"]);
  s.action_label = r["action_label"].string();
  s.tpg_score = r["tpg_score"].number();
  s.ppo_reward = r["ppo_reward"].number();
  s.ppo_return = r["ppo_return"].number();
  s.outcome = parse_outcome(r["outcome"]);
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
  if (version != kTraceFormatVersion)
    r["version"].fail("version " + std::to_string(version) + " is not supported (this tool reads " +
                      std::to_string(kTraceFormatVersion) + ")");
  static const char* const kKeys[] = {
      "format", "version",     "agent_hash",       "env",     "seed",
      "root",   "root_vertex", "observation_size", "outcome", "steps_taken",
      "final",  "tpg_score",   "ppo_return",       "steps",   nullptr};
  r.allow_only(kKeys);
  EpisodeTrace t;
  t.agent_hash = r["agent_hash"].string();
  if (!t.agent_hash.empty() &&
      (t.agent_hash.size() != 64 ||
       t.agent_hash.find_first_not_of("0123456789abcdef") != std::string::npos))
    r["agent_hash"].fail("expected 64 lowercase hex digits (an agent's SHA-256)");
  t.config = forest::forest_config_from_json(r["env"].json(), origin + " (field 'env')");
  t.seed = r["seed"].uint64();
  t.root = u32(r["root"]);
  t.root_vertex = parse_vertex(r["root_vertex"]);
  t.observation_size = static_cast<std::uint32_t>(r["observation_size"].integer(1, 65535));
  if (t.observation_size != static_cast<std::uint32_t>(t.config.n_lidar_beams))
    r["observation_size"].fail("must equal env.n_lidar_beams (" +
                               std::to_string(t.config.n_lidar_beams) + ")");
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
  for (std::size_t i = 0; i < n; ++i) read_step(steps.at(i), t);
  return t;
}

EpisodeTrace load_trace(const std::filesystem::path& path) {
  return trace_from_json(load_json_file(path), path.string());
}

}  // namespace tpgx::explain
