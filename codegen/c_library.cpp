#include "codegen/c_library.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "codegen/support_files.hpp"
#include "core/util/json_config.hpp"
#include "explain/episode.hpp"

namespace tpgx::codegen {

using tpg::VertexRef;

namespace {

void check_prefix(const std::string& prefix) {
  const auto bad = [&](const std::string& why) {
    throw ConfigError("--name: '" + prefix + "' " + why);
  };
  if (prefix.empty() || prefix.size() > 31) bad("must have 1 to 31 characters");
  if (!(std::isalpha(static_cast<unsigned char>(prefix[0])) || prefix[0] == '_'))
    bad("must start with a letter or '_'");
  for (char c : prefix)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      bad("may hold only letters, digits and '_' (it names C functions and files)");
  if (prefix[0] == '_' && (prefix.size() == 1 || prefix[1] == '_' ||
                           std::isupper(static_cast<unsigned char>(prefix[1]))))
    bad("is reserved to the C implementation (leading _ followed by _ or a capital)");
}

// Teams reached from `roots`, in an order where every team comes before the teams it points to.
std::vector<std::uint32_t> reached_teams(const tpg::Agent& agent,
                                         const std::vector<VertexRef>& roots) {
  std::vector<char> reached(agent.teams.size(), 0);
  std::vector<std::uint32_t> stack;
  for (VertexRef r : roots)
    if (r.is_team()) stack.push_back(r.index);
  while (!stack.empty()) {
    const std::uint32_t t = stack.back();
    stack.pop_back();
    if (reached[t]) continue;
    reached[t] = 1;
    for (const tpg::Edge& e : agent.teams[t].edges)
      if (e.destination.is_team()) stack.push_back(e.destination.index);
  }
  std::vector<std::uint32_t> order;
  for (std::uint32_t t : tpg::topological_team_order(agent))
    if (reached[t]) order.push_back(t);
  return order;
}

std::uint32_t path_id(const GeneratedLibrary& lib, VertexRef v) {
  return v.is_team() ? v.index : lib.agent_teams + v.index;
}

// "agent root 3", "all 56 agent roots" or "agent roots 4, 2".
std::string roots_text(const std::vector<std::uint32_t>& roots) {
  bool identity = roots.size() > 1;
  for (std::uint32_t k = 0; k < roots.size(); ++k) identity = identity && roots[k] == k;
  if (identity) return "all " + std::to_string(roots.size()) + " agent roots";
  std::string s = roots.size() == 1 ? "agent root" : "agent roots";
  for (std::size_t k = 0; k < roots.size(); ++k) {
    s += k ? ", " : " ";
    s += std::to_string(roots[k]);
  }
  return s;
}

// Breaks a declaration after ", " where it would pass 100 columns, aligned after its '('.
std::string wrapped(const std::string& declaration) {
  const std::size_t open = declaration.find('(');
  std::string out, line;
  std::size_t start = 0;
  while (start < declaration.size()) {
    std::size_t comma = declaration.find(", ", start);
    const std::string piece = declaration.substr(
        start, comma == std::string::npos ? std::string::npos : comma + 2 - start);
    if (!line.empty() && line.size() + piece.size() > 100) {
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
      line.assign(open + 1, ' ');
    }
    line += piece;
    start = comma == std::string::npos ? declaration.size() : comma + 2;
  }
  return out + line;
}

// How the decision function obtains a program's ranked bid.
enum class BidSource { kCall, kTeamLocal, kMemo };

struct Emitter {
  const tpg::Agent& agent;
  GeneratedLibrary& lib;
  std::map<std::uint32_t, const CProgram*> by_index;
  std::map<std::uint32_t, BidSource> source;  // programs with a function
  std::string type;

  std::string vertex_comment(VertexRef v) const {
    std::ostringstream s;
    s << explain::vertex_name(v);
    if (!v.is_team()) s << " (action " << agent.actions[v.index].id << ")";
    return s.str();
  }

