#include "core/tpg/gegelati_dot.hpp"

#include <graphviz/cgraph.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

#include "core/util/atomic_file.hpp"
#include "core/util/graphviz_lock.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {

namespace {

// libcgraph reports errors through a global callback; keep the last message for our error text.
std::string g_cgraph_error;
int capture_cgraph_error(char* message) {
  g_cgraph_error += message;
  return 0;
}

// libcgraph lists a node's out-edges by head node, not in file order; GEGELATI's tie rule needs
// file order, which the edges' creation sequence numbers keep.
std::vector<Agedge_t*> out_edges_in_file_order(Agraph_t* g, Agnode_t* n) {
  std::vector<Agedge_t*> edges;
  for (Agedge_t* e = agfstout(g, n); e; e = agnxtout(g, e)) edges.push_back(e);
  std::sort(edges.begin(), edges.end(),
            [](Agedge_t* x, Agedge_t* y) { return AGSEQ(x) < AGSEQ(y); });
  return edges;
}

struct GraphCloser {
  void operator()(Agraph_t* g) const { agclose(g); }
};

std::string attr(void* obj, const char* name) {
  char* v = agget(obj, const_cast<char*>(name));
  return v ? std::string(v) : std::string();
}

// "T12" -> 12, or -1 when the name is not <prefix><digits>.
long long numbered(const char* name, char prefix) {
  if (!name || name[0] != prefix || !name[1]) return -1;
  long long v = 0;
  for (const char* p = name + 1; *p; ++p) {
    if (*p < '0' || *p > '9') return -1;
    v = v * 10 + (*p - '0');
    if (v > (1LL << 40)) return -1;
  }
  return v;
}

std::vector<std::string> split_lines(const std::string& label) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i < label.size();) {
    if (label.compare(i, 6, "&#92;n") == 0) {
      out.push_back(cur), cur.clear(), i += 6;
    } else if (label.compare(i, 2, "\\n") == 0) {
      out.push_back(cur), cur.clear(), i += 2;
    } else if (label[i] == '\n') {
      out.push_back(cur), cur.clear(), i += 1;
    } else {
      cur.push_back(label[i++]);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// "instr|dest&src0|loc0#src1|loc1"
Line parse_line(const std::string& text, const std::string& where) {
  long long v[6];
  char sep[5];
  int consumed = 0;
  const int n =
      std::sscanf(text.c_str(), "%lld%c%lld%c%lld%c%lld%c%lld%c%lld%n", &v[0], &sep[0], &v[1],
                  &sep[1], &v[2], &sep[2], &v[3], &sep[3], &v[4], &sep[4], &v[5], &consumed);
  if (n != 11 || sep[0] != '|' || sep[1] != '&' || sep[2] != '|' || sep[3] != '#' ||
      sep[4] != '|' || static_cast<std::size_t>(consumed) != text.size())
    throw ConfigError(where + ": program line '" + text +
                      "' is not of the form instr|dest&src|loc#src|loc");
  for (long long x : v)
    if (x < 0 || x > 65535)
      throw ConfigError(where + ": program line '" + text + "' has a value out of range");
  if (v[0] > 255 || v[1] > 255 || v[2] > 255 || v[4] > 255)
    throw ConfigError(where + ": program line '" + text + "' has a value out of range");
  Line line;
  line.instruction = static_cast<std::uint8_t>(v[0]);
  line.destination = static_cast<std::uint8_t>(v[1]);
  line.operands[0] = {static_cast<std::uint8_t>(v[2]), static_cast<std::uint16_t>(v[3])};
  line.operands[1] = {static_cast<std::uint8_t>(v[4]), static_cast<std::uint16_t>(v[5])};
  return line;
}

// The "//c0|c1|...|" comments after program nodes: libcgraph drops comments, so read them here.
std::map<long long, std::vector<double>> program_constants(const std::string& text) {
  std::map<long long, std::vector<double>> out;
  static const std::regex re(R"(^\s*P(\d+)\s*\[[^\]]*\]\s*//([-0-9|. ]*)\s*$)");
  std::istringstream in(text);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (line.find("//") == std::string::npos || !std::regex_match(line, m, re)) continue;
    std::vector<double> values;
    std::stringstream cells(m[2].str());
    std::string cell;
    while (std::getline(cells, cell, '|'))
      if (!cell.empty()) values.push_back(std::strtod(cell.c_str(), nullptr));
    out[std::stoll(m[1].str())] = std::move(values);
  }
  return out;
}

}  // namespace

