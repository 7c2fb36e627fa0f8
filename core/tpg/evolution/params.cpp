#include "core/tpg/evolution/params.hpp"

#include <algorithm>
#include <cmath>

#include "core/tpg/instruction_set.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {

const std::vector<std::string>& TrainParams::instruction_set() const {
  return instructions.empty() ? study_instruction_names() : instructions;
}

int TrainParams::initial_roots(int nb_actions) const {
  if (tpg.initNbRoots > 0) return tpg.initNbRoots;
  return std::max(static_cast<int>(std::floor((1.0 - ratioDeletedRoots) * tpg.nbRoots)),
                  nb_actions);
}

const char* evolution_mode_name(EvolutionMode mode) {
  return mode == EvolutionMode::kGegelati14 ? "gegelati-1.4" : "tpg-explain";
}

namespace {
// Every child mutates at least one program, and a program is mutated again until something
// changed: refuse the settings under which that can never happen (GEGELATI loops forever).
void check_mutations_terminate(const TrainParams& p, const std::string& origin) {
  if (p.tpg.pProgramMutation <= 0)
    throw ConfigError(origin +
                      ": field 'mutation.tpg.pProgramMutation': must be above 0 (every child "
                      "mutates at least one program; with 0 none is ever drawn)");
  const ProgramMutationParams& g = p.prog;
  // A line can always be altered; constants only when there are some, and (GEGELATI's forced
  // change of behaviour) only when some line reads them, which nothing guarantees. Adding needs
  // room, deleting or swapping a second line: with both, every program size has one of them.
  const bool forced =
      p.evolution == EvolutionMode::kGegelati14 && p.tpg.forceProgramBehaviorChangeOnMutation;
  const bool always_changes =
      g.pMutate > 0 || (g.pConstantMutation > 0 && p.nbProgramConstant > 0 && !forced) ||
      (g.maxProgramSize >= 2 && g.pAdd > 0 && (g.pDelete > 0 || g.pSwap > 0));
  if (!always_changes)
    throw ConfigError(
        origin +
        ": field 'mutation.prog': a program mutation could never change some programs (and "
        "would be retried forever): set pMutate above 0, or maxProgramSize >= 2 with pAdd and "
        "one of pDelete or pSwap above 0" +
        (forced ? std::string() : ", or pConstantMutation above 0 with nbProgramConstant >= 1"));
}
}  // namespace

