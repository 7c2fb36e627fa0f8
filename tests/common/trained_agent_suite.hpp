#pragma once
// A test suite around one agent trained once, in a scratch folder, by the built tpg-explain
// (SetUpTestSuite): the suite's tests then run commands on it. `Suite` is the deriving fixture
// (one set of statics per suite).
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "core/util/atomic_file.hpp"
#include "tests/common/cli.hpp"

namespace tpgx::testing {

// The params of a small run (archive of 50, 8 registers, programs of at most 20 lines, teams of
// 2 to 5 edges): a few seconds of training.
inline std::string small_run_params(int generations, int roots, int max_actions, int episodes) {
  return nlohmann::json{{"nbGenerations", generations},
                        {"maxNbActionsPerEval", max_actions},
                        {"nbIterationsPerPolicyEvaluation", episodes},
                        {"archiveSize", 50},
                        {"nbRegisters", 8},
                        {"mutation",
                         {{"tpg",
                           {{"nbRoots", roots}, {"maxInitOutgoingEdges", 3}, {"maxOutgoingEdges", 5}}},
                          {"prog", {{"maxProgramSize", 20}}}}}}
      .dump();
}

template <class Suite>
class TrainedAgentSuite : public ::testing::Test {
 protected:
  // Writes `params` to params.json and runs `train --params params.json TRAIN_ARGS -o agent.json`.
  static void train_once(const std::string& scratch_name, const std::string& params,
                         const std::string& train_args) {
    scratch_ = new ScratchDir(scratch_name);
    write_file_atomic(*scratch_ / "params.json", params);
    trained_ = run_cli(scratch_->path(), "train --params " + path("params.json") + " " +
                                             train_args + " -o " + path("agent.json"));
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  static std::string path(const std::string& name) { return shell_word((*scratch_ / name).string()); }
  static CliResult cli(const std::string& args) { return run_cli(scratch_->path(), args); }
  static nlohmann::json json_of(const CliResult& r) { return nlohmann::json::parse(r.out); }

  static inline ScratchDir* scratch_ = nullptr;
  static inline CliResult trained_;
};

}  // namespace tpgx::testing
