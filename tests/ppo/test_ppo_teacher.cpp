// A PPO model as the teacher of TPG training (core/ppo/teacher.hpp): the training score is the
// environment's minus the weighted mean disagreement with the teacher over the episode,
// validation keeps the environment's own score, the run records its teacher and a checkpoint of
// another teacher is refused; `train --teacher` end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/teacher.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/sha256.hpp"
#include "tests/common/cli.hpp"
#include "tests/common/trained_agent_suite.hpp"
#include "tests/ppo/ppo_testing.hpp"

namespace tpgx::ppo {
namespace {

using tpgx::testing::CliResult;
using tpgx::testing::ScratchDir;
using tpgx::testing::shell_word;

// 1 - p(action) / max p over the teacher's softmax, computed here in long double from the
// probabilities themselves.
double disagreement_at(Mlp<float>& net, double scale, const double* observation, int action) {
  AlignedVector<float> input(static_cast<std::size_t>(net.inputs()));
  for (int i = 0; i < net.inputs(); ++i) input[i] = static_cast<float>(observation[i] * scale);
  const float* z = net.forward(input.data(), 1);
  long double sum = 0, top = 0;
  std::vector<long double> p(static_cast<std::size_t>(net.outputs()));
  for (int a = 0; a < net.outputs(); ++a) sum += p[a] = std::exp(static_cast<long double>(z[a]));
  for (long double& v : p) top = std::max(top, v /= sum);
  return static_cast<double>(1 - p[action] / top);
}

TEST(Teacher, ScoreIsTheEnvironmentsMinusTheWeightedMeanDisagreement) {
  const forest::ForestConfig forest = testing::static50();
  const PpoModel model(PpoConfig{}, forest, 5);
  const double weight = 30;
  auto env = teacher_environment_factory(forest, model, {weight}, "model.json")();
  forest::ForestEnv plain(forest);
  Mlp<float> net = model.policy;
  std::vector<double> means;
  for (const int sideways : {15, 4}) {
    env->reset(3);
    plain.reset(3);
    double disagreement = 0;
    int steps = 0;
    bool done = false;
    while (!done && steps < 400) {
      // Mostly one forward speed, sometimes another action: episodes of some length.
      const int action = steps % 7 == 0 ? sideways : 8;
      const double d = disagreement_at(net, model.observation_scale(), plain.observation(), action);
      EXPECT_GE(d, 0);
      EXPECT_LT(d, 1);
      disagreement += d;
      for (int i = 0; i < forest.n_lidar_beams; ++i)
        ASSERT_EQ(env->observation()[i], plain.observation()[i]);
      done = env->step(action);
      EXPECT_EQ(done, plain.step(action) != forest::Outcome::Running);
      ++steps;
    }
    EXPECT_GT(steps, 10);
    means.push_back(disagreement / steps);
    EXPECT_NEAR(env->score(), plain.tpg_score() - weight * disagreement / steps, 1e-9);
  }
  EXPECT_GT(means[0], 0);
  EXPECT_NE(means[0], means[1]);  // other actions, another disagreement
  // reset starts again; before any step the score is the environment's.
  env->reset(3);
  plain.reset(3);
  EXPECT_DOUBLE_EQ(env->score(), plain.tpg_score());
  // Acting as the teacher does (its greedy choice) costs nothing.
  const train::Policy greedy = greedy_policy(model)();
  for (int step = 0; step < 50; ++step) {
    const int action = greedy(plain.observation());
    plain.step(action);
    if (env->step(action)) break;
  }
  EXPECT_DOUBLE_EQ(env->score(), plain.tpg_score());
}

TEST(Teacher, RefusesAModelOfOtherShapeAndAWeightThatIsNotPositive) {
  const forest::ForestConfig forest = testing::static50();
  const PpoModel model(PpoConfig{}, forest, 5);
  forest::ForestConfig wide = forest;
  wide.n_lidar_beams = 36;
  try {
    teacher_environment_factory(wide, model, {}, "--teacher m.json");
    FAIL() << "a 72-beam teacher was accepted for 36 beams";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--teacher m.json: the teacher reads 72 values"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("36 LiDAR beams"), std::string::npos) << e.what();
  }
  forest::ForestConfig fewer_actions = forest;
  fewer_actions.nb_actions = 20;
  EXPECT_THROW(teacher_environment_factory(fewer_actions, model, {}, "m.json"), ConfigError);
  for (const double w : {0.0, -1.0, std::nan("")})
    EXPECT_THROW(teacher_environment_factory(forest, model, {w}, "m.json"), ConfigError);
}

// With "previous_scan", the teacher of one scan reads the current scan: the first 72 values.
TEST(Teacher, AOneScanTeacherTeachesAnAgentThatSeesThePreviousScanToo) {
  const forest::ForestConfig forest = testing::static50();
  forest::ForestConfig two_scans = forest;
  two_scans.previous_scan = true;
  const PpoModel model(PpoConfig{}, forest, 5);
  auto env = teacher_environment_factory(two_scans, model, {40}, "m.json")();
  ASSERT_EQ(env->observation_size(), 144);
  forest::ForestEnv plain(two_scans);
  Mlp<float> net = model.policy;
  env->reset(5);
  plain.reset(5);
  double disagreement = 0;
  int steps = 0;
  for (bool done = false; !done && steps < 60; ++steps) {
    const int action = steps % 5 == 0 ? 33 : 8;
    disagreement += disagreement_at(net, model.observation_scale(), plain.observation(), action);
    done = env->step(action);
    plain.step(action);
  }
  EXPECT_NEAR(env->score(), plain.tpg_score() - 40 * disagreement / steps, 1e-9);
  // A two-scan teacher cannot teach a one-scan agent.
  const PpoModel wide_model(PpoConfig{}, two_scans, 5);
  EXPECT_THROW(teacher_environment_factory(forest, wide_model, {}, "m.json"), ConfigError);
}

tpg::TrainParams tiny_params() {
  tpg::TrainParams p =
      tpg::load_train_params(std::string(TPGX_SOURCE_DIR) + "/examples/params/study_best.json");
  p.tpg.nbRoots = 30;
  p.nbIterationsPerPolicyEvaluation = 2;
  p.maxNbActionsPerEval = 250;
  p.archiveSize = 100;
  p.doValidation = true;
  p.nbValidationEpisodes = 4;
  p.nbValidatedRootsPerGeneration = 3;
  return p;
}

tpg::TrainerSetup teacher_setup(int threads, double weight, const std::filesystem::path& file) {
  const forest::ForestConfig forest = testing::static50();
  const PpoModel model = load_model(file);
  tpg::TrainerSetup s;
  s.params = tiny_params();
  s.make_validation_environment = train::forest_environment_factory(forest);
  s.make_environment = teacher_environment_factory(forest, model, {weight}, file.string());
  s.run_seed = 4;
  s.threads = threads;
  s.environment_description = forest::forest_config_to_json(forest);
  s.teacher_description = teacher_description(file, {weight});
  return s;
}

TEST(Teacher, TrainingValidatesOnTheEnvironmentsScoreAndRecordsTheTeacher) {
  const auto dir = testing::scratch_dir();
  const PpoModel model(PpoConfig{}, testing::static50(), 9);
  save_model(model, dir / "teacher.json");
  const tpg::TrainerSetup setup = teacher_setup(2, 50, dir / "teacher.json");
  tpg::Trainer t(setup);
  for (int g = 0; g < 4; ++g) t.run_generation();
  const tpg::Agent agent = t.best_agent();

  // The kept score is the plain environment's, on the validation forests.
  const train::Policy policy = train::agent_policy(agent)();
  forest::ForestEnv plain(testing::static50());
  double sum = 0;
  for (int e = 0; e < setup.params.nbValidationEpisodes; ++e) {
    plain.reset(tpg::validation_seed(setup.run_seed, e));
    for (int step = 0; step < setup.params.maxNbActionsPerEval; ++step)
      if (plain.step(policy(plain.observation())) != forest::Outcome::Running) break;
    sum += plain.tpg_score();
  }
  EXPECT_DOUBLE_EQ(sum / setup.params.nbValidationEpisodes, t.best_score());

  // Provenance names the teacher by its bytes.
  ASSERT_TRUE(agent.provenance.contains("teacher"));
  EXPECT_EQ(agent.provenance["teacher"]["sha256"], sha256_hex(read_file(dir / "teacher.json")));
  EXPECT_EQ(agent.provenance["teacher"]["weight"], 50);

  // The teacher changes the search: the training scores are not the environment's.
  tpg::TrainerSetup without = setup;
  without.make_environment = setup.make_validation_environment;
  without.make_validation_environment = nullptr;
  without.teacher_description = nullptr;
  tpg::Trainer plain_run(without);
  plain_run.run_generation();
  tpg::Trainer taught(setup);
  taught.run_generation();
  EXPECT_NE(plain_run.population().to_json(), taught.population().to_json());

  // The same agent at one thread, and after a checkpoint and resume; a checkpoint of another
  // teacher, or of none, is refused.
  {
    tpg::Trainer first(teacher_setup(1, 50, dir / "teacher.json"));
    for (int g = 0; g < 2; ++g) first.run_generation();
    first.save_checkpoint(dir / "ck.cbor");
  }
  tpg::Trainer resumed(teacher_setup(1, 50, dir / "teacher.json"));
  resumed.load_checkpoint(dir / "ck.cbor");
  for (int g = 2; g < 4; ++g) resumed.run_generation();
  EXPECT_EQ(tpg::agent_file_text(resumed.best_agent()), tpg::agent_file_text(agent));
  tpg::Trainer other_weight(teacher_setup(1, 20, dir / "teacher.json"));
  EXPECT_THROW(other_weight.load_checkpoint(dir / "ck.cbor"), ConfigError);
  tpg::Trainer no_teacher(without);
  try {
    no_teacher.load_checkpoint(dir / "ck.cbor");
    FAIL() << "a checkpoint with a teacher was resumed without one";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'teacher'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// `train --teacher` through the real command.
TEST(Teacher, CliTrainsWithATeacherAndRefusesBadUse) {
  const ScratchDir scratch("teacher_cli");
  const PpoModel model(PpoConfig{}, testing::static50(), 9);
  save_model(model, scratch / "teacher.json");
  write_file_atomic(scratch / "params.json", tpgx::testing::small_run_params(3, 20, 200, 2));
  const std::string base =
      "train --params " + shell_word((scratch / "params.json").string()) + " --seed 2 --threads 1 ";
  const std::string static50 =
      "--env " + shell_word(std::string(TPGX_SOURCE_DIR) + "/examples/envs/static50.json") + " ";
  const std::string teacher = shell_word((scratch / "teacher.json").string());
  auto run = [&](const std::string& args) {
    return tpgx::testing::run_cli(scratch.path(), base + args);
  };

  const CliResult ok = run(static50 + "--teacher " + teacher + " --teacher-weight 20 -o " +
                           shell_word((scratch / "a.json").string()));
  ASSERT_EQ(ok.code, 0) << ok.err;
  const tpg::Agent agent = tpg::load_agent(scratch / "a.json");
  EXPECT_EQ(agent.provenance["teacher"]["weight"], 20);
  EXPECT_EQ(agent.provenance["teacher"]["sha256"], sha256_hex(read_file(scratch / "teacher.json")));

  struct Bad {
    std::string args, message;
  };
  const std::string corridor_env =
      shell_word(std::string(TPGX_SOURCE_DIR) + "/examples/envs/corridor.json");
  for (const Bad& bad : std::vector<Bad>{
           {static50 + "--teacher-weight 0.5", "--teacher-weight: needs --teacher MODEL"},
           {static50 + "--teacher " + teacher + " --teacher-weight 0",
            "--teacher-weight: expected a finite"},
           {static50 + "--teacher " + teacher + " --teacher-weight nan", "--teacher-weight"},
           {static50 + "--algo ppo --steps 100 --teacher " + teacher, "--algo tpg"},
           {"--teacher " + teacher + " --env " + corridor_env, "the teacher reads 72 values"},
       }) {
    const CliResult r = run(bad.args + " -o " + shell_word((scratch / "bad.json").string()));
    EXPECT_EQ(r.code, 2) << bad.args << "\n" << r.err;
    EXPECT_NE(r.err.find(bad.message), std::string::npos) << bad.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(scratch / "bad.json")) << bad.args;
  }
}

}  // namespace
}  // namespace tpgx::ppo
