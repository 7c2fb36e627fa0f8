#pragma once
// Distillation by states (`train --teacher-states N`), the supervised form of the teacher: a fixed
// set of N observations, gathered once from the teacher's own flights with some random actions
// mixed in (so that the set also holds the states an imperfect student gets into, as DAgger's
// aggregated data does), each stored with the teacher's disagreement with every action,
// 1 - p(a) / max p. A TPG root is then scored on samples of these states, not on flights:
//
//   score = 100 * (1 - mean over the sampled states of the disagreement of the root's action)
//
// 100 is the teacher's own choice everywhere. Every root of a generation sees the same samples
// (the trainer's forest seed picks them), so the ranking has no episode noise at all; which root
// flies best is still decided on the real environment, by validation (docs/training.md).
#include <cstdint>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/env/env_config.hpp"
#include "core/ppo/model.hpp"
#include "core/tpg/evolution/learning_environment.hpp"

namespace tpgx::ppo {

struct TeacherStates {
  int observation_size = 0, nb_actions = 0;
  std::vector<double> observations;   // count() rows of observation_size values
  std::vector<double> disagreements;  // count() rows of nb_actions values in [0, 1)
  std::size_t count() const {
    return observation_size > 0 ? observations.size() / static_cast<std::size_t>(observation_size)
                                : 0;
  }
};

struct TeacherStatesSetup {
  int count = 50000;       // states gathered
  double epsilon = 0.3;    // probability of a uniformly random action at each step of the flights
  std::uint64_t seed = 0;  // the run seed: flights on forests of their own hash stream
  int states_per_episode = 200;  // samples in one scored "episode"
};

// Flies the teacher (greedy, with `epsilon` random actions) on forests
// hash(seed, flight) | 2^63 until `count` observations are recorded, each with its disagreement
// row. Deterministic. The model must fit `env` as for teacher_environment_factory; throws
// tpgx::ConfigError naming `origin` otherwise, or for a count < 1 or an epsilon outside [0, 1].
TeacherStates collect_teacher_states(const env::EnvConfig& env, const PpoModel& teacher,
                                     const TeacherStatesSetup& setup, const std::string& origin);

// Learning environments that score a root on setup.states_per_episode states drawn (uniformly,
// with replacement) by the episode's seed; their labels are `env`'s.
tpg::EnvironmentFactory teacher_states_factory(std::shared_ptr<const TeacherStates> states,
                                               const env::EnvConfig& env,
                                               const TeacherStatesSetup& setup);

}  // namespace tpgx::ppo
