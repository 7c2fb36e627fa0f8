// Learning curves: the file round-trips and refuses damage, a resumed run keeps its points up to
// the checkpoint, `train --curve` writes one point per generation (TPG) or evaluation (PPO), and
// `plot curves` draws them.
#include <gtest/gtest.h>

#include "core/train/learning_curve.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "tests/common/cli.hpp"

namespace tpgx::train {
namespace {

using tpgx::testing::run_cli;
using tpgx::testing::ScratchDir;
using tpgx::testing::shell_word;

LearningCurve sample_curve() {
  return {"ppo", "0..99", {{10, 327680, 12.5, 0.65, 17.6}, {20, 655360, 25.0, 0.89, 21.3}}};
}

TEST(LearningCurve, RoundTripsExactly) {
  ScratchDir dir("curve_roundtrip");
  const LearningCurve c = sample_curve();
  write_learning_curve(dir / "c.csv", c);
  const LearningCurve back = read_learning_curve(dir / "c.csv");
  EXPECT_EQ(back.algo, "ppo");
  EXPECT_EQ(back.eval_seeds, "0..99");
  ASSERT_EQ(back.points.size(), 2u);
  EXPECT_EQ(back.points[1].iteration, 20);
  EXPECT_EQ(back.points[1].env_steps, 655360u);
  EXPECT_EQ(back.points[1].accuracy, 0.89);
  EXPECT_EQ(back.points[0].distance, 17.6);
}

TEST(LearningCurve, DamagedFilesNameTheLine) {
  ScratchDir dir("curve_damaged");
  const auto expect_error = [&](const std::string& text, const std::string& needle) {
    write_file_atomic(dir / "bad.csv", text);
    try {
      read_learning_curve(dir / "bad.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string head =
      "# tpg-explain-learning-curve version 1 algo tpg eval_seeds 0..99\n"
      "iteration,env_steps,wall_seconds,eval_accuracy,eval_distance\n";
  expect_error("", "line 1");
  expect_error("# something else\n", "line 1");
  expect_error("# tpg-explain-learning-curve version 2 algo tpg eval_seeds 0..99\n", "version 2");
  expect_error("# tpg-explain-learning-curve version 1 algo tpg eval_seeds 0..99\nx,y\n", "line 2");
  expect_error(head + "1,100,1,0.5,3\n1,200,2,0.5,3\n", "line 4: iterations must increase");
  expect_error(head + "1,100,1,0.5\n", "line 3");
  expect_error(head + "1,100,1,0.5,3,9\n", "line 3");
}

TEST(LearningCurve, ResumeKeepsThePointsUpToTheCheckpoint) {
  ScratchDir dir("curve_resume");
  EXPECT_TRUE(resume_learning_curve(dir / "absent.csv", "ppo", "0..99", 5).points.empty());
  write_learning_curve(dir / "c.csv", sample_curve());
  EXPECT_EQ(resume_learning_curve(dir / "c.csv", "ppo", "0..99", 15).points.size(), 1u);
  EXPECT_EQ(resume_learning_curve(dir / "c.csv", "ppo", "0..99", 20).points.size(), 2u);
  EXPECT_THROW(resume_learning_curve(dir / "c.csv", "tpg", "0..99", 20), ConfigError);
  EXPECT_THROW(resume_learning_curve(dir / "c.csv", "ppo", "0..9", 20), ConfigError);
}

// TPG: one point per generation, environment steps strictly increasing and carried over a resume;
// the same agent as a run without a curve; plot draws PPO and TPG together.
TEST(LearningCurveCli, TrainWritesOnePointPerGenerationAndResumes) {
  ScratchDir dir("curve_cli");
  const std::string src = TPGX_SOURCE_DIR;
  const std::string base = "train --env " + shell_word(src + "/examples/envs/static50.json") +
                           " --params " + shell_word(src + "/examples/params/study_best.json") +
                           " --seed 2 --threads 2 ";
  const std::string curve = shell_word((dir / "curve.csv").string());
  const std::string ck = shell_word((dir / "ck").string());
  ASSERT_EQ(run_cli(dir.path(), base + "--generations 2 --checkpoint " + ck + " --curve " + curve +
                                    " -o " + shell_word((dir / "a.json").string()))
                .code,
            0);
  ASSERT_EQ(read_learning_curve(dir / "curve.csv").points.size(), 2u);
  ASSERT_EQ(run_cli(dir.path(), base + "--generations 4 --checkpoint " + ck + " --resume --curve " +
                                    curve + " -o " + shell_word((dir / "a.json").string()))
                .code,
            0);
  const LearningCurve c = read_learning_curve(dir / "curve.csv");
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.algo, "tpg");
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    EXPECT_EQ(c.points[i].iteration, static_cast<long>(i + 1));
    if (i > 0) {
      EXPECT_GT(c.points[i].env_steps, c.points[i - 1].env_steps);
    }
    EXPECT_GE(c.points[i].accuracy, 0.0);
    EXPECT_LE(c.points[i].accuracy, 1.0);
  }
  ASSERT_EQ(
      run_cli(dir.path(), base + "--generations 4 -o " + shell_word((dir / "b.json").string()))
          .code,
      0);
  EXPECT_EQ(tpgx::testing::read_text(dir / "a.json"), tpgx::testing::read_text(dir / "b.json"))
      << "a curve must not change the run";

  write_learning_curve(dir / "ppo.csv", sample_curve());
  const auto plot =
      run_cli(dir.path(), "plot curves ppo=" + shell_word((dir / "ppo.csv").string()) + " " +
                              curve + " -o " + shell_word((dir / "c.svg").string()));
  ASSERT_EQ(plot.code, 0) << plot.err;
  const std::string svg = tpgx::testing::read_text(dir / "c.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("ppo (ppo, seeds 0..99)"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos) << "TPG is dashed";
  EXPECT_EQ(run_cli(dir.path(), "plot curves " + shell_word((dir / "missing.csv").string()) +
                                    " -o " + shell_word((dir / "x.svg").string()))
                .code,
            2);
}

}  // namespace
}  // namespace tpgx::train
