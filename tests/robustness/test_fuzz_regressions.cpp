// Every input a fuzzer ever crashed on (fuzz/regressions/<target>/) and every hand-made seed
// (fuzz/corpus/<target>/) goes through the same checks as the fuzz target, in the normal build
// (and so under the sanitizer build of `make test` too). A loader may reject them only with
// tpgx::ConfigError.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "core/util/atomic_file.hpp"
#include "fuzz/fuzz_loaders.hpp"

namespace tpgx {
namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::function<void(const std::string&)>>& targets() {
  static const std::map<std::string, std::function<void(const std::string&)>> all = {
    {"agent_json", fuzz::run_agent_json},
    {"train_params", fuzz::run_train_params},
    {"forest_config", fuzz::run_forest_config},
    {"gegelati_dot", fuzz::run_gegelati_dot},
    {"observation_csv", fuzz::run_observation_csv},
    {"run_table", fuzz::run_run_table},
#if TPGX_FUZZ_HAVE_EXPLAIN
    {"trace_json", fuzz::run_trace_json},
    {"stats_json", fuzz::run_stats_json},
#endif
#if TPGX_FUZZ_HAVE_PPO
    {"ppo_model", fuzz::run_ppo_model},
    {"ppo_config", fuzz::run_ppo_config},
    {"ppo_checkpoint", [](const std::string& bytes) { (void)fuzz::run_ppo_checkpoint(bytes); }},
#endif
    {"tpg_checkpoint", [](const std::string& bytes) { (void)fuzz::run_tpg_checkpoint(bytes); }},
  };
  return all;
}

int replay(const fs::path& root) {
  int count = 0;
  if (!fs::exists(root)) return 0;
  for (const auto& target_dir : fs::directory_iterator(root)) {
    if (!target_dir.is_directory()) continue;
    const std::string target = target_dir.path().filename().string();
    const auto it = targets().find(target);
    if (it == targets().end()) {
      if (target == "trace_json" || target == "stats_json" || target.starts_with("ppo_"))
        continue;  // layer left out of this build
      ADD_FAILURE() << target_dir.path() << ": no fuzz target of that name";
      continue;
    }
    for (const auto& input : fs::recursive_directory_iterator(target_dir.path())) {
      if (!input.is_regular_file() || input.path().filename() == "README.md") continue;
      SCOPED_TRACE(input.path().string());
      EXPECT_NO_THROW(it->second(read_file(input.path())));
      ++count;
    }
  }
  return count;
}

TEST(FuzzRegressions, EveryCrashingInputIsHandled) {
  const int n = replay(fs::path(TPGX_SOURCE_DIR) / "fuzz" / "regressions");
  std::cout << n << " regression inputs replayed\n";
}

TEST(FuzzRegressions, EverySeedIsHandled) {
  const int n = replay(fs::path(TPGX_SOURCE_DIR) / "fuzz" / "corpus");
  EXPECT_GT(n, 0);
}

// A checkpoint of another run is refused at its header: a seed that no longer matches the
// fuzz setup would leave the fuzzer nothing to explore, so every checkpoint seed must load.
// TPGX_WRITE_FUZZ_SEEDS=1 rewrites them from checkpoint_fuzz_setup's runs (after a format
// change).
void expect_checkpoint_seeds(const char* target, const std::function<bool(const std::string&)>& run,
                             const std::function<void(const fs::path&)>& write) {
  const fs::path dir = fs::path(TPGX_SOURCE_DIR) / "fuzz" / "corpus" / target;
  if (std::getenv("TPGX_WRITE_FUZZ_SEEDS")) {
    fs::create_directories(dir);
    write(dir / "seed.cbor");
  }
  int n = 0;
  if (!fs::is_directory(dir)) {
    ADD_FAILURE() << dir << " is missing: nothing was replayed";
    return;
  }
  for (const auto& input : fs::directory_iterator(dir)) {
    SCOPED_TRACE(input.path().string());
    EXPECT_TRUE(run(read_file(input.path()))) << "the seed is refused";
    ++n;
  }
  EXPECT_GT(n, 0) << dir << " holds no seed: nothing was replayed";
}

TEST(FuzzRegressions, TpgCheckpointSeedsLoad) {
  expect_checkpoint_seeds("tpg_checkpoint", fuzz::run_tpg_checkpoint, [](const fs::path& path) {
    tpg::Trainer t(fuzz::checkpoint_fuzz_setup());
    t.run_generation();
    t.run_generation();
    t.save_checkpoint(path);
  });
}

#if TPGX_FUZZ_HAVE_PPO
TEST(FuzzRegressions, PpoCheckpointSeedsLoad) {
  expect_checkpoint_seeds("ppo_checkpoint", fuzz::run_ppo_checkpoint, [](const fs::path& path) {
    ppo::PpoTrainer t(fuzz::ppo_checkpoint_fuzz_setup());
    t.run_update();
    t.save_checkpoint(path);
  });
}
#endif

}  // namespace
}  // namespace tpgx
