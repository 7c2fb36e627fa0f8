#pragma once
// What the trainer needs from a task: episodes from a seed, observations, actions, a score.
// core/train adapts the drone forest to it; tests use small synthetic tasks. One virtual call per
// environment step, never per instruction.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace tpgx::tpg {

class LearningEnvironment {
 public:
  virtual ~LearningEnvironment() = default;
  virtual int nb_actions() const = 0;
  virtual int observation_size() const = 0;
  virtual std::string action_label(int action) const = 0;
  // Starts an episode; the episode is a pure function of the seed and the actions.
  virtual void reset(std::uint64_t seed) = 0;
  virtual const double* observation() const = 0;
  // Applies an action; returns true when the episode has ended.
  virtual bool step(int action) = 0;
  // The episode's score so far (the value at the end is the evaluation result).
  virtual double score() const = 0;
};

// Each worker thread makes its own environment.
using EnvironmentFactory = std::function<std::unique_ptr<LearningEnvironment>()>;

}  // namespace tpgx::tpg