TrainParams train_params_from_json(const nlohmann::json& doc, const std::string& origin) {
  TrainParams p;
  JsonFields top(doc, origin);
  constexpr int kBig = 1 << 30;
  std::string evolution = evolution_mode_name(p.evolution);
  top.read("evolution", evolution);
  if (evolution == evolution_mode_name(EvolutionMode::kGegelati14))
    p.evolution = EvolutionMode::kGegelati14;
  else if (evolution != evolution_mode_name(EvolutionMode::kTpgExplain))
    top.fail("evolution", "'" + evolution + "' is neither 'tpg-explain' nor 'gegelati-1.4'");
  top.read("ratioDeletedRoots", p.ratioDeletedRoots, 0.0, 1.0);
  top.read("nbGenerations", p.nbGenerations, 0, kBig);
  top.read("nbIterationsPerPolicyEvaluation", p.nbIterationsPerPolicyEvaluation, 1, kBig);
  top.read("maxNbActionsPerEval", p.maxNbActionsPerEval, 1, kBig);
  top.read("maxNbEvaluationPerPolicy", p.maxNbEvaluationPerPolicy, 1, kBig);
  top.read("nbRegisters", p.nbRegisters, 1, 256);
  top.read("nbProgramConstant", p.nbProgramConstant, 0, 65535);
  top.read("archiveSize", p.archiveSize, 0, kBig);
  top.read("archivingProbability", p.archivingProbability, 0.0, 1.0);
  top.read("nbThreads", p.nbThreads, 0, 1024);
  top.read("doValidation", p.doValidation);
  top.read("nbValidationEpisodes", p.nbValidationEpisodes, 1, 1 << 20);
  top.read("nbValidatedRootsPerGeneration", p.nbValidatedRootsPerGeneration, 1, kBig);
  top.read("nbIterationsPerJob", p.nbIterationsPerJob, 1, kBig);
  top.read("parentTournamentSize", p.parentTournamentSize, 1, kBig);
  top.read("actionProfileNiches", p.actionProfileNiches);
  top.read("pMirrorEdge", p.pMirrorEdge, 0.0, 1.0);
  top.read("pTeamCrossover", p.pTeamCrossover, 0.0, 1.0);
  top.read("pProgramCrossover", p.pProgramCrossover, 0.0, 1.0);
  top.read("fitnessSharing", p.fitnessSharing);
  top.read("fitnessSharingExponent", p.fitnessSharingExponent, 0.1, 10.0);
  if (p.fitnessSharingExponent != 1.0 && !p.fitnessSharing)
    top.fail("fitnessSharingExponent", "needs \"fitnessSharing\": true");
  top.read("instructions", p.instructions, 1, kOpcodeCount);
  for (std::size_t i = 0; i < p.instructions.size(); ++i) {
    const std::string& name = p.instructions[i];
    if (!opcode_from_name(name)) {
      std::string known;
      for (int op = 0; op < kOpcodeCount; ++op)
        known += (op ? ", " : "") + std::string(opcode_name(static_cast<Opcode>(op)));
      top.fail("instructions", "'" + name + "' is not an instruction; known: " + known);
    }
    if (std::find(p.instructions.begin(), p.instructions.begin() + static_cast<long>(i), name) !=
        p.instructions.begin() + static_cast<long>(i))
      top.fail("instructions", "'" + name + "' appears twice");
  }
  // The study's list is the default: normalise it away, so the file reads and writes as one
  // without the key.
  if (p.instructions == study_instruction_names()) p.instructions.clear();
  JsonFields mutation = top.object("mutation");
  JsonFields tpg = mutation.object("tpg");
  tpg.read("nbRoots", p.tpg.nbRoots, 1, kBig);
  tpg.read("initNbRoots", p.tpg.initNbRoots, 0, kBig);
  tpg.read("nbActions", p.tpg.nbActions, 0, kBig);
  tpg.read("maxInitOutgoingEdges", p.tpg.maxInitOutgoingEdges, 2, 1 << 16);
  tpg.read("maxOutgoingEdges", p.tpg.maxOutgoingEdges, 2, 1 << 16);
  tpg.read("pEdgeDeletion", p.tpg.pEdgeDeletion, 0.0, 1.0);
  tpg.read("pEdgeAddition", p.tpg.pEdgeAddition, 0.0, 1.0);
  tpg.read("pProgramMutation", p.tpg.pProgramMutation, 0.0, 1.0);
  tpg.read("pEdgeDestinationChange", p.tpg.pEdgeDestinationChange, 0.0, 1.0);
  tpg.read("pEdgeDestinationIsAction", p.tpg.pEdgeDestinationIsAction, 0.0, 1.0);
  tpg.read("forceProgramBehaviorChangeOnMutation", p.tpg.forceProgramBehaviorChangeOnMutation);
  tpg.reject_unknown();
  JsonFields prog = mutation.object("prog");
  prog.read("maxProgramSize", p.prog.maxProgramSize, 1, 1 << 16);
  prog.read("pDelete", p.prog.pDelete, 0.0, 1.0);
  prog.read("pAdd", p.prog.pAdd, 0.0, 1.0);
  prog.read("pMutate", p.prog.pMutate, 0.0, 1.0);
  prog.read("pSwap", p.prog.pSwap, 0.0, 1.0);
  prog.read("pConstantMutation", p.prog.pConstantMutation, 0.0, 1.0);
  prog.read("minConstValue", p.prog.minConstValue, -1e12, 1e12);
  prog.read("maxConstValue", p.prog.maxConstValue, -1e12, 1e12);
  prog.read("pNewProgram", p.prog.pNewProgram, 0.0, 1.0);
  prog.reject_unknown();
  mutation.reject_unknown();
  top.reject_unknown();
  if (p.prog.minConstValue > p.prog.maxConstValue)
    throw ConfigError(origin + ": field 'mutation.prog.minConstValue': greater than maxConstValue");
  if (p.tpg.maxInitOutgoingEdges > p.tpg.maxOutgoingEdges)
    throw ConfigError(origin +
                      ": field 'mutation.tpg.maxInitOutgoingEdges': greater than maxOutgoingEdges");
  check_mutations_terminate(p, origin);
  if (p.evolution == EvolutionMode::kGegelati14) {
    // tpg-explain's search keys: whether each is set away from its default, and why GEGELATI's
    // rules cannot honour it.
    const struct {
      bool set;
      const char* field;
      const char* why;
    } extensions[] = {
        {p.parentTournamentSize != 1, "parentTournamentSize",
         "GEGELATI 1.4.0 draws parents uniformly; tournaments need"},
        {p.actionProfileNiches, "actionProfileNiches",
         "GEGELATI 1.4.0 removes the worst roots whatever they do; niches need"},
        {p.pMirrorEdge > 0, "pMirrorEdge",
         "GEGELATI 1.4.0 adds copies of other teams' edges only; mirrored edges need"},
        {p.pTeamCrossover > 0, "pTeamCrossover",
         "GEGELATI 1.4.0 copies one parent per child; crossover needs"},
        {p.pProgramCrossover > 0, "pProgramCrossover",
         "GEGELATI 1.4.0 only mutates programs; crossover needs"},
        {p.fitnessSharing, "fitnessSharing",
         "GEGELATI 1.4.0 ranks roots by their mean score; fitness sharing needs"},
        {!p.instructions.empty(), "instructions",
         "the gegelati-1.4 mode runs the study's 11 instructions; another set needs"}};
    for (const auto& e : extensions)
      if (e.set)
        throw ConfigError(origin + ": field '" + e.field + "': " + e.why +
                          " evolution 'tpg-explain'");
    // GEGELATI's constants are int32 drawn in [minConstValue, maxConstValue] (it reads the two
    // keys with asInt).
    for (const auto& [key, value] : {std::pair{"minConstValue", p.prog.minConstValue},
                                     std::pair{"maxConstValue", p.prog.maxConstValue}})
      if (value != std::trunc(value) || std::fabs(value) > 2147483647.0)
        throw ConfigError(origin + ": field 'mutation.prog." + key +
                          "': must be a 32-bit integer with evolution 'gegelati-1.4'");
  }
  return p;
}

