#include "core/tpg/evolution/gegelati_population.hpp"

#include <algorithm>

#include "core/tpg/evolution/gegelati_program_mutation.hpp"
#include "core/tpg/evolution/random_index.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {

namespace {

// initRandomTPG into `pop`, whose uids continue from pop.next_uid.
void build_initial_graph(Population& pop, const TrainParams& params,
                         const std::vector<std::string>& labels, int observation_size, Rng& rng) {
  const int nb_actions = static_cast<int>(labels.size());
  const std::string where = "params: field 'mutation.tpg.";
  if (params.tpg.maxInitOutgoingEdges > nb_actions)
    throw ConfigError(where + "maxInitOutgoingEdges': exceeds the number of actions (" +
                      std::to_string(nb_actions) + ")");
  if (nb_actions < 2) throw ConfigError(where + "nbActions': a TPG needs at least 2 actions");
  const int nb_teams = params.initial_roots(nb_actions);
  if (nb_teams < nb_actions)
    throw ConfigError(where + "initNbRoots': below the number of actions (" +
                      std::to_string(nb_actions) + ")");

  pop.graph = Agent{};
  pop.graph.instruction_names = study_instruction_names();
  pop.graph.nb_registers = params.nbRegisters;
  pop.graph.nb_constants = params.nbProgramConstant;
  pop.graph.observation_size = observation_size;
  pop.teams.clear();
  pop.program_uids.clear();
  pop.action_records.clear();
  for (int a = 0; a < nb_actions; ++a) {
    pop.graph.actions.push_back({a, labels[static_cast<std::size_t>(a)]});
    pop.action_records.push_back({pop.next_uid++, 0.0, 0});
  }
  for (int t = 0; t < nb_teams; ++t) pop.add_team(Team{});
  const GegelatiLineSpace space = gegelati_line_space(pop.graph);
  const auto nb_programs = static_cast<std::uint32_t>(2 * nb_teams);
  for (std::uint32_t i = 0; i < nb_programs; ++i)
    pop.add_program(gegelati_random_program(space, params.prog, rng));

  std::vector<int> uses(nb_programs, 0);  // edges using each program (use_count - 1)
  auto connect = [&](std::uint32_t team, std::uint32_t action, std::uint32_t program) {
    pop.graph.teams[team].edges.push_back({program, {VertexRef::kAction, action}});
    ++uses[program];
  };
  const auto n = static_cast<std::uint32_t>(nb_actions);
  // Deterministic pairs first, so every action has an incoming edge.
  for (std::uint32_t i = 0; i < 2 * n; ++i) connect(i / 2, ((i / 2) + (i % 2)) % n, i);
  for (std::uint32_t i = 2 * n; i < nb_programs; ++i)
    connect(i / 2, uniform_below<std::uint32_t>(rng, n), i);
  // Additional edges, team by team: the less used of two random programs the team lacks.
  for (std::uint32_t t = 0; t < static_cast<std::uint32_t>(nb_teams); ++t) {
    const std::uint32_t extra =
        uniform_below<std::uint32_t>(rng, static_cast<std::size_t>(params.tpg.maxInitOutgoingEdges - 1));
    for (std::uint32_t k = 0; k < extra; ++k) {
      std::vector<std::uint32_t> available;
      for (std::uint32_t p = 0; p < nb_programs; ++p) {
        const auto& edges = pop.graph.teams[t].edges;
        if (std::none_of(edges.begin(), edges.end(), [&](const Edge& e) { return e.program == p; }))
          available.push_back(p);
      }
      if (available.empty()) break;
      std::uint32_t drawn[2];
      int nb_drawn = 0;
      for (; nb_drawn < 2 && !available.empty(); ++nb_drawn) {
        const std::uint32_t at = uniform_below<std::uint32_t>(rng, available.size());
        drawn[nb_drawn] = available[at];
        available.erase(available.begin() + at);
      }
      const std::uint32_t chosen =
          (nb_drawn > 1 && uses[drawn[1]] < uses[drawn[0]]) ? drawn[1] : drawn[0];
      connect(t, ((chosen / 2) + (chosen % 2)) % n, chosen);
    }
  }
}

}  // namespace

Population gegelati_initial_population(const TrainParams& params,
                                       const std::vector<std::string>& labels, int observation_size,
                                       Rng& rng) {
  Population pop;
  build_initial_graph(pop, params, labels, observation_size, rng);
  return pop;
}

std::size_t gegelati_root_count(const Population& pop) {
  return pop.root_teams().size() + pop.root_actions().size();
}

GegelatiPool gegelati_pool(const Population& pop) {
  GegelatiPool pool;
  for (std::uint32_t t = 0; t < pop.graph.teams.size(); ++t) {
    pool.teams.push_back(t);
    for (const Edge& e : pop.graph.teams[t].edges) pool.edges.push_back({t, e});
  }
  return pool;
}

