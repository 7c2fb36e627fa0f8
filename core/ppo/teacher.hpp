#pragma once
// A trained PPO model as the teacher of a TPG training run (policy distillation, on the student's
// own states as in DAgger): every training episode runs on the real environment with the TPG
// root acting, and at each step the teacher's policy network says how likely it finds the action
// the root took. An episode's score is then
//
//   tpg_score + weight * (sum over the episode's steps of p_teacher(action | observation))
//
// A sum, not a mean: a mean pays an early crash that agreed as well as a long flight that agreed,
// and the search then learns to agree and crash. With the sum, agreement counts for as long as
// the root flies, and a root that reaches the goal with the teacher's decisions earns about
// weight * (steps to the goal) on top of the goal reward. The teacher only shapes the search:
// validation and every evaluation use the environment's own score (docs/training.md, "Teacher").
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/env/env_config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/evolution/learning_environment.hpp"

namespace tpgx::ppo {

struct TeacherSetup {
  double weight = 0.25;  // points per step of full agreement (the goal reward is 100)
};

// Learning environments of `env`'s kind whose score adds the teacher's agreement. The model must
// read env.observation_size() values and choose among env.nb_actions() actions; throws
// tpgx::ConfigError naming `origin` otherwise, or for a weight that is not finite and > 0.
tpg::EnvironmentFactory teacher_environment_factory(const env::EnvConfig& env,
                                                    const PpoModel& teacher,
                                                    const TeacherSetup& setup,
                                                    const std::string& origin);

// What a run records of its teacher (checkpoints, the agent's provenance): the model file's
// name as given, the SHA-256 of its bytes and the weight.
nlohmann::json teacher_description(const std::filesystem::path& model_file,
                                   const TeacherSetup& setup);

}  // namespace tpgx::ppo