TrainParams load_train_params(const std::filesystem::path& path) {
  return train_params_from_json(load_json_file(path), path.string());
}

nlohmann::json train_params_to_json(const TrainParams& p) {
  nlohmann::json j = {
      {"ratioDeletedRoots", p.ratioDeletedRoots},
      {"nbGenerations", p.nbGenerations},
      {"nbIterationsPerPolicyEvaluation", p.nbIterationsPerPolicyEvaluation},
      {"maxNbActionsPerEval", p.maxNbActionsPerEval},
      {"maxNbEvaluationPerPolicy", p.maxNbEvaluationPerPolicy},
      {"nbRegisters", p.nbRegisters},
      {"nbProgramConstant", p.nbProgramConstant},
      {"archiveSize", p.archiveSize},
      {"archivingProbability", p.archivingProbability},
      {"doValidation", p.doValidation},
      {"nbIterationsPerJob", p.nbIterationsPerJob},
      {"mutation",
       {{"tpg",
         {{"nbRoots", p.tpg.nbRoots},
          {"initNbRoots", p.tpg.initNbRoots},
          {"nbActions", p.tpg.nbActions},
          {"maxInitOutgoingEdges", p.tpg.maxInitOutgoingEdges},
          {"maxOutgoingEdges", p.tpg.maxOutgoingEdges},
          {"pEdgeDeletion", p.tpg.pEdgeDeletion},
          {"pEdgeAddition", p.tpg.pEdgeAddition},
          {"pProgramMutation", p.tpg.pProgramMutation},
          {"pEdgeDestinationChange", p.tpg.pEdgeDestinationChange},
          {"pEdgeDestinationIsAction", p.tpg.pEdgeDestinationIsAction},
          {"forceProgramBehaviorChangeOnMutation", p.tpg.forceProgramBehaviorChangeOnMutation}}},
        {"prog",
         {{"maxProgramSize", p.prog.maxProgramSize},
          {"pDelete", p.prog.pDelete},
          {"pAdd", p.prog.pAdd},
          {"pMutate", p.prog.pMutate},
          {"pSwap", p.prog.pSwap},
          {"pConstantMutation", p.prog.pConstantMutation},
          {"minConstValue", p.prog.minConstValue},
          {"maxConstValue", p.prog.maxConstValue},
          {"pNewProgram", p.prog.pNewProgram}}}}}};
  if (p.evolution != EvolutionMode::kTpgExplain) j["evolution"] = evolution_mode_name(p.evolution);
  if (p.parentTournamentSize != 1) j["parentTournamentSize"] = p.parentTournamentSize;
  if (p.actionProfileNiches) j["actionProfileNiches"] = true;
  if (!p.instructions.empty()) j["instructions"] = p.instructions;
  if (p.pMirrorEdge > 0) j["pMirrorEdge"] = p.pMirrorEdge;
  if (p.pTeamCrossover > 0) j["pTeamCrossover"] = p.pTeamCrossover;
  if (p.pProgramCrossover > 0) j["pProgramCrossover"] = p.pProgramCrossover;
  if (p.fitnessSharing) j["fitnessSharing"] = true;
  if (p.fitnessSharingExponent != 1.0) j["fitnessSharingExponent"] = p.fitnessSharingExponent;
  if (p.doValidation) {
    j["nbValidationEpisodes"] = p.nbValidationEpisodes;
    j["nbValidatedRootsPerGeneration"] = p.nbValidatedRootsPerGeneration;
  }
  return j;
}

}  // namespace tpgx::tpg