void gegelati_mutate_team(Population& pop, std::uint32_t child, const GegelatiPool& pool,
                          const TrainParams& params, std::vector<std::uint32_t>& new_programs,
                          Rng& rng) {
  const auto& tp = params.tpg;
  {
    auto& edges = pop.graph.teams[child].edges;
    double proba = 1.0;
    while (edges.size() > 2 && rng.chance(proba)) {
      edges.erase(edges.begin() + uniform_below<std::uint32_t>(rng, edges.size()));
      proba *= tp.pEdgeDeletion;
    }
  }
  {
    std::vector<const Edge*> pickable;
    for (const auto& sourced : pool.edges)
      if (sourced.source_team != child &&
          !(sourced.edge.destination.is_team() && sourced.edge.destination.index == child))
        pickable.push_back(&sourced.edge);
    double proba = 1.0;
    while (static_cast<int>(pop.graph.teams[child].edges.size()) < tp.maxOutgoingEdges &&
           !pickable.empty() && rng.chance(proba)) {
      pop.graph.teams[child].edges.push_back(*pickable[uniform_below<std::uint32_t>(rng, pickable.size())]);
      proba *= tp.pEdgeAddition;
    }
  }
  bool any = pop.graph.teams[child].edges.empty();  // nothing to mutate (never with >= 2 edges)
  while (!any) {
    for (std::size_t e = 0; e < pop.graph.teams[child].edges.size(); ++e) {
      if (!rng.chance(tp.pProgramMutation)) continue;
      any = true;
      Program copy = pop.graph.programs[pop.graph.teams[child].edges[e].program];
      const std::uint32_t program = pop.add_program(std::move(copy));
      new_programs.push_back(program);
      Edge& edge = pop.graph.teams[child].edges[e];
      edge.program = program;
      if (rng.chance(tp.pEdgeDestinationChange)) {
        if (rng.chance(tp.pEdgeDestinationIsAction) || pool.teams.empty())
          edge.destination = {VertexRef::kAction,
                              uniform_below<std::uint32_t>(rng, pop.graph.actions.size())};
        else
          edge.destination = {VertexRef::kTeam,
                              pool.teams[uniform_below<std::uint32_t>(rng, pool.teams.size())]};
      }
    }
  }
}

bool gegelati_mutate_against_archive(Program& program, const Agent& shape,
                                     const TrainParams& params, const Archive& archive, Rng& rng) {
  const GegelatiLineSpace space = gegelati_line_space(shape);
  const bool force = params.tpg.forceProgramBehaviorChangeOnMutation;
  const Program before = program;
  for (int attempt = 0; attempt < kGegelatiMaxUniquenessAttempts; ++attempt) {
    if (rng.chance(params.prog.pNewProgram)) {
      program = gegelati_random_program(space, params.prog, rng);
    } else {
      while (!gegelati_mutate_program_once(program, space, params.prog, rng) ||
             (force && gegelati_identical_behaviour(shape, program, before))) {}
    }
    if (archive.is_unique(shape, program, 1e-4, BidMatch::kGegelati)) return true;
  }
  return false;
}

int gegelati_populate(Population& pop, const TrainParams& params, const Archive& archive,
                      Rng& rng) {
  if (pop.root_teams().empty()) {
    // populateTPG calls initRandomTPG when no root team is left (after a removal step took them
    // all); uids continue, so no later uid meets an old one.
    std::vector<std::string> labels;
    for (const ActionVertex& a : pop.graph.actions) labels.push_back(a.label);
    build_initial_graph(pop, params, labels, pop.graph.observation_size, rng);
  }
  const std::vector<std::uint32_t> parents = pop.root_teams();
  const GegelatiPool pool = gegelati_pool(pop);
  std::vector<std::uint32_t> new_programs;
  std::size_t nb_roots = gegelati_root_count(pop);
  // GEGELATI loops until the count is reached; this bound only stops a pathological run.
  for (long tries = 0; nb_roots < static_cast<std::size_t>(params.tpg.nbRoots) &&
                       tries < 1000L * params.tpg.nbRoots;
       ++tries) {
    const std::uint32_t parent = parents[uniform_below<std::uint32_t>(rng, parents.size())];
    Team copy = pop.graph.teams[parent];
    const std::uint32_t child = pop.add_team(std::move(copy));
    gegelati_mutate_team(pop, child, pool, params, new_programs, rng);
    nb_roots = gegelati_root_count(pop);
  }
  // mutateNewProgramBehaviors: each program with its own stream seeded from the populate one.
  int gave_up = 0;
  for (std::uint32_t program : new_programs) {
    Rng own(rng());
    if (!gegelati_mutate_against_archive(pop.graph.programs[program], pop.graph, params, archive,
                                         own))
      ++gave_up;
  }
  return gave_up;
}

}  // namespace tpgx::tpg
