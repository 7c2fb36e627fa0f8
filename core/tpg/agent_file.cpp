#include "core/tpg/agent_file.hpp"

#include <stdexcept>

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/sha256.hpp"

namespace tpgx::tpg {

using nlohmann::json;

namespace {

json vertex_to_json(VertexRef v) {
  return v.is_team() ? json{{"team", v.index}} : json{{"action", v.index}};
}

json body_to_json(const Agent& a) {
  json doc;
  doc["format"] = kAgentFormatName;
  doc["version"] = kAgentFormatVersion;
  doc["instruction_set"] = a.instruction_names;
  doc["nb_registers"] = a.nb_registers;
  doc["nb_constants"] = a.nb_constants;
  doc["observation_size"] = a.observation_size;
  json actions = json::array();
  for (const ActionVertex& v : a.actions) actions.push_back({{"id", v.id}, {"label", v.label}});
  doc["actions"] = std::move(actions);
  json programs = json::array();
  for (const Program& p : a.programs) {
    json lines = json::array();
    for (const Line& l : p.lines) {
      json row = json::array({l.instruction, l.destination});
      for (const Operand& o : l.operands) {
        row.push_back(o.source);
        row.push_back(o.location);
      }
      lines.push_back(std::move(row));
    }
    programs.push_back({{"constants", p.constants}, {"lines", std::move(lines)}});
  }
  doc["programs"] = std::move(programs);
  json teams = json::array();
  for (const Team& t : a.teams) {
    json edges = json::array();
    for (const Edge& e : t.edges)
      edges.push_back({{"program", e.program}, {"to", vertex_to_json(e.destination)}});
    teams.push_back({{"edges", std::move(edges)}});
  }
  doc["teams"] = std::move(teams);
  json roots = json::array();
  for (VertexRef r : a.roots) roots.push_back(vertex_to_json(r));
  doc["roots"] = std::move(roots);
  doc["provenance"] = a.provenance;
  return doc;
}

// Strict typed access with errors naming the JSON path.
struct Reader {
  const std::string& origin;
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(origin + ": field '" + path + "': " + what);
  }
  const json& field(const json& obj, const char* key, const std::string& path) const {
    if (!obj.is_object()) fail(path, "expected a JSON object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(path.empty() ? key : path + "." + key, "missing");
    return *it;
  }
  long long integer(const json& v, const std::string& path, long long lo, long long hi) const {
    if (!v.is_number_integer()) fail(path, "expected an integer, got " + v.dump());
    // Compared as written: an unsigned value above INT64_MAX would read as a negative one.
    const bool above =
        v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
    const long long x = above ? hi : v.get<long long>();
    if (above || x < lo || x > hi)
      fail(path, "value " + v.dump() + " outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    return x;
  }
  const json& array(const json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, "expected an array");
    return v;
  }
  VertexRef vertex(const json& v, const std::string& path) const {
    if (!v.is_object() || v.size() != 1) fail(path, R"(expected {"team": N} or {"action": N})");
    if (v.contains("team"))
      return {VertexRef::kTeam,
              static_cast<std::uint32_t>(integer(v["team"], path + ".team", 0, UINT32_MAX >> 1))};
    if (v.contains("action"))
      return {VertexRef::kAction, static_cast<std::uint32_t>(
                                      integer(v["action"], path + ".action", 0, UINT32_MAX >> 1))};
    fail(path, R"(expected {"team": N} or {"action": N})");
  }
};

}  // namespace

std::string agent_hash(const Agent& a) { return sha256_hex(body_to_json(a).dump()); }

json agent_to_json(const Agent& a) {
  json doc = body_to_json(a);
  doc["content_hash"] = sha256_hex(doc.dump());
  return doc;
}

Agent agent_from_json(const json& doc, const std::string& origin) {
  Reader r{origin};
  if (!doc.is_object()) throw ConfigError(origin + ": not an agent file (expected a JSON object)");
  if (!doc.contains("format") || doc["format"] != kAgentFormatName)
    r.fail("format", std::string("expected \"") + kAgentFormatName + "\"");
  const long long version = r.integer(r.field(doc, "version", ""), "version", 0, 1 << 30);
  if (version != kAgentFormatVersion)
    r.fail("version", "unsupported version " + std::to_string(version) + " (this tool reads " +
                          std::to_string(kAgentFormatVersion) + ")");
  static const char* known[] = {
      "format",  "version",  "instruction_set", "nb_registers", "nb_constants", "observation_size",
      "actions", "programs", "teams",           "roots",        "provenance",   "content_hash"};
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) r.fail(it.key(), "unknown key");
  }
  Agent a;
  a.instruction_names.clear();
  for (const json& n : r.array(r.field(doc, "instruction_set", ""), "instruction_set")) {
    if (!n.is_string()) r.fail("instruction_set", "expected instruction names");
    a.instruction_names.push_back(n.get<std::string>());
  }
  a.nb_registers =
      static_cast<int>(r.integer(r.field(doc, "nb_registers", ""), "nb_registers", 1, 256));
  a.nb_constants =
      static_cast<int>(r.integer(r.field(doc, "nb_constants", ""), "nb_constants", 0, 65535));
  a.observation_size = static_cast<int>(
      r.integer(r.field(doc, "observation_size", ""), "observation_size", 1, 65535));

  const json& actions = r.array(r.field(doc, "actions", ""), "actions");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::string p = "actions[" + std::to_string(i) + "]";
    ActionVertex v;
    v.id = static_cast<int>(r.integer(r.field(actions[i], "id", p), p + ".id", 0, 1 << 20));
    const json& label = r.field(actions[i], "label", p);
    if (!label.is_string()) r.fail(p + ".label", "expected a string");
    v.label = label.get<std::string>();
    a.actions.push_back(std::move(v));
  }
  const json& programs = r.array(r.field(doc, "programs", ""), "programs");
  const int max_loc = 65535;
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const std::string p = "programs[" + std::to_string(i) + "]";
    Program prog;
    for (const json& c : r.array(r.field(programs[i], "constants", p), p + ".constants")) {
      if (!c.is_number()) r.fail(p + ".constants", "expected numbers");
      prog.constants.push_back(c.get<double>());
    }
    const json& lines = r.array(r.field(programs[i], "lines", p), p + ".lines");
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const std::string lp = p + ".lines[" + std::to_string(l) + "]";
      const json& row = r.array(lines[l], lp);
      if (row.size() != 2 + 2 * kMaxOperands)
        r.fail(lp, "expected [instruction, destination, source0, location0, source1, location1] (" +
                       std::to_string(2 + 2 * kMaxOperands) + " integers), got " +
                       std::to_string(row.size()) + " values");
      Line line;
      line.instruction = static_cast<std::uint8_t>(r.integer(row[0], lp + "[0]", 0, 255));
      line.destination = static_cast<std::uint8_t>(r.integer(row[1], lp + "[1]", 0, 255));
      for (int k = 0; k < kMaxOperands; ++k) {
        line.operands[k].source = static_cast<std::uint8_t>(
            r.integer(row[2 + 2 * k], lp + "[" + std::to_string(2 + 2 * k) + "]", 0, 255));
        line.operands[k].location = static_cast<std::uint16_t>(
            r.integer(row[3 + 2 * k], lp + "[" + std::to_string(3 + 2 * k) + "]", 0, max_loc));
      }
      prog.lines.push_back(line);
    }
    a.programs.push_back(std::move(prog));
  }
  const json& teams = r.array(r.field(doc, "teams", ""), "teams");
  for (std::size_t i = 0; i < teams.size(); ++i) {
    const std::string p = "teams[" + std::to_string(i) + "]";
    Team t;
    const json& edges = r.array(r.field(teams[i], "edges", p), p + ".edges");
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const std::string ep = p + ".edges[" + std::to_string(e) + "]";
      Edge edge;
      edge.program = static_cast<std::uint32_t>(
          r.integer(r.field(edges[e], "program", ep), ep + ".program", 0, UINT32_MAX >> 1));
      edge.destination = r.vertex(r.field(edges[e], "to", ep), ep + ".to");
      t.edges.push_back(edge);
    }
    a.teams.push_back(std::move(t));
  }
  const json& roots = r.array(r.field(doc, "roots", ""), "roots");
  for (std::size_t i = 0; i < roots.size(); ++i)
    a.roots.push_back(r.vertex(roots[i], "roots[" + std::to_string(i) + "]"));
  if (doc.contains("provenance")) {
    if (!doc["provenance"].is_object()) r.fail("provenance", "expected a JSON object");
    a.provenance = doc["provenance"];
  }
  try {
    validate_agent(a);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin + ": inconsistent agent: " + e.what());
  }
  if (doc.contains("content_hash")) {
    if (!doc["content_hash"].is_string()) r.fail("content_hash", "expected a string");
    const std::string expected = doc["content_hash"].get<std::string>();
    const std::string actual = agent_hash(a);
    if (expected != actual)
      r.fail("content_hash",
             "does not match the content (" + actual + "): the file was edited or damaged");
  }
  return a;
}

std::string agent_file_text(const Agent& agent) { return agent_to_json(agent).dump(1) + "\n"; }

void save_agent(const Agent& agent, const std::filesystem::path& path) {
  write_file_atomic(path, agent_file_text(agent));
}

Agent load_agent(const std::filesystem::path& path) {
  return agent_from_json(load_json_file(path), path.string());
}

}  // namespace tpgx::tpg
