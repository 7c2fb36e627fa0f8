#pragma once
// The initial graph and the populate step as GEGELATI 1.4.0 does them (evolution
// "gegelati-1.4"; tpgMutator.cpp: initRandomTPG, populateTPG, mutateTPGTeam,
// mutateProgramBehaviorAgainstArchive). docs/training.md compares every rule with the default.
#include <cstdint>
#include <string>
#include <vector>

#include "core/tpg/evolution/archive.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/population.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {

// A safety bound GEGELATI does not have: a program the archive keeps rejecting is accepted after
// this many re-mutations (counted, and reported by the trainer).
inline constexpr int kGegelatiMaxUniquenessAttempts = 10000;

// What existed before a generation's first copy: the teams an edge may be sent to and the edges
// an added edge may copy (with their source team, so edges of the mutated team can be excluded).
struct GegelatiPool {
  struct SourcedEdge {
    std::uint32_t source_team;
    Edge edge;
  };
  std::vector<std::uint32_t> teams;
  std::vector<SourcedEdge> edges;
};
GegelatiPool gegelati_pool(const Population& pop);

// initRandomTPG: the actions, initial_roots teams and 2 x initial_roots random programs; team t
// gets programs 2t and 2t+1, to actions t and t+1 (mod nbActions) for the first nbActions teams
// and to two random actions (possibly the same) for the others; then each team gets
// U{0..maxInitOutgoingEdges-2} more edges, each with the less used of two random programs it does
// not use yet, to the action that program's index designates. Programs are shared between teams.
// Throws tpgx::ConfigError (naming the field) where GEGELATI throws: maxInitOutgoingEdges above
// the action count, fewer than 2 actions, initNbRoots below the action count.
Population gegelati_initial_population(const TrainParams& params,
                                       const std::vector<std::string>& action_labels,
                                       int observation_size, Rng& rng);

// mutateTPGTeam on team `child`: deletions while it has more than 2 edges, the first certain and
// each further one with the running product of pEdgeDeletion (p, p^2, ...) against a fresh draw;
// additions the same way with pEdgeAddition below maxOutgoingEdges, each a copy of an edge drawn
// uniformly from the pool (except edges leaving or entering the team; none when the pool is
// empty); then passes over the edges until at least one was chosen with pProgramMutation: a
// chosen edge gets a copy of its program (appended, its index added to `new_programs`) and, with
// pEdgeDestinationChange, a new destination (an action with pEdgeDestinationIsAction, else a pool
// team). The copies are mutated later, all together (gegelati_mutate_new_programs).
void gegelati_mutate_team(Population& pop, std::uint32_t child, const GegelatiPool& pool,
                          const TrainParams& params, std::vector<std::uint32_t>& new_programs,
                          Rng& rng);

// mutateProgramBehaviorAgainstArchive on one program: repeat { a new random program with
// pNewProgram, else mutate until a trial fired (and, with forceProgramBehaviorChangeOnMutation,
// until its effective code differs from what it was) } until the archive finds it unique
// (GEGELATI's test: NaN or infinite bids never match). Returns false when it gave up.
bool gegelati_mutate_against_archive(Program& program, const Agent& shape,
                                     const TrainParams& params, const Archive& archive, Rng& rng);

// populateTPG: while the graph has fewer than nbRoots roots (root teams and actions without
// incoming edges alike), copy a random root team of the generation's start and mutate the copy;
// then mutate every new program against the archive, each with its own stream. With no root team
// left the graph is re-created (initRandomTPG). Returns the number of programs accepted after
// kGegelatiMaxUniquenessAttempts without being found unique.
int gegelati_populate(Population& pop, const TrainParams& params, const Archive& archive, Rng& rng);

// Roots as GEGELATI counts them: team roots plus actions without incoming edge.
std::size_t gegelati_root_count(const Population& pop);

}  // namespace tpgx::tpg
