#include "core/tpg/agent_file.hpp"

#include <stdexcept>

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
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

// {"team": N} or {"action": N}.
VertexRef read_vertex(const JsonReader& v) {
  constexpr std::int64_t kMaxIndex = UINT32_MAX >> 1;
  const char* shape = R"(expected {"team": N} or {"action": N})";
  if (!v.json().is_object() || v.json().size() != 1) v.fail(shape);
  if (v.has("team"))
    return {VertexRef::kTeam, static_cast<std::uint32_t>(v["team"].integer(0, kMaxIndex))};
  if (v.has("action"))
    return {VertexRef::kAction, static_cast<std::uint32_t>(v["action"].integer(0, kMaxIndex))};
  v.fail(shape);
}

}  // namespace

std::string agent_hash(const Agent& a) { return sha256_hex(body_to_json(a).dump()); }

json agent_to_json(const Agent& a) {
  json doc = body_to_json(a);
  doc["content_hash"] = sha256_hex(doc.dump());
  return doc;
}

Agent agent_from_json(const json& doc, const std::string& origin) {
  return agent_from_json(JsonReader(doc, origin));
}

Agent agent_from_json(const JsonReader& in) {
  const json& doc = in.json();
  if (!doc.is_object()) in.fail("not an agent file (expected a JSON object)");
  if (!doc.contains("format") || doc["format"] != kAgentFormatName)
    in["format"].fail(std::string("expected \"") + kAgentFormatName + "\"");
  const std::int64_t version = in["version"].integer(0, 1 << 30);
  if (version != kAgentFormatVersion)
    in["version"].fail("unsupported version " + std::to_string(version) + " (this tool reads " +
                       std::to_string(kAgentFormatVersion) + ")");
  static const char* const known[] = {
      "format",  "version",  "instruction_set", "nb_registers", "nb_constants", "observation_size",
      "actions", "programs", "teams",           "roots",        "provenance",   "content_hash",
      nullptr};
  in.allow_only(known);
  Agent a;
  a.instruction_names.clear();
  const JsonReader names = in["instruction_set"];
  for (std::size_t i = 0, n = names.array_size(); i < n; ++i)
    a.instruction_names.push_back(names.at(i).string());
  a.nb_registers = static_cast<int>(in["nb_registers"].integer(1, 256));
  a.nb_constants = static_cast<int>(in["nb_constants"].integer(0, 65535));
  a.observation_size = static_cast<int>(in["observation_size"].integer(1, 65535));

  const JsonReader actions = in["actions"];
  for (std::size_t i = 0, n = actions.array_size(); i < n; ++i) {
    const JsonReader action = actions.at(i);
    ActionVertex v;
    v.id = static_cast<int>(action["id"].integer(0, 1 << 20));
    v.label = action["label"].string();
    a.actions.push_back(std::move(v));
  }
  const JsonReader programs = in["programs"];
  constexpr std::int64_t kMaxLocation = 65535;
  for (std::size_t i = 0, n = programs.array_size(); i < n; ++i) {
    const JsonReader program = programs.at(i);
    Program prog;
    const JsonReader constants = program["constants"];
    for (std::size_t c = 0, nc = constants.array_size(); c < nc; ++c)
      prog.constants.push_back(constants.at(c).real());
    const JsonReader lines = program["lines"];
    for (std::size_t l = 0, nl = lines.array_size(); l < nl; ++l) {
      const JsonReader row = lines.at(l);
      constexpr std::size_t kRowSize = 2 + 2 * kMaxOperands;
      if (row.array_size() != kRowSize)
        row.fail("expected [instruction, destination, source0, location0, source1, location1] (" +
                 std::to_string(kRowSize) + " integers), got " + std::to_string(row.json().size()) +
                 " values");
      Line line;
      line.instruction = static_cast<std::uint8_t>(row.at(0).integer(0, 255));
      line.destination = static_cast<std::uint8_t>(row.at(1).integer(0, 255));
      for (int k = 0; k < kMaxOperands; ++k) {
        const auto column = static_cast<std::size_t>(2 + 2 * k);
        line.operands[k].source = static_cast<std::uint8_t>(row.at(column).integer(0, 255));
        line.operands[k].location =
            static_cast<std::uint16_t>(row.at(column + 1).integer(0, kMaxLocation));
      }
      prog.lines.push_back(line);
    }
    a.programs.push_back(std::move(prog));
  }
  const JsonReader teams = in["teams"];
  for (std::size_t i = 0, n = teams.array_size(); i < n; ++i) {
    Team t;
    const JsonReader edges = teams.at(i)["edges"];
    for (std::size_t e = 0, ne = edges.array_size(); e < ne; ++e) {
      const JsonReader edge_in = edges.at(e);
      Edge edge;
      edge.program = static_cast<std::uint32_t>(edge_in["program"].integer(0, UINT32_MAX >> 1));
      edge.destination = read_vertex(edge_in["to"]);
      t.edges.push_back(edge);
    }
    a.teams.push_back(std::move(t));
  }
  const JsonReader roots = in["roots"];
  for (std::size_t i = 0, n = roots.array_size(); i < n; ++i)
    a.roots.push_back(read_vertex(roots.at(i)));
  if (in.has("provenance")) {
    in["provenance"].expect_object();
    a.provenance = doc["provenance"];
  }
  try {
    validate_agent(a);
  } catch (const std::invalid_argument& e) {
    in.fail(std::string("inconsistent agent: ") + e.what());
  }
  if (in.has("content_hash")) {
    const std::string expected = in["content_hash"].string();
    const std::string actual = agent_hash(a);
    if (expected != actual)
      in["content_hash"].fail("does not match the content (" + actual +
                              "): the file was edited or damaged");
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
