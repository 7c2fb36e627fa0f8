#include "core/ppo/teacher_states.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/env/episode.hpp"
#include "core/ppo/teacher.hpp"
#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"

namespace tpgx::ppo {
namespace {

constexpr std::uint64_t kFlightStream = 0x7465616368737461ULL;  // "teachsta"
constexpr std::uint64_t kActionStream = 0x7465616368616374ULL;  // "teachact"

// Scores a root on sampled states: no simulator, one decision per state.
class TeacherStatesEnvironment final : public tpg::LearningEnvironment {
 public:
  TeacherStatesEnvironment(std::shared_ptr<const TeacherStates> states, const env::EnvConfig& env,
                           int states_per_episode)
      : states_(std::move(states)), env_(env), length_(states_per_episode) {}
  int nb_actions() const override { return states_->nb_actions; }
  int observation_size() const override { return states_->observation_size; }
  std::string action_label(int action) const override { return env_.action_label(action); }
  void reset(std::uint64_t seed) override {
    rng_.reseed(seed);
    sum_ = 0;
    taken_ = 0;
    pick();
  }
  const double* observation() const override {
    return states_->observations.data() +
           current_ * static_cast<std::size_t>(states_->observation_size);
  }
  bool step(int action) override {
    sum_ += states_->disagreements[current_ * static_cast<std::size_t>(states_->nb_actions) +
                                   static_cast<std::size_t>(action)];
    if (++taken_ >= length_) return true;
    pick();
    return false;
  }
  double score() const override { return taken_ > 0 ? 100.0 * (1.0 - sum_ / taken_) : 0.0; }

 private:
  void pick() { current_ = static_cast<std::size_t>(rng_.below(states_->count())); }
  std::shared_ptr<const TeacherStates> states_;
  env::EnvConfig env_;
  int length_;
  Rng rng_;
  std::size_t current_ = 0;
  double sum_ = 0;
  int taken_ = 0;
};

}  // namespace

TeacherStates collect_teacher_states(const env::EnvConfig& env, const PpoModel& teacher,
                                     const TeacherStatesSetup& setup, const std::string& origin) {
  check_teacher_fits(env, teacher, origin);
  if (setup.count < 1)
    throw ConfigError(origin + ": the number of states must be at least 1 (got " +
                      std::to_string(setup.count) + ")");
  if (!(setup.epsilon >= 0 && setup.epsilon <= 1))
    throw ConfigError(origin + ": epsilon must lie in [0, 1] (got " +
                      std::to_string(setup.epsilon) + ")");
  if (setup.states_per_episode < 1)
    throw ConfigError(origin + ": states per episode must be at least 1 (got " +
                      std::to_string(setup.states_per_episode) + ")");
  TeacherStates out;
  out.observation_size = env.observation_size();
  out.nb_actions = env.nb_actions();
  const auto n = static_cast<std::size_t>(setup.count);
  out.observations.reserve(n * static_cast<std::size_t>(out.observation_size));
  out.disagreements.resize(n * static_cast<std::size_t>(out.nb_actions));
  TeacherNetwork net(teacher);
  Rng actions(hash_seq({kActionStream, setup.seed}));
  env::with_episode(env, [&](auto& episode) {
    for (std::uint64_t flight = 0; out.count() < n; ++flight) {
      episode.reset(hash_seq({kFlightStream, setup.seed, flight}) | (1ULL << 63));
      while (!episode.done() && out.count() < n) {
        const double* obs = episode.observation();
        const std::size_t row = out.count();
        out.observations.insert(out.observations.end(), obs, obs + out.observation_size);
        double* d = out.disagreements.data() + row * static_cast<std::size_t>(out.nb_actions);
        net.disagreements(obs, d);
        // The teacher's choice is the action it does not disagree with (the first, on a tie).
        const int greedy = static_cast<int>(std::min_element(d, d + out.nb_actions) - d);
        const int action =
            actions.chance(setup.epsilon)
                ? static_cast<int>(actions.below(static_cast<std::uint64_t>(out.nb_actions)))
                : greedy;
        episode.step(action);
      }
    }
  });
  return out;
}

tpg::EnvironmentFactory teacher_states_factory(std::shared_ptr<const TeacherStates> states,
                                               const env::EnvConfig& env,
                                               const TeacherStatesSetup& setup) {
  const int length = setup.states_per_episode;
  return [states = std::move(states), env, length] {
    return std::make_unique<TeacherStatesEnvironment>(states, env, length);
  };
}

}  // namespace tpgx::ppo