  // Statements that leave edge `e`'s ranked bid in `bid`; `seen` holds the programs whose
  // team-local value this team already computed.
  void bid_statements(std::ostream& s, const tpg::Edge& e, std::set<std::uint32_t>& seen) const {
    const CProgram& p = *by_index.at(e.program);
    if (p.constant) {
      const double ranked =
          std::isnan(p.constant_bid) ? -std::numeric_limits<double>::infinity() : p.constant_bid;
      s << "  bid = " << c_literal(ranked, lib.options.precision) << ";\n";
      return;
    }
    const std::uint32_t n = e.program;
    const std::string& call = p.function_name;
    switch (source.at(n)) {
      case BidSource::kCall:
        s << "  bid = " << call << "(in);\n  if (isnan(bid)) bid = -INFINITY;\n";
        return;
      case BidSource::kTeamLocal:
        if (seen.insert(n).second)
          s << "  m" << n << " = " << call << "(in);\n  if (isnan(m" << n << ")) m" << n
            << " = -INFINITY;\n";
        s << "  bid = m" << n << ";\n";
        return;
      case BidSource::kMemo:
        s << "  if (!h" << n << ") {\n    m" << n << " = " << call << "(in);\n    if (isnan(m" << n
          << ")) m" << n << " = -INFINITY;\n    h" << n << " = 1;\n  }\n  bid = m" << n << ";\n";
        return;
    }
  }

  // Leaves the decision for vertex `v`: a jump to its team's block, or the action's return.
  void go_to(std::ostream& s, VertexRef v, const char* indent, bool first_vertex) const {
    if (v.is_team()) {
      s << indent << "goto t" << v.index << ";\n";
      return;
    }
    if (lib.options.path) {
      const char* slot = first_vertex ? "0" : "n";
      s << indent << "if (path) {\n"
        << indent << "  path[" << slot << "] = " << path_id(lib, v) << ";\n"
        << indent << "  *path_length = " << slot << " + 1;\n"
        << indent << "}\n";
    }
    s << indent << "return " << agent.actions[v.index].id << "; /* " << vertex_comment(v)
      << " */\n";
  }

  std::string team_block(const TeamPlan& plan) const {
    const tpg::Team& team = agent.teams[plan.team];
    std::ostringstream s;
    s << "t" << plan.team << ": /* team " << plan.team << ": " << team.edges.size() << " edges";
    if (!plan.runs_bids) s << ", all to " << vertex_comment(plan.next[0]) << ": no bid matters";
    s << " */\n";
    if (lib.options.path) s << "  if (path) path[n] = " << plan.team << ";\n  ++n;\n";
    if (!plan.runs_bids) {
      go_to(s, plan.next[0], "  ", false);
      return s.str();
    }
    std::set<std::uint32_t> seen;
    for (std::size_t i = 0; i < team.edges.size(); ++i) {
      const tpg::Edge& e = team.edges[i];
      s << "  /* edge " << i << ": program " << e.program << " -> " << vertex_comment(e.destination)
        << " */\n";
      bid_statements(s, e, seen);
      if (i == 0)
        s << "  best = bid;\n  win = 0;\n";
      else
        s << "  if (bid >= best) {\n    best = bid;\n    win = " << i << ";\n  }\n";
    }
    // Edges grouped by destination; the last destination is the switch's default.
    s << "  switch (win) {\n";
    for (std::size_t d = 0; d < plan.next.size(); ++d) {
      const bool last = d + 1 == plan.next.size();
      for (std::size_t i = 0; i < team.edges.size() && !last; ++i)
        if (team.edges[i].destination == plan.next[d]) s << "    case " << i << ":\n";
      if (last) s << "    default:\n";
      go_to(s, plan.next[d], "      ", false);
    }
    s << "  }\n";
    return s.str();
  }

