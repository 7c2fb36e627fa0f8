// The study's params.json loads unchanged; unknown or ill-typed keys are errors naming the key.
#include <gtest/gtest.h>

#include "core/tpg/evolution/params.hpp"
#include "core/tpg/instruction_set.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::tpg {
namespace {

std::string params_error_of(const std::string& text) {
  try {
    train_params_from_json(parse_json_text(text, "params.json"), "params.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A tpg-explain key's refusals: `bad` is refused naming the key; `set` is refused with
// GEGELATI's rules, naming it; `unset` (its default) is accepted with them.
void expect_tpg_explain_key_checks(const std::string& key, const std::string& bad,
                                   const std::string& set, const std::string& unset) {
  const auto doc = [&](const std::string& value, bool gegelati) {
    return std::string("{") + (gegelati ? "\"evolution\": \"gegelati-1.4\", " : "") + "\"" + key +
           "\": " + value + "}";
  };
  EXPECT_NE(params_error_of(doc(bad, false)).find("'" + key + "'"), std::string::npos)
      << doc(bad, false);
  EXPECT_NE(params_error_of(doc(set, true)).find("'" + key + "'"), std::string::npos)
      << doc(set, true);
  EXPECT_EQ(params_error_of(doc(unset, true)), "") << doc(unset, true);
}

TEST(Params, StudyBestSettingLoads) {
  const TrainParams p =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  EXPECT_EQ(p.tpg.nbRoots, 288);
  EXPECT_EQ(p.nbGenerations, 250);
  EXPECT_EQ(p.maxNbActionsPerEval, 1200);
  EXPECT_EQ(p.nbRegisters, 16);
  EXPECT_EQ(p.nbProgramConstant, 5);
  EXPECT_DOUBLE_EQ(p.prog.minConstValue, -20);
  EXPECT_DOUBLE_EQ(p.prog.maxConstValue, 50);
  EXPECT_DOUBLE_EQ(p.prog.pMutate, 0.7);
  EXPECT_DOUBLE_EQ(p.archivingProbability, 0.01);
  EXPECT_EQ(p.archiveSize, 2000);
  EXPECT_EQ(p.initial_roots(40), 144);
}

TEST(Params, DefaultsAreGegelatis) {
  const TrainParams p = train_params_from_json(nlohmann::json::object(), "x");
  EXPECT_EQ(p.tpg.nbRoots, 100);
  EXPECT_EQ(p.nbRegisters, 8);
  EXPECT_EQ(p.maxNbActionsPerEval, 1000);
  EXPECT_DOUBLE_EQ(p.prog.pMutate, 1.0);
  EXPECT_EQ(p.initial_roots(40), 50);
}

TEST(Params, ErrorsNameTheKey) {
  EXPECT_NE(params_error_of(R"({"nbRoot": 3})").find("'nbRoot': unknown key"), std::string::npos);
  EXPECT_NE(params_error_of(R"({"mutation": {"tpg": {"pEdgeAdition": 0.5}}})")
                .find("'mutation.tpg.pEdgeAdition'"),
            std::string::npos);
  EXPECT_NE(params_error_of(R"({"nbRegisters": "16"})").find("'nbRegisters': expected an integer"),
            std::string::npos);
  EXPECT_NE(
      params_error_of(R"({"mutation": {"prog": {"pAdd": 1.5}}})").find("'mutation.prog.pAdd'"),
      std::string::npos);
  EXPECT_NE(params_error_of(R"({"archiveSize": 10,})").find("not valid JSON"), std::string::npos);
  EXPECT_EQ(params_error_of("// comment\n{\"nbRegisters\": 4 /* inline */}"), "");
}

TEST(Params, JsonRoundTrip) {
  TrainParams p;
  p.tpg.nbRoots = 17;
  p.prog.maxConstValue = 3.5;
  const TrainParams q = train_params_from_json(train_params_to_json(p), "x");
  EXPECT_EQ(train_params_to_json(p), train_params_to_json(q));
}

// The validation counts are tpg-explain's own keys: written only with doValidation, so the
// parameters of every other run (in checkpoints and agents' provenance) stay GEGELATI's.
TEST(Params, ValidationKeysOnlyWithDoValidation) {
  const TrainParams study =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  EXPECT_FALSE(train_params_to_json(study).contains("nbValidationEpisodes"));
  const TrainParams p = load_train_params(std::string(TPGX_SOURCE_DIR) +
                                          "/examples/params/study_best_validation.json");
  EXPECT_TRUE(p.doValidation);
  EXPECT_EQ(p.nbValidationEpisodes, 100);
  EXPECT_EQ(p.nbValidatedRootsPerGeneration, 10);
  const nlohmann::json written = train_params_to_json(p);
  EXPECT_EQ(written["nbValidationEpisodes"], 100);
  EXPECT_EQ(train_params_to_json(train_params_from_json(written, "x")), written);
  // Apart from the switch and its counts, it is the study's setting.
  nlohmann::json rest = written, study_json = train_params_to_json(study);
  rest.erase("nbValidationEpisodes");
  rest.erase("nbValidatedRootsPerGeneration");
  rest["doValidation"] = false;
  EXPECT_EQ(rest, study_json);
  EXPECT_NE(params_error_of(R"({"nbValidationEpisodes": 0})").find("'nbValidationEpisodes'"),
            std::string::npos);
  // The 576-root setting (issue 22's base; the bundled dynamic agent's runs add fitness
  // sharing to it): the same with twice the population.
  TrainParams doubled = load_train_params(std::string(TPGX_SOURCE_DIR) +
                                          "/examples/params/study_best_validation_576_roots.json");
  EXPECT_EQ(doubled.tpg.nbRoots, 576);
  doubled.tpg.nbRoots = p.tpg.nbRoots;
  EXPECT_EQ(train_params_to_json(doubled), written);
  // The 1152-root setting: the same with four times the study's population.
  TrainParams quadrupled = load_train_params(
      std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best_validation_1152_roots.json");
  EXPECT_EQ(quadrupled.tpg.nbRoots, 1152);
  quadrupled.tpg.nbRoots = p.tpg.nbRoots;
  EXPECT_EQ(train_params_to_json(quadrupled), written);
  // Issue 22's rows: each variant is the 576-root setting with exactly one key changed or added.
  doubled.tpg.nbRoots = 576;
  const nlohmann::json base = train_params_to_json(doubled);
  const std::pair<const char*, const char*> variants[] = {
      {"tournament4", "/parentTournamentSize"},
      {"niches", "/actionProfileNiches"},
      {"edges10", "/mutation/tpg/maxOutgoingEdges"},
      {"deep", "/mutation/tpg/pEdgeDestinationIsAction"},
      {"program24", "/mutation/prog/maxProgramSize"},
      {"deleted80", "/ratioDeletedRoots"},
      {"validate40", "/nbValidatedRootsPerGeneration"},
      {"min", "/instructions"},
      {"mirror", "/pMirrorEdge"},
      {"team_crossover", "/pTeamCrossover"},
      {"program_crossover", "/pProgramCrossover"},
      {"sharing", "/fitnessSharing"}};
  for (const auto& [name, path] : variants) {
    const std::string file = std::string(TPGX_SOURCE_DIR) +
                             "/examples/params/study_best_validation_576_roots_" + name + ".json";
    const nlohmann::json patch =
        nlohmann::json::diff(base, train_params_to_json(load_train_params(file)));
    ASSERT_EQ(patch.size(), 1u) << file << ": " << patch.dump();
    EXPECT_EQ(patch[0]["path"], path) << file;
  }
  // Cubed shares: the sharing setting with one key added.
  const std::string prefix =
      std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best_validation_576_roots_sharing";
  const nlohmann::json cubed =
      nlohmann::json::diff(train_params_to_json(load_train_params(prefix + ".json")),
                           train_params_to_json(load_train_params(prefix + "_cubed.json")));
  ASSERT_EQ(cubed.size(), 1u) << cubed.dump();
  EXPECT_EQ(cubed[0]["path"], "/fitnessSharingExponent");
  EXPECT_EQ(cubed[0]["value"], 3.0);
}

// "evolution" picks the rule set; the default is not written, so every other run's parameters
// (checkpoints, agents' provenance) stay exactly as they were.
TEST(Params, EvolutionModeKey) {
  const TrainParams study =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  EXPECT_EQ(study.evolution, EvolutionMode::kTpgExplain);
  EXPECT_FALSE(train_params_to_json(study).contains("evolution"));
  const TrainParams g =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best_gegelati.json");
  EXPECT_EQ(g.evolution, EvolutionMode::kGegelati14);
  nlohmann::json written = train_params_to_json(g);
  EXPECT_EQ(written["evolution"], "gegelati-1.4");
  EXPECT_EQ(train_params_to_json(train_params_from_json(written, "x")), written);
  written.erase("evolution");
  EXPECT_EQ(written, train_params_to_json(study));
  EXPECT_EQ(train_params_from_json(nlohmann::json{{"evolution", "tpg-explain"}}, "x").evolution,
            EvolutionMode::kTpgExplain);
  EXPECT_NE(params_error_of(R"({"evolution": "gegelati"})").find("'evolution'"), std::string::npos);
  // GEGELATI's constants are int32: the bounds must be integers in that mode.
  EXPECT_NE(params_error_of(
                R"({"evolution": "gegelati-1.4", "mutation": {"prog": {"minConstValue": -1.5}}})")
                .find("'mutation.prog.minConstValue'"),
            std::string::npos);
  EXPECT_EQ(params_error_of(R"({"mutation": {"prog": {"minConstValue": -1.5}}})"), "");
}

// parentTournamentSize is tpg-explain's key: written only when it is not 1, refused below 1 and
// with GEGELATI's rules (which draw parents uniformly).
TEST(Params, ParentTournamentSizeKey) {
  const TrainParams study =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  EXPECT_EQ(study.parentTournamentSize, 1);
  EXPECT_FALSE(train_params_to_json(study).contains("parentTournamentSize"));
  const TrainParams p = train_params_from_json(nlohmann::json{{"parentTournamentSize", 4}}, "x");
  EXPECT_EQ(p.parentTournamentSize, 4);
  const nlohmann::json written = train_params_to_json(p);
  EXPECT_EQ(written["parentTournamentSize"], 4);
  EXPECT_EQ(train_params_to_json(train_params_from_json(written, "x")), written);
  expect_tpg_explain_key_checks("parentTournamentSize", "0", "2", "1");
}

// instructions is tpg-explain's key: the study's set when absent (or given as the study's list,
// which is not written back), any set of known names otherwise; unknown names, repeats, an
// empty list and another set with GEGELATI's rules are refused, naming the field.
TEST(Params, InstructionsKey) {
  const TrainParams study =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  EXPECT_TRUE(study.instructions.empty());
  EXPECT_EQ(study.instruction_set(), study_instruction_names());
  EXPECT_FALSE(train_params_to_json(study).contains("instructions"));
  nlohmann::json listed = {{"instructions", study_instruction_names()}};
  EXPECT_TRUE(train_params_from_json(listed, "x").instructions.empty());
  std::vector<std::string> with_min = study_instruction_names();
  with_min.push_back("min");
  const TrainParams p = train_params_from_json(nlohmann::json{{"instructions", with_min}}, "x");
  EXPECT_EQ(p.instruction_set(), with_min);
  const nlohmann::json written = train_params_to_json(p);
  EXPECT_EQ(written["instructions"], with_min);
  EXPECT_EQ(train_params_to_json(train_params_from_json(written, "x")), written);
  EXPECT_EQ(train_params_from_json(nlohmann::json{{"instructions", {"min", "add"}}}, "x")
                .instruction_set(),
            (std::vector<std::string>{"min", "add"}));
  for (const char* bad :
       {R"({"instructions": ["add", "cube"]})", R"({"instructions": ["add", "add"]})",
        R"({"instructions": []})", R"({"instructions": "add"})", R"({"instructions": ["add", 3]})",
        R"({"evolution": "gegelati-1.4", "instructions": ["add", "min"]})"})
    EXPECT_NE(params_error_of(bad).find("'instructions"), std::string::npos) << bad;
  EXPECT_NE(params_error_of(R"({"instructions": ["add", "cube"]})").find("known: minus, add"),
            std::string::npos);
  EXPECT_EQ(
      params_error_of(R"({"evolution": "gegelati-1.4", "instructions": ["minus", "add", "mult",
            "div", "max", "exp", "ln", "cos", "sin", "tan", "relu"]})"),
      "");
}

// pMirrorEdge, pTeamCrossover and pProgramCrossover are tpg-explain's probabilities: 0 by
// default and then not written, in [0, 1], refused above 0 with GEGELATI's rules (which copy
// one parent per child, add copies of other teams' edges and only mutate programs).
TEST(Params, TpgExplainProbabilityKeys) {
  const TrainParams study =
      load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  const nlohmann::json study_written = train_params_to_json(study);
  const std::pair<const char*, double TrainParams::*> keys[] = {
      {"pMirrorEdge", &TrainParams::pMirrorEdge},
      {"pTeamCrossover", &TrainParams::pTeamCrossover},
      {"pProgramCrossover", &TrainParams::pProgramCrossover}};
  for (const auto& [key, member] : keys) {
    SCOPED_TRACE(key);
    EXPECT_EQ(study.*member, 0.0);
    EXPECT_FALSE(study_written.contains(key));
    const TrainParams p = train_params_from_json(nlohmann::json{{key, 0.5}}, "x");
    EXPECT_EQ(p.*member, 0.5);
    for (const auto& [other, other_member] : keys) {
      if (other_member != member) {
        EXPECT_EQ(p.*other_member, 0.0) << other;
      }
    }
    const nlohmann::json written = train_params_to_json(p);
    EXPECT_EQ(written[key], 0.5);
    EXPECT_EQ(train_params_to_json(train_params_from_json(written, "x")), written);
    expect_tpg_explain_key_checks(key, "1.5", "0.5", "0");
    expect_tpg_explain_key_checks(key, "-0.1", "0.5", "0");
  }
  // fitnessSharing, a switch: the same rules.
  EXPECT_FALSE(study.fitnessSharing);
  EXPECT_FALSE(study_written.contains("fitnessSharing"));
  const TrainParams sharing = train_params_from_json(nlohmann::json{{"fitnessSharing", true}}, "x");
  EXPECT_TRUE(sharing.fitnessSharing);
  EXPECT_EQ(train_params_to_json(sharing)["fitnessSharing"], true);
  expect_tpg_explain_key_checks("fitnessSharing", "1", "true", "false");
  // fitnessSharingExponent: 1 (not written) unless set, with fitnessSharing only.
  EXPECT_DOUBLE_EQ(study.fitnessSharingExponent, 1.0);
  EXPECT_FALSE(train_params_to_json(sharing).contains("fitnessSharingExponent"));
  const nlohmann::json cubed_doc = {{"fitnessSharing", true}, {"fitnessSharingExponent", 3}};
  const TrainParams cubed = train_params_from_json(cubed_doc, "x");
  EXPECT_DOUBLE_EQ(cubed.fitnessSharingExponent, 3.0);
  const nlohmann::json cubed_written = train_params_to_json(cubed);
  EXPECT_EQ(cubed_written["fitnessSharingExponent"], 3.0);
  EXPECT_EQ(train_params_to_json(train_params_from_json(cubed_written, "x")), cubed_written);
  EXPECT_NE(params_error_of(R"({"fitnessSharingExponent": 3})").find("needs \"fitnessSharing\""),
            std::string::npos);
  EXPECT_EQ(params_error_of(R"({"fitnessSharing": true, "fitnessSharingExponent": 1})"), "");
  expect_tpg_explain_key_checks("fitnessSharingExponent", "20", "3", "1");
}

}  // namespace
}  // namespace tpgx::tpg