Agent import_gegelati_dot_text(const std::string& text, const std::string& origin,
                               const GegelatiImportOptions& options) {
  std::unique_ptr<Agraph_t, GraphCloser> graph;
  {
    std::lock_guard<std::mutex> lock(graphviz_mutex());  // Graphviz is not thread-safe
    g_cgraph_error.clear();
    agseterrf(capture_cgraph_error);
    graph.reset(agmemread(text.c_str()));
    agseterrf(nullptr);
    if (!graph) {
      std::string msg = g_cgraph_error;
      while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
      throw ConfigError(origin + ": not a readable DOT graph" + (msg.empty() ? "" : ": " + msg));
    }
  }
  Agraph_t* g = graph.get();
  const auto constants = program_constants(text);

  Agent a;
  a.instruction_names = study_instruction_names();
  a.nb_registers = options.nb_registers;
  a.nb_constants = options.nb_constants;
  a.observation_size = options.observation_size;
  a.provenance = {{"source", "gegelati-dot"}, {"file", origin}};

  // Teams by T number; action vertices by label in order of first appearance.
  std::map<long long, Agnode_t*> team_nodes;
  std::map<std::string, std::uint32_t> action_of_label;
  std::map<Agnode_t*, std::uint32_t> action_of_node;
  for (Agnode_t* n = agfstnode(g); n; n = agnxtnode(g, n)) {
    const char* name = agnameof(n);
    if (numbered(name, 'T') >= 0) {
      team_nodes[numbered(name, 'T')] = n;
    } else if (numbered(name, 'A') >= 0) {
      const std::string label = attr(n, "label");
      char* end = nullptr;
      const long id = std::strtol(label.c_str(), &end, 10);
      if (label.empty() || *end != '\0' || id < 0 || id > (1 << 20))
        throw ConfigError(origin + ": action node " + name + " has label '" + label +
                          "', expected an action id");
      auto [it, inserted] =
          action_of_label.emplace(label, static_cast<std::uint32_t>(a.actions.size()));
      if (inserted) a.actions.push_back({static_cast<int>(id), label});
      action_of_node[n] = it->second;
    }
  }
  std::map<long long, std::uint32_t> team_index;
  for (const auto& [number, node] : team_nodes) {
    (void)node;
    const std::uint32_t index = static_cast<std::uint32_t>(team_index.size());
    team_index[number] = index;
  }
  a.teams.resize(team_nodes.size());

  std::map<Agnode_t*, std::uint32_t> program_of_node;
  auto program_for = [&](Agnode_t* p) -> std::uint32_t {
    auto found = program_of_node.find(p);
    if (found != program_of_node.end()) return found->second;
    const std::string pname = agnameof(p);
    Program prog;
    bool have_lines = false;
    for (Agedge_t* e : out_edges_in_file_order(g, p)) {
      Agnode_t* head = aghead(e);
      if (numbered(agnameof(head), 'I') < 0) continue;
      for (const std::string& l : split_lines(attr(head, "label")))
        prog.lines.push_back(parse_line(l, origin + ": " + agnameof(head)));
      have_lines = true;
      break;
    }
    if (!have_lines) throw ConfigError(origin + ": program " + pname + " has no instruction node");
    auto c = constants.find(numbered(pname.c_str(), 'P'));
    if (c != constants.end()) prog.constants = c->second;
    prog.constants.resize(static_cast<std::size_t>(a.nb_constants), 0.0);
    const std::uint32_t index = static_cast<std::uint32_t>(a.programs.size());
    a.programs.push_back(std::move(prog));
    program_of_node[p] = index;
    return index;
  };
  // A program's destination: its first out-edge that is not to an instruction node.
  auto destination_of = [&](Agnode_t* p) -> VertexRef {
    for (Agedge_t* e : out_edges_in_file_order(g, p)) {
      Agnode_t* head = aghead(e);
      const char* hn = agnameof(head);
      if (numbered(hn, 'T') >= 0) return {VertexRef::kTeam, team_index.at(numbered(hn, 'T'))};
      auto act = action_of_node.find(head);
      if (act != action_of_node.end()) return {VertexRef::kAction, act->second};
    }
    throw ConfigError(origin + ": program " + std::string(agnameof(p)) + " leads nowhere");
  };
  for (const auto& [number, node] : team_nodes) {
    Team& team = a.teams[team_index[number]];
    for (Agedge_t* e : out_edges_in_file_order(g, node)) {
      Agnode_t* p = aghead(e);
      if (numbered(agnameof(p), 'P') < 0)
        throw ConfigError(origin + ": edge T" + std::to_string(number) + " -> " + agnameof(p) +
                          " does not lead to a program node");
      team.edges.push_back({program_for(p), destination_of(p)});
    }
  }
  a.roots = compute_roots(a);
  try {
    validate_agent(a);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin + ": inconsistent agent: " + e.what());
  }
  return a;
}

Agent import_gegelati_dot(const std::filesystem::path& path, const GegelatiImportOptions& options) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw ConfigError(e.what());
  }
  return import_gegelati_dot_text(text, path.string(), options);
}

}  // namespace tpgx::tpg