  std::string run_function() const {
    const bool path = lib.options.path;
    const std::string& prefix = lib.options.prefix;
    std::ostringstream s;
    s << "/* One decision from emitted root `root_index`. Every local lives on the caller's "
         "stack;\n"
         "   m<p>/h<p> remember the bid of program p, which several teams of one path share. */\n";
    std::string signature = "static int " + prefix + "_run(int root_index, const " + type + "* in";
    if (path) signature += ", int* path, int* path_length";
    s << wrapped(signature + ") {") << "\n";
    const bool any_bids = std::any_of(lib.plans.begin(), lib.plans.end(),
                                      [](const TeamPlan& p) { return p.runs_bids; });
    if (any_bids) s << "  " << type << " bid = 0, best = 0;\n  int win = 0;\n";
    if (path && !lib.plans.empty()) s << "  int n = 0;\n";
    for (const auto& [program, how] : source) {
      if (how == BidSource::kCall) continue;
      s << "  " << type << " m" << program << " = 0;\n";
      if (how == BidSource::kMemo) s << "  int h" << program << " = 0;\n";
    }
    if (source.empty()) s << "  (void)in; /* no bid depends on the observation */\n";
    s << "  switch (root_index) {\n";
    for (std::size_t k = 0; k < lib.root_vertices.size(); ++k) {
      s << "    case " << k << ":\n";
      go_to(s, lib.root_vertices[k], "      ", true);
    }
    s << "    default:\n      return -1;\n  }\n";
    for (const TeamPlan& plan : lib.plans) s << team_block(plan);
    s << "}\n";
    return s.str();
  }
};

// Programs shared by two teams of which one reaches the other may run twice on one path without
// a memo; a program on several edges of one team only needs a team-local value.
std::map<std::uint32_t, BidSource> bid_sources(const tpg::Agent& agent,
                                               const std::vector<TeamPlan>& plans,
                                               const std::map<std::uint32_t, const CProgram*>& by) {
  std::map<std::uint32_t, std::size_t> position;  // team -> index in plans
  for (std::size_t i = 0; i < plans.size(); ++i) position[plans[i].team] = i;
  // below[i][j]: team plans[j] is reachable from plans[i] (plans are sources first).
  const std::size_t n = plans.size();
  std::vector<std::vector<char>> below(n, std::vector<char>(n, 0));
  for (std::size_t i = n; i-- > 0;)
    for (VertexRef v : plans[i].next)
      if (v.is_team()) {
        const std::size_t j = position.at(v.index);
        below[i][j] = 1;
        for (std::size_t k = 0; k < n; ++k) below[i][k] = below[i][k] || below[j][k];
      }
  std::map<std::uint32_t, std::vector<std::size_t>> teams_of;  // program -> plans that run it
  std::map<std::uint32_t, BidSource> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!plans[i].runs_bids) continue;
    std::map<std::uint32_t, int> uses;
    for (const tpg::Edge& e : agent.teams[plans[i].team].edges)
      if (!by.at(e.program)->constant) ++uses[e.program];
    for (const auto& [program, count] : uses) {
      teams_of[program].push_back(i);
      BidSource& s = out.try_emplace(program, BidSource::kCall).first->second;
      if (count > 1 && s == BidSource::kCall) s = BidSource::kTeamLocal;
    }
  }
  for (const auto& [program, teams] : teams_of)
    for (std::size_t a : teams)
      for (std::size_t b : teams)
        if (a != b && below[a][b]) out[program] = BidSource::kMemo;
  return out;
}

std::string header_comment(const GeneratedLibrary& lib, const std::string& file_role) {
  std::ostringstream s;
  s << "/* " << file_role << "\n   Generated by tpg-explain codegen from agent\n   "
    << lib.options.agent_hash << " (" << roots_text(lib.options.roots) << ")";
  if (!lib.options.origin.empty()) s << ",\n   " << lib.options.origin;
  s << ".\n   Do not edit: regenerate. API and guarantees: README.md beside this file. */\n";
  return s.str();
}

// The public functions: what the header declares and the source defines around PREFIX_run.
struct PublicFunction {
  std::string comment, signature, body;
};
std::vector<PublicFunction> public_api(const GeneratedLibrary& lib) {
  const CodegenOptions& o = lib.options;
  const std::string P = macro_prefix(o.prefix), p = o.prefix;
  const std::string obs =
      "const " + std::string(c_type(o.precision)) + " observation[" + P + "_OBSERVATION_SIZE]";
  const std::string buffers = "int path[" + P + "_MAX_PATH], int* path_length";
  const std::string no_path = o.path ? ", 0, 0" : "";
  std::vector<PublicFunction> api;
  api.push_back(
      {"The action id chosen from " + std::string(o.all_roots ? "root 0" : "the root") + ".",
       "int " + p + "_decide(" + obs + ")", p + "_run(0, observation" + no_path + ")"});
  if (o.all_roots)
    api.push_back({"The action id chosen from root `root_index`, or -1 when there is no such root.",
                   "int " + p + "_decide_root(int root_index, " + obs + ")",
                   p + "_run(root_index, observation" + no_path + ")"});
  if (o.path) {
    api.push_back(
        {"As " + p + "_decide, and writes the visited vertex ids to path[0..*path_length).",
         "int " + p + "_decide_path(" + obs + ", " + buffers + ")",
         p + "_run(0, observation, path, path_length)"});
    if (o.all_roots)
      api.push_back({"As " + p + "_decide_root, and writes the visited vertex ids likewise.",
                     "int " + p + "_decide_root_path(int root_index, " + obs + ", " + buffers + ")",
                     p + "_run(root_index, observation, path, path_length)"});
  }
  return api;
}

