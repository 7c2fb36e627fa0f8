#pragma once
// A training run's learning curve: the evaluation accuracy and distance of the current policy
// against environment steps, one point per evaluation, for PPO (per update) and TPG (per
// generation) alike, so both can be drawn on the same axes. The file is a versioned CSV
// (docs/learning-curve-format.md); it is rewritten atomically after every point, and a resumed run keeps
// the points up to its checkpoint.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tpgx::train {

struct CurvePoint {
  long iteration = 0;           // PPO: updates done; TPG: generations done
  std::uint64_t env_steps = 0;  // environment steps of training so far
  double wall_seconds = 0;      // training wall time so far (sessions added up on resume)
  double accuracy = 0;          // share of evaluation episodes that reached the goal
  double distance = 0;          // mean final y of the evaluation episodes, metres
};

struct LearningCurve {
  std::string algo;        // "ppo" or "tpg"
  std::string eval_seeds;  // the evaluation forests, "A..B"
  std::vector<CurvePoint> points;
};

// Atomic write. Doubles are printed to read back exactly.
void write_learning_curve(const std::filesystem::path& path, const LearningCurve& curve);
// Throws tpgx::ConfigError naming the file and line.
LearningCurve read_learning_curve(const std::filesystem::path& path);

// The curve to continue when a run resumes after `iteration`: the file's points up to it (an
// absent file gives an empty curve). Throws ConfigError when the file belongs to another algo or
// evaluation seed range.
LearningCurve resume_learning_curve(const std::filesystem::path& path, const std::string& algo,
                                    const std::string& eval_seeds, long iteration);

}  // namespace tpgx::train
