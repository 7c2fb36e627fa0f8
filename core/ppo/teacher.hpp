#pragma once
// A trained PPO model as the teacher of a TPG training run (policy distillation, on the student's
// own states as in DAgger): every training episode runs on the real environment with the TPG
// root acting, and at each step the teacher's policy network says how far the action the root
// took is from the one it prefers. An episode's score is then
//
//   tpg_score - weight * mean over the episode's steps of (1 - p(action) / max_a p(a))
//
// with p the teacher's softmax at the observation of that step.
//
// The per-step term is 0 for the teacher's own choice, near 0 for an action it finds almost as
// good (fwd 0.9 against fwd 1.0 in the open) and near 1 for one it rules out (a slow slide
// towards a tree it would dodge fast), so the penalty gathers on the few steps that decide an
// episode. A mean of a penalty, because the bonus forms tried first rewarded the wrong thing on
// the dynamic forest (docs/training.md, "A teacher"): a mean of a bonus pays an agreeing crash as
// well as an agreeing flight, and a sum pays flying the open stretches the teacher's way far
// more than the dodges. The teacher only shapes the search: validation and every evaluation use the
// environment's own score.
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/env/env_config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/evolution/learning_environment.hpp"

namespace tpgx::ppo {

// One thread's copy of the teacher's policy network (a forward pass writes its workspace).
class TeacherNetwork {
 public:
  explicit TeacherNetwork(const PpoModel& teacher);
  // 1 - p(action) / max_a p(a) at `observation` (the softmax's normaliser cancels: this is
  // 1 - exp(z[action] - max z) over the logits); 0 for the teacher's own choice.
  double disagreement(const double* observation, int action);
  // The same for every action, into out[0, nb_actions).
  void disagreements(const double* observation, double* out);

 private:
  const float* logits(const double* observation);
  Mlp<float> policy_;
  AlignedVector<float> input_;
  double scale_;
};

// Throws tpgx::ConfigError naming `origin` unless the teacher reads env.observation_size()
// values, or env.scan_size() when the environment adds the previous scan or sector minima (the
// teacher then reads the current scan, the observation's first values), and chooses among
// env.nb_actions() actions.
void check_teacher_fits(const env::EnvConfig& env, const PpoModel& teacher,
                        const std::string& origin);

struct TeacherSetup {
  double weight = 50;  // points for disagreeing on every step (the goal reward is 100)
};

// Learning environments of `env`'s kind whose score subtracts the teacher's disagreement. The model
// must read env.observation_size() values, or env.scan_size() when the environment adds the
// previous scan or sector minima (the teacher then sees the current scan), and choose among
// env.nb_actions() actions; throws tpgx::ConfigError naming `origin` otherwise, or for a weight
// that is not finite and > 0.
tpg::EnvironmentFactory teacher_environment_factory(const env::EnvConfig& env,
                                                    const PpoModel& teacher,
                                                    const TeacherSetup& setup,
                                                    const std::string& origin);

// What a run records of its teacher (checkpoints, the agent's provenance): the model file's
// name as given and the SHA-256 of its bytes; the command adds how the teacher is used.
nlohmann::json teacher_description(const std::filesystem::path& model_file);

}  // namespace tpgx::ppo