std::string header_file(const GeneratedLibrary& lib, std::uint32_t observation_size) {
  const CodegenOptions& o = lib.options;
  const std::string P = macro_prefix(o.prefix), p = o.prefix;
  std::ostringstream s;
  s << header_comment(lib, p + ".h: the decisions of a TPG agent, in C99 with libm only.");
  s << "#ifndef " << P << "_H\n#define " << P << "_H\n\n";
  s << "/* Values per observation (the agent's inputs, in its order). */\n";
  s << "#define " << P << "_OBSERVATION_SIZE " << observation_size << "\n";
  if (o.all_roots)
    s << "/* Roots, numbered as `tpg-explain act --all-roots` numbers them. */\n#define " << P
      << "_NUM_ROOTS " << lib.root_vertices.size() << "\n";
  if (o.path) {
    s << "/* Path ids: team t is t, action vertex a is " << P
      << "_NUM_TEAMS + a (T<t>, A<a>). */\n";
    s << "#define " << P << "_NUM_TEAMS " << lib.agent_teams << "\n";
    s << "/* Most vertices one decision visits (root team and final action included). */\n";
    s << "#define " << P << "_MAX_PATH " << lib.shape.max_path << "\n";
  }
  s << "\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n";
  for (const PublicFunction& f : public_api(lib))
    s << "\n/* " << f.comment << " */\n" << wrapped(f.signature + ";") << "\n";
  s << "\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* " << P << "_H */\n";
  return s.str();
}

std::string source_preamble(const GeneratedLibrary& lib) {
  const std::string& p = lib.options.prefix;
  const std::string P = macro_prefix(p);
  std::ostringstream s;
  s << header_comment(lib, p + ".c: the decisions of a TPG agent.");
  s << "#include \"" << p << ".h\"\n\n#include <float.h>\n#include <math.h>\n\n";
  s << "/* The bids must be IEEE values: NaN ranks -inf, and no product may be fused with a sum. "
       "*/\n"
       "#if defined(__FAST_MATH__)\n#error \""
    << p << ".c needs IEEE NaN and infinities: compile it without -ffast-math\"\n#endif\n";
  if (lib.options.precision == Precision::kDouble)
    s << "#if FLT_EVAL_METHOD != 0 && FLT_EVAL_METHOD != 1\n#error \"" << p
      << ".c needs double arithmetic without excess precision (e.g. SSE2, not x87)\"\n#endif\n";
  const char* fma =
      lib.options.precision == Precision::kDouble ? "__FP_FAST_FMA" : "__FP_FAST_FMAF";
  s << "#if defined(__GNUC__) && !defined(__clang__) && !defined(__STRICT_ANSI__) && \\\n"
    << "    defined(" << fma << ") && !defined(" << P << "_FP_CONTRACT_OFF)\n"
    << "#error \"GCC fuses a*b+c in GNU C modes: use -std=c99 (or -ffp-contract=off -D" << P
    << "_FP_CONTRACT_OFF)\"\n#endif\n";
  s << "#if defined(__clang__)\n#pragma STDC FP_CONTRACT OFF\n#endif\n\n";
  s << "/* Called with a program's index each time it runs (profiling, tests); empty by default. "
       "*/\n"
       "#ifndef "
    << P << "_ON_PROGRAM\n#define " << P << "_ON_PROGRAM(program) ((void)0)\n#endif\n\n";
  return s.str();
}

std::string public_functions(const GeneratedLibrary& lib) {
  std::ostringstream s;
  for (const PublicFunction& f : public_api(lib))
    s << "\n" << wrapped(f.signature + " {") << "\n  return " << f.body << ";\n}\n";
  return s.str();
}

}  // namespace

