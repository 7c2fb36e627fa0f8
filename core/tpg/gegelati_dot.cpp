#include "core/tpg/gegelati_dot.hpp"

#include <graphviz/cgraph.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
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

// The line (1-based) where node `name` is first declared or used, for error messages; 0 when the
// text does not show it at the start of a line.
std::size_t line_of_node(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::size_t at = line.find_first_not_of(" \t");
    if (at == std::string::npos || line.compare(at, name.size(), name) != 0) continue;
    const char next = at + name.size() < line.size() ? line[at + name.size()] : ' ';
    if (next == ' ' || next == '\t' || next == '[' || next == ';') return number;
  }
  return 0;
}

// "FILE:LINE: node NAME" (the line when it can be found).
std::string node_where(const std::string& origin, const std::string& text,
                       const std::string& name) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  std::string where = origin;
  if (const std::size_t line = line_of_node(text, name))
    where.append(":").append(std::to_string(line));
  return where.append(": node ").append(name);
}

struct ProgramConstants {
  std::vector<double> values;
  std::size_t line = 0;
};

// The "//c0|c1|...|" comments after program nodes: libcgraph drops comments, so read them here.
// Every cell must be a finite number (GEGELATI writes integers).
std::map<long long, ProgramConstants> program_constants(const std::string& text,
                                                        const std::string& origin) {
  std::map<long long, ProgramConstants> out;
  static const std::regex re(R"(^\s*P(\d+)\s*\[[^\]]*\]\s*//(.*)$)");
  std::istringstream in(text);
  std::string line;
  std::smatch m;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.find("//") == std::string::npos || !std::regex_match(line, m, re)) continue;
    const std::string where = origin + ":" + std::to_string(number) + ": node P" + m[1].str();
    ProgramConstants c;
    c.line = number;
    std::stringstream cells(m[2].str());
    std::string cell;
    while (std::getline(cells, cell, '|')) {
      const std::size_t first = cell.find_first_not_of(" \t\r");
      if (first == std::string::npos) continue;
      cell = cell.substr(first, cell.find_last_not_of(" \t\r") - first + 1);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(v))
        throw ConfigError(where + ": constant '" + cell + "' is not a finite number");
      c.values.push_back(v);
    }
    if (m[1].str().size() > 12) throw ConfigError(where + ": program number too large");
    out[std::stoll(m[1].str())] = std::move(c);
  }
  return out;
}

// A cycle between teams (GEGELATI's graphs never have one), as the path of team indices that
// closes it (its last index appears earlier too); empty when the graph is acyclic. Depth first
// with an explicit stack: a file may chain any number of teams.
std::vector<std::uint32_t> find_team_cycle(const Agent& a) {
  std::vector<char> state(a.teams.size(), 0);  // 0 unseen, 1 on the path, 2 done
  for (std::uint32_t root = 0; root < a.teams.size(); ++root) {
    if (state[root]) continue;
    std::vector<std::pair<std::uint32_t, std::size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [team, next_edge] = stack.back();
      const std::vector<Edge>& edges = a.teams[team].edges;
      if (next_edge == edges.size()) {
        state[team] = 2;
        stack.pop_back();
        continue;
      }
      const VertexRef to = edges[next_edge++].destination;
      if (!to.is_team() || state[to.index] == 2) continue;
      if (state[to.index] == 1) {
        std::vector<std::uint32_t> path;
        for (const auto& frame : stack) path.push_back(frame.first);
        path.push_back(to.index);
        return path;
      }
      state[to.index] = 1;
      stack.push_back({to.index, 0});
    }
  }
  return {};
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
  const auto constants = program_constants(text, origin);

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
    } else if (numbered(name, 'P') >= 0 || numbered(name, 'I') >= 0) {
      // Programs and their instructions are read from the teams' edges below.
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
    } else {
      throw ConfigError(node_where(origin, text, name) +
                        ": not a team (T), program (P), instruction (I) or action (A) node");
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
      const std::string where = node_where(origin, text, agnameof(head));
      for (const std::string& l : split_lines(attr(head, "label")))
        prog.lines.push_back(parse_line(l, where));
      if (prog.lines.empty())
        throw ConfigError(where + ": its label holds no program line (program " + pname + ")");
      have_lines = true;
      break;
    }
    if (!have_lines)
      throw ConfigError(node_where(origin, text, pname) + ": program has no instruction node");
    auto c = constants.find(numbered(pname.c_str(), 'P'));
    if (c != constants.end()) {
      if (c->second.values.size() != static_cast<std::size_t>(a.nb_constants))
        throw ConfigError(origin + ":" + std::to_string(c->second.line) + ": node " + pname + ": " +
                          std::to_string(c->second.values.size()) +
                          " constants in its comment, expected " + std::to_string(a.nb_constants));
      prog.constants = c->second.values;
    }
    prog.constants.resize(static_cast<std::size_t>(a.nb_constants), 0.0);
    const std::uint32_t index = static_cast<std::uint32_t>(a.programs.size());
    a.programs.push_back(std::move(prog));
    program_of_node[p] = index;
    return index;
  };
  // A program's destination: its first out-edge that is not to an instruction node.
  // A program's edges go to its instruction node and to teams or actions, nothing else.
  auto destination_of = [&](Agnode_t* p) -> VertexRef {
    std::optional<VertexRef> destination;
    for (Agedge_t* e : out_edges_in_file_order(g, p)) {
      Agnode_t* head = aghead(e);
      const char* hn = agnameof(head);
      auto act = action_of_node.find(head);
      if (numbered(hn, 'I') >= 0) continue;
      if (numbered(hn, 'T') < 0 && act == action_of_node.end())
        throw ConfigError(node_where(origin, text, agnameof(p)) + ": edge " + agnameof(p) + " -> " +
                          hn + " leads to neither a team nor an action");
      if (destination) continue;  // GEGELATI writes one; the first one counts
      destination = numbered(hn, 'T') >= 0
                        ? VertexRef{VertexRef::kTeam, team_index.at(numbered(hn, 'T'))}
                        : VertexRef{VertexRef::kAction, act->second};
    }
    if (!destination)
      throw ConfigError(node_where(origin, text, agnameof(p)) + ": program leads nowhere");
    return *destination;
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
  // Edges out of action or instruction nodes mean nothing in GEGELATI's format.
  for (Agnode_t* n = agfstnode(g); n; n = agnxtnode(g, n)) {
    const char* name = agnameof(n);
    if (numbered(name, 'A') < 0 && numbered(name, 'I') < 0) continue;
    if (Agedge_t* e = agfstout(g, n))
      throw ConfigError(node_where(origin, text, name) + ": edge " + name + " -> " +
                        agnameof(aghead(e)) + " (nothing leaves an action or instruction node)");
  }
  if (const std::vector<std::uint32_t> path = find_team_cycle(a); !path.empty()) {
    std::map<std::uint32_t, long long> number_of;
    for (const auto& [number, index] : team_index) number_of[index] = number;
    std::string cycle;
    for (auto it = std::find(path.begin(), path.end(), path.back()); it != path.end(); ++it)
      cycle.append(cycle.empty() ? "T" : " -> T").append(std::to_string(number_of[*it]));
    const std::string closing = std::string("T").append(std::to_string(number_of[path.back()]));
    throw ConfigError(node_where(origin, text, closing) + ": the teams form a cycle (" + cycle +
                      "); a TPG is acyclic");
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
