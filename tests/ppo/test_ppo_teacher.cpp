// A PPO model as the teacher of TPG training (core/ppo/teacher.hpp): the training score is the
// environment's minus the weighted mean disagreement with the teacher over the episode,
// validation keeps the environment's own score, the run records its teacher and a checkpoint of
// another teacher is refused; `train --teacher` end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/env/env_config.hpp"
#include "core/forest/config.hpp"
#include "core/forest/env.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/teacher.hpp"
#include "core/ppo/teacher_states.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/tpg/evolution/trainer.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/sha256.hpp"
#include "tests/common/cli.hpp"
#include "tests/common/study_params.hpp"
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

TEST(TeacherStates, CollectedFromTheTeachersFlightsWithTheirDisagreements) {
  const forest::ForestConfig forest = testing::static50();
  const PpoModel model(PpoConfig{}, forest, 5);
  TeacherStatesSetup setup;
  setup.count = 700;
  setup.seed = 3;
  const TeacherStates a = collect_teacher_states(forest, model, setup, "m.json");
  ASSERT_EQ(a.count(), 700u);
  ASSERT_EQ(a.observation_size, 72);
  ASSERT_EQ(a.disagreements.size(), 700u * 40u);
  // Same setup, same states; another seed, other flights.
  const TeacherStates again = collect_teacher_states(forest, model, setup, "m.json");
  EXPECT_EQ(a.observations, again.observations);
  EXPECT_EQ(a.disagreements, again.disagreements);
  setup.seed = 4;
  EXPECT_NE(collect_teacher_states(forest, model, setup, "m.json").observations, a.observations);
  // Each row is the teacher's disagreement at that observation: 0 for its own choice.
  Mlp<float> net = model.policy;
  for (std::size_t row : {0u, 350u, 699u}) {
    const double* obs = a.observations.data() + row * 72;
    const double* d = a.disagreements.data() + row * 40;
    EXPECT_EQ(*std::min_element(d, d + 40), 0.0);
    for (int action : {0, 8, 31})
      EXPECT_NEAR(d[action], disagreement_at(net, model.observation_scale(), obs, action), 1e-6);
  }
  setup.count = 0;
  EXPECT_THROW(collect_teacher_states(forest, model, setup, "m.json"), ConfigError);
  setup.count = 10;
  setup.epsilon = 1.5;
  EXPECT_THROW(collect_teacher_states(forest, model, setup, "m.json"), ConfigError);
}

TEST(TeacherStates, ScoreIsOneHundredTimesOneMinusTheMeanDisagreementOfTheSampledStates) {
  auto states = std::make_shared<TeacherStates>();
  states->observation_size = 72;
  states->nb_actions = 40;
  for (int row = 0; row < 3; ++row) {
    states->observations.insert(states->observations.end(), 72, 0.1 * (row + 1));
    for (int action = 0; action < 40; ++action)
      states->disagreements.push_back(action == row ? 0.0 : 0.01 * (row + 1) * (action + 1));
  }
  TeacherStatesSetup setup;
  setup.states_per_episode = 25;
  auto env = teacher_states_factory(states, testing::static50(), setup)();
  EXPECT_EQ(env->action_label(8), "fwd 0.9 m/s");
  for (const std::uint64_t seed : {1ULL, 2ULL}) {
    env->reset(seed);
    double sum = 0;
    std::set<int> seen;
    for (int k = 0; k < 25; ++k) {
      const int row = static_cast<int>(std::lround(env->observation()[5] * 10)) - 1;
      ASSERT_GE(row, 0);
      ASSERT_LT(row, 3);
      seen.insert(row);
      sum += states->disagreements[static_cast<std::size_t>(row) * 40 + 7];
      EXPECT_EQ(env->step(7), k == 24);
    }
    EXPECT_EQ(seen.size(), 3u);  // 25 draws of 3 states
    EXPECT_NEAR(env->score(), 100 * (1 - sum / 25), 1e-9);
  }
}

tpg::TrainParams tiny_params() {
  tpg::TrainParams p = tpgx::testing::small_study_params(30, 2, 250, 100);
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
  s.teacher_description = teacher_description(file);
  s.teacher_description["weight"] = weight;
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

  const CliResult states =
      run(static50 + "--teacher " + teacher + " --teacher-states 600 --teacher-epsilon 0.2 -o " +
          shell_word((scratch / "s.json").string()));
  ASSERT_EQ(states.code, 0) << states.err;
  EXPECT_NE(states.err.find("teacher: 600 states from its flights (epsilon 0.2)"),
            std::string::npos)
      << states.err;
  const nlohmann::json by_states = tpg::load_agent(scratch / "s.json").provenance["teacher"];
  EXPECT_EQ(by_states["states"], 600);
  EXPECT_EQ(by_states["epsilon"], 0.2);
  EXPECT_EQ(by_states["states_per_episode"], 200);
  EXPECT_FALSE(by_states.contains("weight"));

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
           {static50 + "--teacher-states 100", "--teacher-states: needs --teacher MODEL"},
           {static50 + "--teacher " + teacher + " --teacher-epsilon 0.1",
            "--teacher-epsilon: needs --teacher-states N"},
           {static50 + "--teacher " + teacher + " --teacher-states 100 --teacher-weight 3",
            "--teacher-weight: weighs the teacher in flights"},
           {static50 + "--teacher " + teacher + " --teacher-states 100 --teacher-epsilon 2",
            "--teacher-epsilon: expected a number in [0, 1]"},
           {static50 + "--teacher " + teacher + " --teacher-states 0", "--teacher-states"},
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