std::string macro_prefix(const std::string& prefix) {
  std::string upper;
  for (char c : prefix) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

const std::string& library_file(const GeneratedLibrary& library, const std::string& name) {
  for (const GeneratedFile& f : library.files)
    if (f.name == name) return f.content;
  throw std::out_of_range("generated library has no file " + name);
}

GeneratedLibrary generate_c_library(const tpg::Agent& agent, const CodegenOptions& options) {
  check_prefix(options.prefix);
  if (options.roots.empty()) throw ConfigError("codegen: no root to emit");
  if (!options.all_roots && options.roots.size() != 1)
    throw ConfigError("codegen: several roots need the --all-roots API");
  GeneratedLibrary lib;
  lib.options = options;
  lib.agent_teams = static_cast<std::uint32_t>(agent.teams.size());
  for (std::uint32_t r : options.roots) {
    if (r >= agent.roots.size())
      throw ConfigError("--root: " + std::to_string(r) + " does not exist (the agent has " +
                        std::to_string(agent.roots.size()) + " roots)");
    lib.root_vertices.push_back(agent.roots[r]);
  }

  // Teams and programs the emitted roots reach; programs emitted once each, by index.
  const std::vector<std::uint32_t> teams = reached_teams(agent, lib.root_vertices);
  std::set<std::uint32_t> program_set;
  for (std::uint32_t t : teams)
    for (const tpg::Edge& e : agent.teams[t].edges) program_set.insert(e.program);
  for (std::uint32_t p : program_set)
    lib.programs.push_back(emit_program(agent, p, options.prefix, options.precision));
  Emitter emit{agent, lib, {}, {}, std::string(c_type(options.precision))};
  for (const CProgram& p : lib.programs) emit.by_index[p.program] = &p;

  for (std::uint32_t t : teams) {
    TeamPlan plan;
    plan.team = t;
    plan.edges = static_cast<std::uint32_t>(agent.teams[t].edges.size());
    for (const tpg::Edge& e : agent.teams[t].edges)
      if (std::find(plan.next.begin(), plan.next.end(), e.destination) == plan.next.end())
        plan.next.push_back(e.destination);
    plan.runs_bids = plan.next.size() > 1;
    if (plan.runs_bids)
      for (const tpg::Edge& e : agent.teams[t].edges)
        if (!emit.by_index.at(e.program)->constant &&
            std::find(plan.programs.begin(), plan.programs.end(), e.program) == plan.programs.end())
          plan.programs.push_back(e.program);
    lib.plans.push_back(std::move(plan));
  }
  emit.source = bid_sources(agent, lib.plans, emit.by_index);

  // Longest path in vertices (sources first, so each team's depth is final when it is met).
  std::map<std::uint32_t, std::uint32_t> depth;  // team -> most vertices from it to an action
  for (auto it = lib.plans.rbegin(); it != lib.plans.rend(); ++it) {
    std::uint32_t d = 0;
    for (VertexRef v : it->next) d = std::max(d, v.is_team() ? depth.at(v.index) : 1u);
    depth[it->team] = d + 1;
  }
  LibraryShape& shape = lib.shape;
  for (VertexRef r : lib.root_vertices)
    shape.max_path = std::max(shape.max_path, r.is_team() ? depth.at(r.index) : 1u);
  shape.teams = lib.plans.size();
  for (const TeamPlan& plan : lib.plans) shape.edges += plan.edges;
  shape.programs = lib.programs.size();
  for (const CProgram& p : lib.programs) {
    shape.lines += p.total_lines;
    shape.effective_lines += p.effective_lines;
    if (p.constant) {
      ++shape.constant_programs;
    } else if (emit.source.count(p.program)) {
      ++shape.program_functions;
      shape.operations += p.operations;
      shape.libm_calls += p.libm_calls;
    } else {
      ++shape.unneeded_programs;
    }
  }
  for (const auto& [program, how] : emit.source) {
    if (how == BidSource::kMemo) ++shape.memoized_programs;
    if (how != BidSource::kCall) ++shape.remembered_programs;
  }

  std::ostringstream c;
  c << source_preamble(lib);
  for (const CProgram& p : lib.programs)
    if (emit.source.count(p.program)) c << p.definition << "\n";
  c << emit.run_function() << public_functions(lib);
  const std::string& p = options.prefix;
  lib.files.push_back(
      {p + ".h", header_file(lib, static_cast<std::uint32_t>(agent.observation_size))});
  lib.files.push_back({p + ".c", c.str()});
  for (GeneratedFile& f : support_files(lib)) lib.files.push_back(std::move(f));
  return lib;
}

}  // namespace tpgx::codegen
