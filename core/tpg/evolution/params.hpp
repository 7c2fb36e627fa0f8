#pragma once
// Evolution parameters with GEGELATI's names and defaults; loads the study's params.json
// (JSON with // comments, nested "mutation": {"tpg", "prog"}) unchanged.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tpgx::tpg {

struct TpgMutationParams {
  int nbRoots = 100;
  int initNbRoots = 0;  // 0: max(floor((1 - ratioDeletedRoots) * nbRoots), nbActions)
  int nbActions = 0;    // set from the environment when 0
  int maxInitOutgoingEdges = 3;
  int maxOutgoingEdges = 5;
  double pEdgeDeletion = 0.7;
  double pEdgeAddition = 0.7;
  double pProgramMutation = 0.2;
  double pEdgeDestinationChange = 0.1;
  double pEdgeDestinationIsAction = 0.5;
  bool forceProgramBehaviorChangeOnMutation = false;
};

struct ProgramMutationParams {
  int maxProgramSize = 96;
  double pDelete = 0.5;
  double pAdd = 0.5;
  double pMutate = 1.0;
  double pSwap = 1.0;
  double pConstantMutation = 0.5;
  double minConstValue = -100;
  double maxConstValue = 100;
  double pNewProgram = 0.0;
};

// Which rules evolve the population. kTpgExplain is this project's (docs/training.md, the default,
// which every bundled agent and checkpoint was made with); kGegelati14 follows GEGELATI 1.4.0's
// mutation, selection and archive rules one by one (params.json "evolution": "gegelati-1.4").
enum class EvolutionMode { kTpgExplain, kGegelati14 };

// "tpg-explain" or "gegelati-1.4".
const char* evolution_mode_name(EvolutionMode mode);

struct TrainParams {
  // tpg-explain's key, written in params only when it is not the default, so every other run's
  // parameters (in checkpoints and agents' provenance) read and write as before.
  EvolutionMode evolution = EvolutionMode::kTpgExplain;
  double ratioDeletedRoots = 0.5;
  int nbGenerations = 500;
  int nbIterationsPerPolicyEvaluation = 5;
  int maxNbActionsPerEval = 1000;
  int maxNbEvaluationPerPolicy = 1000;
  int nbRegisters = 8;
  int nbProgramConstant = 0;
  int archiveSize = 50;
  double archivingProbability = 0.05;
  int nbThreads = 0;  // 0: hardware threads (never stored in agents: results do not depend on it)
  // GEGELATI's switch: when true, the kept best root is chosen on validation forests (a fixed
  // set derived from the run seed, never the training or evaluation forests) instead of by its
  // training score. The two counts below are tpg-explain extensions that only matter then (and
  // are only written then, so other runs' parameters read and write as before).
  bool doValidation = false;
  int nbValidationEpisodes = 100;          // validation forests every candidate runs
  int nbValidatedRootsPerGeneration = 10;  // best new roots (by training score) validated
  int nbIterationsPerJob = 1;  // accepted for compatibility (AdversarialLearningAgent only)
  // tpg-explain's key: each child's parent is the best (by mean score) of this many surviving
  // roots drawn uniformly with replacement. 1, the default, is the uniform draw every earlier
  // run made (one draw, the same stream), and is not written in params.
  int parentTournamentSize = 1;
  // tpg-explain's key: when true, the removal step spares the best root of each action-profile
  // niche (its second most used action this generation, selection_rules.hpp). False, the
  // default, is every earlier run's removal, and is not written in params.
  bool actionProfileNiches = false;
  // tpg-explain's key: the instruction set of a run from a random graph, by name
  // (core/tpg/instruction_set.hpp: the study's 11 and min). Empty, the default, is the study's
  // set (study_instruction_names()) that every earlier run used, and is not written in params.
  std::vector<std::string> instructions;
  // tpg-explain's key: the probability that an edge added to a child is the mirror of one of its
  // own edges (edge_mirror.hpp), instead of a copy of another team's. Needs an environment with a
  // mirror (the drone forest without sector minima). 0, the default, draws nothing more than
  // every earlier run, and is not written in params.
  double pMirrorEdge = 0.0;
  // tpg-explain's key: the probability that a child starts from two parents (crossover.hpp): the
  // first parent's edges and the second's, cut back at random to maxOutgoingEdges, before the
  // usual mutation. 0, the default, draws nothing more than every earlier run, and is not written.
  double pTeamCrossover = 0.0;
  // tpg-explain's key: the probability that a program mutation starts from a one-point crossover
  // of the program with another drawn from the whole graph (crossover.hpp). 0, the default,
  // draws nothing more than every earlier run, and is not written in params.
  double pProgramCrossover = 0.0;
  // tpg-explain's key: when true, the removal step ranks roots by fitness sharing
  // (selection_rules.hpp, forest_shares) instead of their mean score. False, the default, is
  // every earlier run's removal, and is not written in params.
  bool fitnessSharing = false;
  // tpg-explain's key, with fitnessSharing only: each episode's share is raised to this power
  // before a root's shares are summed. Kelly and Heywood's TPG cubes the shares (3), which
  // favours a root that owns a few forests over one that shares many. 1, the default, is the
  // plain sum, and is not written in params.
  double fitnessSharingExponent = 1.0;
  TpgMutationParams tpg;
  ProgramMutationParams prog;

  int initial_roots(int nb_actions) const;
  // `instructions`, or the study's set when it is empty.
  const std::vector<std::string>& instruction_set() const;
};

// Throws tpgx::ConfigError naming the file and the key (unknown keys are errors).
TrainParams train_params_from_json(const nlohmann::json& doc, const std::string& origin);
TrainParams load_train_params(const std::filesystem::path& path);
// GEGELATI's layout; round-trips through train_params_from_json.
nlohmann::json train_params_to_json(const TrainParams& params);

}  // namespace tpgx::tpg
