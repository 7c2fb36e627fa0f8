#include "cli/ppo_commands.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/output_path.hpp"
#include "core/env/env_config.hpp"
#include "core/ppo/config.hpp"
#include "core/ppo/model.hpp"
#include "core/ppo/trainer.hpp"
#include "core/train/learning_curve.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::cli {
namespace {

std::atomic<bool> g_ppo_stop{false};
// As train's: the first signal stops after the current update, a second one at once.
extern "C" void on_ppo_interrupt(int sig) {
  if (g_ppo_stop.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

std::string clock_text(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

int run_ppo_training(const PpoTrainRequest& q) {
  if (q.steps == 0) throw ConfigError("--steps: required for --algo ppo (total environment steps)");
  if (q.output.empty()) throw ConfigError("-o: required");
  refuse_output_over_input(q.output, {q.env, q.config, q.curve});
  // Any environment of the seam: a drone forest or the corridor (docs/architecture.md).
  const env::EnvConfig env = env::load_env_config(q.env);
  const ppo::PpoConfig config =
      q.config.empty() ? ppo::PpoConfig{} : ppo::load_ppo_config(q.config);
  ppo::PpoTrainer trainer({config, env, q.seed, q.threads});

  std::filesystem::path checkpoint;
  if (!q.checkpoint_dir.empty()) {
    std::filesystem::create_directories(q.checkpoint_dir);
    checkpoint = std::filesystem::path(q.checkpoint_dir) / "checkpoint.cbor";
    if (q.resume && std::filesystem::exists(checkpoint)) {
      trainer.load_checkpoint(checkpoint);
      std::cerr << "resumed from " << checkpoint.string() << " after " << trainer.steps()
                << " steps\n";
    }
  } else if (q.resume) {
    throw ConfigError("--resume: needs --checkpoint DIR");
  }

  const std::string eval_seeds = "0.." + std::to_string(config.eval_episodes - 1);
  train::LearningCurve curve;
  if (!q.curve.empty()) {
    if (config.eval_every <= 0)
      throw ConfigError("--curve: the PPO config's eval_every is 0, so there is nothing to draw");
    curve = train::resume_learning_curve(q.curve, "ppo", eval_seeds, trainer.updates());
  }
  const double wall_before = curve.points.empty() ? 0 : curve.points.back().wall_seconds;

  g_ppo_stop = false;
  std::signal(SIGINT, on_ppo_interrupt);
  std::signal(SIGTERM, on_ppo_interrupt);
  const bool tty = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t first = trainer.steps();
  const auto per_update = static_cast<std::uint64_t>(config.rollout_size());
  const std::uint64_t total_updates = (q.steps + per_update - 1) / per_update;
  double accuracy = -1, distance = 0;
  while (static_cast<std::uint64_t>(trainer.updates()) < total_updates && !g_ppo_stop) {
    const ppo::UpdateReport r = trainer.run_update();
    if (!checkpoint.empty()) trainer.save_checkpoint(checkpoint);
    const bool last = static_cast<std::uint64_t>(r.update) == total_updates;
    if (config.eval_every > 0 && (r.update % config.eval_every == 0 || last)) {
      const train::EvalSummary s =
          train::evaluate(env, 0, static_cast<std::uint64_t>(config.eval_episodes - 1),
                          ppo::greedy_policy(trainer.model()), trainer.threads());
      accuracy = s.accuracy;
      distance = s.mean_final_y;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!q.curve.empty() && config.eval_every > 0 && (r.update % config.eval_every == 0 || last)) {
      curve.points.push_back({r.update, r.steps, wall_before + elapsed, accuracy, distance});
      train::write_learning_curve(q.curve, curve);
    }
    const double rate = r.rollout_seconds + r.train_seconds > 0
                            ? per_update / (r.rollout_seconds + r.train_seconds)
                            : 0;
    const double left = elapsed / static_cast<double>(r.steps - first) *
                        static_cast<double>(total_updates * per_update - r.steps);
    char line[320];
    char eval[64] = "";
    if (accuracy >= 0)
      std::snprintf(eval, sizeof eval, "  eval %.0f%% %.1f m", 100 * accuracy, distance);
    std::snprintf(line, sizeof line,
                  "update %ld/%llu  steps %llu  episodes %ld  return %.2f  goals %.0f%%%s  %.0f "
                  "steps/s  elapsed %s  left %s",
                  r.update, static_cast<unsigned long long>(total_updates),
                  static_cast<unsigned long long>(r.steps), r.episodes, r.mean_return,
                  100 * r.goal_rate, eval, rate, clock_text(elapsed).c_str(),
                  clock_text(left).c_str());
    if (tty)
      std::cerr << "\r\033[K" << line << std::flush;
    else
      std::cerr << line << "\n";
    if (q.json) {
      nlohmann::json j = {{"update", r.update},
                          {"steps", r.steps},
                          {"episodes", r.episodes},
                          {"mean_return", r.mean_return},
                          {"mean_length", r.mean_length},
                          {"goal_rate", r.goal_rate},
                          {"collision_rate", r.collision_rate},
                          {"policy_loss", r.policy_loss},
                          {"value_loss", r.value_loss},
                          {"entropy", r.entropy},
                          {"approx_kl", r.approx_kl},
                          {"clip_fraction", r.clip_fraction},
                          {"explained_variance", r.explained_variance},
                          {"rollout_seconds", r.rollout_seconds},
                          {"train_seconds", r.train_seconds},
                          {"steps_per_second", rate},
                          {"threads", trainer.threads()},
                          {"elapsed", elapsed}};
      if (accuracy >= 0) {
        j["eval_accuracy"] = accuracy;
        j["eval_distance"] = distance;
      }
      std::cout << j.dump() << std::endl;
    }
  }
  if (tty) std::cerr << "\n";
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (g_ppo_stop) {
    std::cerr << "interrupted after " << trainer.steps() << " steps"
              << (checkpoint.empty()
                      ? " (no --checkpoint: nothing saved)\n"
                      : "; resume with --checkpoint " + q.checkpoint_dir + " --resume\n");
    return 130;
  }
  ppo::save_model(trainer.model(), q.output);
  std::cerr << "wrote " << q.output << " after " << trainer.steps() << " steps\n";
  return 0;
}

bool is_ppo_model_file(const std::string& path) { return ppo::is_model_file(path); }

train::PolicyFactory ppo_policy_from_file(const std::string& path, const env::EnvConfig& env) {
  const ppo::PpoModel model = ppo::load_model(path);
  // The policy reads observation_size() values of each observation: a model of another
  // environment would read past them.
  if (model.policy.inputs() != env.observation_size() || model.policy.outputs() != env.nb_actions())
    throw ConfigError(path + ": the PPO model reads " + std::to_string(model.policy.inputs()) +
                      " beams and chooses among " + std::to_string(model.policy.outputs()) +
                      " actions, but the environment (a " + env::kind_name(env.kind()) + ") has " +
                      std::to_string(env.observation_size()) + " beams and " +
                      std::to_string(env.nb_actions()) + " actions");
  return ppo::greedy_policy(model);
}

}  // namespace tpgx::cli
