#include "core/ppo/teacher.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/env/episode.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/sha256.hpp"

namespace tpgx::ppo {
namespace {

// One worker's episode, with its own copy of the teacher's policy network (forward passes write
// the network's workspace). E is a final episode type, so the simulator calls are direct.
template <class E>
class TeacherLearningEnvironment final : public tpg::LearningEnvironment {
 public:
  template <class Config>
  TeacherLearningEnvironment(const Config& config, const Mlp<float>& policy, double scale,
                             double weight)
      : episode_(config),
        policy_(policy),
        input_(static_cast<std::size_t>(policy.inputs())),
        scale_(scale),
        weight_(weight) {}
  int nb_actions() const override { return episode_.config().nb_actions(); }
  int observation_size() const override { return episode_.config().observation_size(); }
  std::string action_label(int action) const override {
    return episode_.config().action_label(action);
  }
  void reset(std::uint64_t seed) override {
    episode_.reset(seed);
    disagreement_ = 0;
    steps_ = 0;
  }
  const double* observation() const override { return episode_.observation(); }
  bool step(int action) override {
    disagreement_ += disagreement(action);
    ++steps_;
    return episode_.step(action) != Outcome::Running;
  }
  double score() const override {
    return episode_.tpg_score() - weight_ * (steps_ > 0 ? disagreement_ / steps_ : 0.0);
  }

 private:
  // 1 - p(action) / max_a p(a) at the current observation: the softmax's normaliser cancels,
  // leaving 1 - exp(z[action] - max z) over the policy's logits.
  double disagreement(int action) {
    network_input(episode_.observation(), policy_.inputs(), scale_, input_.data());
    const float* z = policy_.forward(input_.data(), 1);
    const int n = policy_.outputs();
    float top = z[0];
    for (int a = 1; a < n; ++a) top = std::max(top, z[a]);
    return 1.0 - std::exp(static_cast<double>(z[action]) - static_cast<double>(top));
  }

  E episode_;
  Mlp<float> policy_;
  AlignedVector<float> input_;
  double scale_, weight_;
  double disagreement_ = 0;  // sum of the per-step disagreements of this episode
  int steps_ = 0;
};

}  // namespace

tpg::EnvironmentFactory teacher_environment_factory(const env::EnvConfig& env,
                                                    const PpoModel& teacher,
                                                    const TeacherSetup& setup,
                                                    const std::string& origin) {
  // A teacher of one scan may teach an agent that also sees the previous scan: it reads the
  // current scan, the first scan_size() values of the observation.
  const int inputs = teacher.policy.inputs();
  const bool reads_current_scan =
      inputs == env.observation_size() || (env.previous_scan() && inputs == env.scan_size());
  if (!reads_current_scan || teacher.policy.outputs() != env.nb_actions())
    throw ConfigError(origin + ": the teacher reads " + std::to_string(inputs) +
                      " values and chooses among " + std::to_string(teacher.policy.outputs()) +
                      " actions; the environment has " + env.observation_description() + " and " +
                      std::to_string(env.nb_actions()) + " actions");
  if (!std::isfinite(setup.weight) || setup.weight <= 0)
    throw ConfigError(origin + ": the teacher's weight must be finite and > 0 (got " +
                      std::to_string(setup.weight) + ")");
  auto policy = std::make_shared<const Mlp<float>>(teacher.policy);
  const double scale = teacher.observation_scale();
  const double weight = setup.weight;
  if (const forest::ForestConfig* forest = env.forest())
    return [forest = *forest, policy, scale, weight] {
      return std::make_unique<TeacherLearningEnvironment<env::ForestEpisode>>(forest, *policy,
                                                                              scale, weight);
    };
  return [corridor = *env.corridor(), policy, scale, weight] {
    return std::make_unique<TeacherLearningEnvironment<env::CorridorEpisode>>(corridor, *policy,
                                                                              scale, weight);
  };
}

nlohmann::json teacher_description(const std::filesystem::path& model_file,
                                   const TeacherSetup& setup) {
  return {{"model", model_file.string()},
          {"sha256", sha256_hex(read_file(model_file))},
          {"weight", setup.weight}};
}

}  // namespace tpgx::ppo
