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

TeacherNetwork::TeacherNetwork(const PpoModel& teacher)
    : policy_(teacher.policy),
      input_(static_cast<std::size_t>(teacher.policy.inputs())),
      scale_(teacher.observation_scale()) {}

const float* TeacherNetwork::logits(const double* observation) {
  network_input(observation, policy_.inputs(), scale_, input_.data());
  return policy_.forward(input_.data(), 1);
}

double TeacherNetwork::disagreement(const double* observation, int action) {
  const float* z = logits(observation);
  const float top = *std::max_element(z, z + policy_.outputs());
  return 1.0 - std::exp(static_cast<double>(z[action]) - static_cast<double>(top));
}

void TeacherNetwork::disagreements(const double* observation, double* out) {
  const float* z = logits(observation);
  const float top = *std::max_element(z, z + policy_.outputs());
  for (int a = 0; a < policy_.outputs(); ++a)
    out[a] = 1.0 - std::exp(static_cast<double>(z[a]) - static_cast<double>(top));
}

void check_teacher_fits(const env::EnvConfig& env, const PpoModel& teacher,
                        const std::string& origin) {
  const int inputs = teacher.policy.inputs();
  // The current scan comes first whatever else the observation holds (previous scan, sector
  // minima): a one-scan teacher reads it.
  const bool reads_current_scan = inputs == env.observation_size() || inputs == env.scan_size();
  if (!reads_current_scan || teacher.policy.outputs() != env.nb_actions())
    throw ConfigError(origin + ": the teacher reads " + std::to_string(inputs) +
                      " values and chooses among " + std::to_string(teacher.policy.outputs()) +
                      " actions; the environment has " + env.observation_description() + " and " +
                      std::to_string(env.nb_actions()) + " actions");
}

namespace {

// One worker's episode and its own copy of the teacher. E is a final episode type, so the
// simulator calls are direct.
template <class E>
class TeacherLearningEnvironment final : public tpg::LearningEnvironment {
 public:
  template <class Config>
  TeacherLearningEnvironment(const Config& config, const PpoModel& teacher, double weight)
      : episode_(config), teacher_(teacher), weight_(weight) {}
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
    disagreement_ += teacher_.disagreement(episode_.observation(), action);
    ++steps_;
    return episode_.step(action) != Outcome::Running;
  }
  double score() const override {
    return episode_.tpg_score() - weight_ * (steps_ > 0 ? disagreement_ / steps_ : 0.0);
  }

 private:
  E episode_;
  TeacherNetwork teacher_;
  double weight_;
  double disagreement_ = 0;  // sum of the per-step disagreements of this episode
  int steps_ = 0;
};

}  // namespace

tpg::EnvironmentFactory teacher_environment_factory(const env::EnvConfig& env,
                                                    const PpoModel& teacher,
                                                    const TeacherSetup& setup,
                                                    const std::string& origin) {
  check_teacher_fits(env, teacher, origin);
  if (!std::isfinite(setup.weight) || setup.weight <= 0)
    throw ConfigError(origin + ": the teacher's weight must be finite and > 0 (got " +
                      std::to_string(setup.weight) + ")");
  auto model = std::make_shared<const PpoModel>(teacher);
  const double weight = setup.weight;
  if (const forest::ForestConfig* forest = env.forest())
    return [forest = *forest, model, weight] {
      return std::make_unique<TeacherLearningEnvironment<env::ForestEpisode>>(forest, *model,
                                                                              weight);
    };
  return [corridor = *env.corridor(), model, weight] {
    return std::make_unique<TeacherLearningEnvironment<env::CorridorEpisode>>(corridor, *model,
                                                                              weight);
  };
}

nlohmann::json teacher_description(const std::filesystem::path& model_file) {
  return {{"model", model_file.string()}, {"sha256", sha256_hex(read_file(model_file))}};
}

}  // namespace tpgx::ppo
