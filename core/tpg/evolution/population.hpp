#pragma once
// The evolving graph: the TPG itself (an Agent holding every team) plus, beside each team and
// program, a stable uid and the team's evaluation record, so scores survive the compaction that
// follows every removal.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/tpg/agent.hpp"
#include "core/tpg/evolution/archive.hpp"
#include "core/tpg/evolution/edge_mirror.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/program_mutation.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/rng.hpp"

namespace tpgx::tpg {

struct TeamRecord {
  std::uint64_t uid = 0;
  double score_sum = 0.0;  // sum of all evaluation results so far
  int evaluations = 0;
  double score() const { return evaluations ? score_sum / evaluations : -1e300; }
};

struct Population {
  Agent graph;                              // every team; graph.roots is recomputed when needed
  std::vector<TeamRecord> teams;            // parallel to graph.teams
  std::vector<std::uint64_t> program_uids;  // parallel to graph.programs
  // Evolution "gegelati-1.4" only (empty otherwise): the evaluation records of the action
  // vertices, parallel to graph.actions. GEGELATI evaluates an action without incoming edges as
  // a root and keeps its results while it lives (actions are never removed).
  std::vector<TeamRecord> action_records;
  std::uint64_t next_uid = 1;

  ProgramShape shape() const;
  std::vector<std::uint32_t> root_teams() const;    // ascending team index
  std::vector<std::uint32_t> root_actions() const;  // actions without incoming edge, ascending
  std::uint32_t add_team(Team team);
  std::uint32_t add_program(Program program);
  // Removes the given teams, then every program no edge uses; keeps relative order.
  void remove_teams(const std::vector<std::uint32_t>& teams_to_remove);
  int team_of_uid(std::uint64_t uid) const;  // -1 when gone
  // The team, or ("gegelati-1.4") the action vertex, with this uid; nullopt when gone.
  std::optional<VertexRef> vertex_of_uid(std::uint64_t uid) const;
  const TeamRecord& record_of(VertexRef vertex) const;
  // Appends another population's teams and programs after this one's (its edges renumbered),
  // each with a new uid and an empty score record: an island-model merge of independent runs.
  // Throws tpgx::ConfigError when instruction set, registers, constants, observation size or
  // action vertices differ.
  void append(const Population& other);

  nlohmann::json to_json() const;
  // Checks every field (parallel array sizes, unique uids below next_uid, finite scores); throws
  // tpgx::ConfigError "ORIGIN: field 'population.FIELD': reason".
  // `in` is the population object (errors name "population.teams[3]" and so on).
  static Population from_json(const JsonReader& in);
};

// GEGELATI's initial graph: initNbRoots teams of 2..maxInitOutgoingEdges edges, each with a new
// random program, to distinct actions, every action used at least once when possible.
Population initial_population(const TrainParams& params,
                              const std::vector<std::string>& action_labels, int observation_size,
                              Rng& rng);

// The default rules' mutation of a fresh copy `child` (docs/training.md): edge deletions and
// additions, then program mutations and destination changes. `preexisting` lists the teams that
// existed before this generation's first copy (the only teams an edge may be sent to).
// With params.pMirrorEdge above 0 and a `mirror`, an added edge is, with that probability, the
// mirror of one of the child's own edges. With params.pProgramCrossover above 0, a program
// mutation starts, with that probability, from cross_programs of the program and one drawn from
// the whole graph.
void mutate_team(Population& pop, std::uint32_t child,
                 const std::vector<std::uint32_t>& preexisting, const TrainParams& params,
                 const Archive& archive, Rng& rng, const EdgeMirror* mirror = nullptr);

// A child's parent among `parents` (root teams): the best by mean score of parentTournamentSize
// uniform draws (one draw, the uniform choice, by default).
std::uint32_t draw_parent(const Population& pop, const std::vector<std::uint32_t>& parents,
                          int tournament_size, Rng& rng);

// Step 1 of a generation: adds mutated copies of root teams (draw_parent) until there are nbRoots
// root teams. New and mutated programs are re-mutated until the archive finds them unique.
// With params.pTeamCrossover above 0, a copy is, with that probability, crossed with a second
// parent (cross_teams) before its mutation.
// With evolution "gegelati-1.4" it follows GEGELATI's populateTPG (gegelati_population.hpp).
// Returns, with "gegelati-1.4", how many new programs were accepted without the archive finding
// them unique (the bounded re-mutation gave up; GEGELATI has no bound); 0 with the default rules.
int populate(Population& pop, const TrainParams& params, const Archive& archive, Rng& rng,
             const EdgeMirror* mirror = nullptr);

}  // namespace tpgx::tpg
