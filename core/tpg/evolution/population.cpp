#include "core/tpg/evolution/population.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/crossover.hpp"
#include "core/tpg/evolution/gegelati_population.hpp"
#include "core/tpg/evolution/random_index.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"

namespace tpgx::tpg {

namespace {
// Bounded: a program the archive keeps rejecting is accepted after this many re-mutations.
constexpr int kMaxUniquenessAttempts = 50;
}  // namespace

ProgramShape Population::shape() const {
  return {static_cast<int>(graph.instruction_names.size()), graph.nb_registers, graph.nb_constants,
          graph.observation_size};
}

std::vector<std::uint32_t> Population::root_teams() const {
  std::vector<char> incoming(graph.teams.size(), 0);
  for (const Team& t : graph.teams)
    for (const Edge& e : t.edges)
      if (e.destination.is_team()) incoming[e.destination.index] = 1;
  std::vector<std::uint32_t> roots;
  for (std::uint32_t i = 0; i < graph.teams.size(); ++i)
    if (!incoming[i]) roots.push_back(i);
  return roots;
}

std::vector<std::uint32_t> Population::root_actions() const {
  std::vector<char> incoming(graph.actions.size(), 0);
  for (const Team& t : graph.teams)
    for (const Edge& e : t.edges)
      if (!e.destination.is_team()) incoming[e.destination.index] = 1;
  std::vector<std::uint32_t> roots;
  for (std::uint32_t i = 0; i < graph.actions.size(); ++i)
    if (!incoming[i]) roots.push_back(i);
  return roots;
}

std::uint32_t Population::add_team(Team team) {
  graph.teams.push_back(std::move(team));
  teams.push_back({next_uid++, 0.0, 0});
  return static_cast<std::uint32_t>(graph.teams.size() - 1);
}

std::uint32_t Population::add_program(Program program) {
  graph.programs.push_back(std::move(program));
  program_uids.push_back(next_uid++);
  return static_cast<std::uint32_t>(graph.programs.size() - 1);
}

int Population::team_of_uid(std::uint64_t uid) const {
  for (std::size_t i = 0; i < teams.size(); ++i)
    if (teams[i].uid == uid) return static_cast<int>(i);
  return -1;
}

std::optional<VertexRef> Population::vertex_of_uid(std::uint64_t uid) const {
  if (const int team = team_of_uid(uid); team >= 0)
    return VertexRef{VertexRef::kTeam, static_cast<std::uint32_t>(team)};
  for (std::size_t a = 0; a < action_records.size(); ++a)
    if (action_records[a].uid == uid)
      return VertexRef{VertexRef::kAction, static_cast<std::uint32_t>(a)};
  return std::nullopt;
}

const TeamRecord& Population::record_of(VertexRef vertex) const {
  return vertex.is_team() ? teams[vertex.index] : action_records[vertex.index];
}

void Population::append(const Population& other) {
  const Agent& o = other.graph;
  if (o.instruction_names != graph.instruction_names || o.nb_registers != graph.nb_registers ||
      o.nb_constants != graph.nb_constants || o.observation_size != graph.observation_size ||
      o.actions != graph.actions)
    throw ConfigError(
        "populations to merge differ in instruction set, registers, constants, observation size "
        "or actions");
  const auto team_offset = static_cast<std::uint32_t>(graph.teams.size());
  const auto program_offset = static_cast<std::uint32_t>(graph.programs.size());
  for (const Program& prog : o.programs) add_program(prog);
  for (Team team : o.teams) {
    for (Edge& e : team.edges) {
      e.program += program_offset;
      if (e.destination.is_team()) e.destination.index += team_offset;
    }
    add_team(std::move(team));
  }
}

void Population::remove_teams(const std::vector<std::uint32_t>& teams_to_remove) {
  std::vector<char> remove(graph.teams.size(), 0);
  for (std::uint32_t t : teams_to_remove) remove[t] = 1;
  std::vector<std::uint32_t> team_map(graph.teams.size(), UINT32_MAX);
  std::vector<Team> kept_teams;
  std::vector<TeamRecord> kept_records;
  for (std::size_t i = 0; i < graph.teams.size(); ++i) {
    if (remove[i]) continue;
    team_map[i] = static_cast<std::uint32_t>(kept_teams.size());
    kept_teams.push_back(std::move(graph.teams[i]));
    kept_records.push_back(teams[i]);
  }
  std::vector<char> used(graph.programs.size(), 0);
  for (Team& t : kept_teams)
    for (Edge& e : t.edges) {
      used[e.program] = 1;
      if (e.destination.is_team()) e.destination.index = team_map[e.destination.index];
    }
  std::vector<std::uint32_t> program_map(graph.programs.size(), UINT32_MAX);
  std::vector<Program> kept_programs;
  std::vector<std::uint64_t> kept_uids;
  for (std::size_t i = 0; i < graph.programs.size(); ++i) {
    if (!used[i]) continue;
    program_map[i] = static_cast<std::uint32_t>(kept_programs.size());
    kept_programs.push_back(std::move(graph.programs[i]));
    kept_uids.push_back(program_uids[i]);
  }
  for (Team& t : kept_teams)
    for (Edge& e : t.edges) e.program = program_map[e.program];
  graph.teams = std::move(kept_teams);
  teams = std::move(kept_records);
  graph.programs = std::move(kept_programs);
  program_uids = std::move(kept_uids);
}

nlohmann::json Population::to_json() const {
  Agent copy = graph;
  copy.roots = compute_roots(copy);
  nlohmann::json records = nlohmann::json::array();
  for (const TeamRecord& r : teams) records.push_back({r.uid, r.score_sum, r.evaluations});
  nlohmann::json j = {{"graph", agent_to_json(copy)},
                      {"teams", records},
                      {"program_uids", program_uids},
                      {"next_uid", next_uid}};
  if (!action_records.empty()) {
    nlohmann::json actions = nlohmann::json::array();
    for (const TeamRecord& r : action_records)
      actions.push_back({r.uid, r.score_sum, r.evaluations});
    j["action_records"] = actions;
  }
  return j;
}

namespace {
// A checkpoint's population is checked as the agent loader checks an agent: every array parallel
// to the graph has its length, every uid is unique and below next_uid, every record is sane.
std::vector<TeamRecord> read_records(const JsonReader& list, std::size_t expected,
                                     const char* one_per) {
  if (!list.json().is_array() || list.json().size() != expected)
    list.fail("expected an array of " + std::to_string(expected) + " records (one per " + one_per +
              " of the graph)");
  std::vector<TeamRecord> out;
  out.reserve(expected);
  for (std::size_t i = 0; i < expected; ++i) {
    const JsonReader r = list.at(i);
    if (!r.json().is_array() || r.json().size() != 3)
      r.fail("expected [uid, score_sum, evaluations]" + r.got());
    const JsonReader sum = r.at(1);
    const double score_sum = sum.real();
    if (!std::isfinite(score_sum)) sum.fail("score_sum must be a finite number" + sum.got());
    out.push_back({r.at(0).uint64(), score_sum, static_cast<int>(r.at(2).integer(0, 1 << 30))});
  }
  return out;
}
}  // namespace

Population Population::from_json(const JsonReader& in) {
  in.expect_object();
  Population p;
  p.graph = agent_from_json(in["graph"]);
  p.teams = read_records(in["teams"], p.graph.teams.size(), "team");
  const JsonReader program_uids = in["program_uids"];
  if (!program_uids.json().is_array() || program_uids.json().size() != p.graph.programs.size())
    program_uids.fail("expected an array of " + std::to_string(p.graph.programs.size()) +
                      " uids (one per program of the graph)");
  for (std::size_t i = 0; i < p.graph.programs.size(); ++i)
    p.program_uids.push_back(program_uids.at(i).uint64());
  if (in.has("action_records"))
    p.action_records = read_records(in["action_records"], p.graph.actions.size(), "action");
  p.next_uid = in["next_uid"].uint64();
  if (p.next_uid == 0) in["next_uid"].fail("must be at least 1 (uids start at 1)");
  // Teams and action vertices share one uid space (scores are looked up by uid), programs
  // another; every uid was handed out before next_uid.
  std::set<std::uint64_t> vertices, programs;
  const auto check = [&](std::set<std::uint64_t>& seen, std::uint64_t uid, const char* field) {
    if (uid == 0 || uid >= p.next_uid)
      in[field].fail("uid " + std::to_string(uid) +
                     " is not in [1, next_uid = " + std::to_string(p.next_uid) + ")");
    if (!seen.insert(uid).second) in[field].fail("uid " + std::to_string(uid) + " appears twice");
  };
  for (const TeamRecord& r : p.teams) check(vertices, r.uid, "teams");
  for (const TeamRecord& r : p.action_records) check(vertices, r.uid, "action_records");
  for (std::uint64_t uid : p.program_uids) check(programs, uid, "program_uids");
  return p;
}

Population initial_population(const TrainParams& params, const std::vector<std::string>& labels,
                              int observation_size, Rng& rng) {
  if (params.evolution == EvolutionMode::kGegelati14)
    return gegelati_initial_population(params, labels, observation_size, rng);
  Population pop;
  pop.graph.instruction_names = params.instruction_set();
  pop.graph.nb_registers = params.nbRegisters;
  pop.graph.nb_constants = params.nbProgramConstant;
  pop.graph.observation_size = observation_size;
  const int nb_actions = static_cast<int>(labels.size());
  for (int a = 0; a < nb_actions; ++a)
    pop.graph.actions.push_back({a, labels[static_cast<std::size_t>(a)]});
  const ProgramShape shape = pop.shape();
  const int nb_teams = params.initial_roots(nb_actions);
  int next_action = 0;  // round robin first, so every action appears
  for (int t = 0; t < nb_teams; ++t) {
    const int max_edges = std::min(params.tpg.maxInitOutgoingEdges, nb_actions);
    const int nb_edges = std::max(
        1,
        std::min(nb_actions, 2 + static_cast<int>(uniform_below<std::uint32_t>(
                                     rng, static_cast<std::size_t>(std::max(1, max_edges - 1))))));
    std::set<int> used;
    Team team;
    while (static_cast<int>(team.edges.size()) < nb_edges) {
      int action = next_action < nb_actions ? next_action++
                                            : static_cast<int>(uniform_below<std::uint32_t>(
                                                  rng, static_cast<std::size_t>(nb_actions)));
      if (used.count(action)) continue;
      used.insert(action);
      const std::uint32_t prog = pop.add_program(random_program(shape, params.prog, rng));
      team.edges.push_back({prog, {VertexRef::kAction, static_cast<std::uint32_t>(action)}});
    }
    pop.add_team(std::move(team));
  }
  return pop;
}

namespace {

Program unique_mutation(const Population& pop, const Program& source, const TrainParams& params,
                        const Archive& archive, Rng& rng) {
  const ProgramShape shape = pop.shape();
  Program prog = source;
  for (int attempt = 0; attempt < kMaxUniquenessAttempts; ++attempt) {
    mutate_program(prog, shape, params.prog, rng);
    if (archive.is_unique(pop.graph, prog)) break;
  }
  return prog;
}

// Appends to `child` the mirror of one of its edges, drawn uniformly: a new program reading the
// mirrored inputs, to the mirrored action (a team destination is kept).
void add_mirrored_edge(Population& pop, std::uint32_t child, const EdgeMirror& mirror, Rng& rng) {
  const std::vector<Edge>& own = pop.graph.teams[child].edges;
  const Edge source = own[uniform_below<std::uint32_t>(rng, own.size())];
  Edge edge;
  edge.program = pop.add_program(mirrored_program(pop.graph.programs[source.program], mirror));
  edge.destination = source.destination;
  if (!source.destination.is_team()) {
    const int id = pop.graph.actions[source.destination.index].id;
    const auto mirrored_id = static_cast<int>(mirror.action[static_cast<std::size_t>(id)]);
    for (std::uint32_t v = 0; v < pop.graph.actions.size(); ++v)
      if (pop.graph.actions[v].id == mirrored_id) edge.destination.index = v;
  }
  pop.graph.teams[child].edges.push_back(edge);
}

}  // namespace

void mutate_team(Population& pop, std::uint32_t child,
                 const std::vector<std::uint32_t>& preexisting, const TrainParams& params,
                 const Archive& archive, Rng& rng, const EdgeMirror* mirror) {
  const auto& tp = params.tpg;
  // Deletions: the first is certain above two edges, further ones geometric.
  {
    auto& edges = pop.graph.teams[child].edges;
    bool first = true;
    while (edges.size() > 2 && (first || rng.chance(tp.pEdgeDeletion))) {
      edges.erase(edges.begin() + uniform_below<std::uint32_t>(rng, edges.size()));
      first = false;
    }
  }
  // Additions: the first is certain below maxOutgoingEdges, further ones geometric; each copies
  // an edge of another team, or (pMirrorEdge) mirrors one of the child's own.
  const bool mirrors = mirror != nullptr && params.pMirrorEdge > 0;
  {
    bool first = true;
    while (static_cast<int>(pop.graph.teams[child].edges.size()) < tp.maxOutgoingEdges &&
           pop.graph.teams.size() > 1 && (first || rng.chance(tp.pEdgeAddition))) {
      first = false;
      if (mirrors && rng.chance(params.pMirrorEdge)) {
        add_mirrored_edge(pop, child, *mirror, rng);
        continue;
      }
      std::uint32_t other = uniform_below<std::uint32_t>(rng, pop.graph.teams.size() - 1);
      if (other >= child) ++other;
      const auto& donor = pop.graph.teams[other].edges;
      if (donor.empty()) continue;
      const Edge copied = donor[uniform_below<std::uint32_t>(rng, donor.size())];
      pop.graph.teams[child].edges.push_back(copied);
    }
  }
  // Program mutations: at least one edge gets a copied, mutated program; only such an edge may
  // change destination.
  const std::size_t n = pop.graph.teams[child].edges.size();
  std::vector<char> mutate(n, 0);
  bool any = false;
  while (!any) {
    for (std::size_t e = 0; e < n; ++e)
      if (rng.chance(tp.pProgramMutation)) mutate[e] = 1, any = true;
  }
  for (std::size_t e = 0; e < n; ++e) {
    if (!mutate[e]) continue;
    Program source = pop.graph.programs[pop.graph.teams[child].edges[e].program];
    if (params.pProgramCrossover > 0 && rng.chance(params.pProgramCrossover)) {
      const Program& donor =
          pop.graph.programs[uniform_below<std::uint32_t>(rng, pop.graph.programs.size())];
      source = cross_programs(source, donor, params.prog.maxProgramSize, rng);
    }
    Program fresh = params.prog.pNewProgram > 0 && rng.chance(params.prog.pNewProgram)
                        ? random_program(pop.shape(), params.prog, rng)
                        : unique_mutation(pop, source, params, archive, rng);
    const std::uint32_t prog = pop.add_program(std::move(fresh));
    Edge& edge = pop.graph.teams[child].edges[e];
    edge.program = prog;
    if (rng.chance(tp.pEdgeDestinationChange)) {
      if (rng.chance(tp.pEdgeDestinationIsAction) || preexisting.empty()) {
        edge.destination = {VertexRef::kAction,
                            uniform_below<std::uint32_t>(rng, pop.graph.actions.size())};
      } else {
        // A team that existed before this generation's copies: the child has no incoming edge,
        // so the graph stays acyclic.
        edge.destination = {VertexRef::kTeam,
                            preexisting[uniform_below<std::uint32_t>(rng, preexisting.size())]};
      }
    }
  }
}

std::uint32_t draw_parent(const Population& pop, const std::vector<std::uint32_t>& parents,
                          int tournament_size, Rng& rng) {
  std::uint32_t best = parents[uniform_below<std::uint32_t>(rng, parents.size())];
  for (int k = 1; k < tournament_size; ++k) {
    const std::uint32_t other = parents[uniform_below<std::uint32_t>(rng, parents.size())];
    // Strictly better only: ties (unevaluated roots included) keep the earlier draw.
    if (pop.teams[other].score() > pop.teams[best].score()) best = other;
  }
  return best;
}

int populate(Population& pop, const TrainParams& params, const Archive& archive, Rng& rng,
             const EdgeMirror* mirror) {
  if (params.evolution == EvolutionMode::kGegelati14)
    return gegelati_populate(pop, params, archive, rng);
  const std::vector<std::uint32_t> parents = pop.root_teams();
  if (parents.empty()) return 0;
  std::vector<std::uint32_t> preexisting(pop.graph.teams.size());
  for (std::uint32_t i = 0; i < preexisting.size(); ++i) preexisting[i] = i;
  std::size_t nb_roots = parents.size();
  // Bounded: children that point to roots turn them into inner teams, so progress can stall.
  for (int tries = 0;
       nb_roots < static_cast<std::size_t>(params.tpg.nbRoots) && tries < 20 * params.tpg.nbRoots;
       ++tries) {
    const std::uint32_t parent = draw_parent(pop, parents, params.parentTournamentSize, rng);
    Team copy = pop.graph.teams[parent];
    if (params.pTeamCrossover > 0 && rng.chance(params.pTeamCrossover)) {
      const std::uint32_t other = draw_parent(pop, parents, params.parentTournamentSize, rng);
      cross_teams(copy, pop.graph.teams[other], params.tpg.maxOutgoingEdges, rng);
    }
    const std::uint32_t child = pop.add_team(std::move(copy));
    mutate_team(pop, child, preexisting, params, archive, rng, mirror);
    // A child that points to a root team turns it into an inner team.
    nb_roots = pop.root_teams().size();
  }
  return 0;
}

}  // namespace tpgx::tpg
