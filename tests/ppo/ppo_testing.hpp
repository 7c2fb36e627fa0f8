#pragma once
// Shared helpers of the PPO tests: a small config, the static50 forest, a scratch folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/forest/config.hpp"
#include "core/ppo/config.hpp"

namespace tpgx::ppo::testing {

inline forest::ForestConfig static50() {
  return forest::load_forest_config(std::filesystem::path(TPGX_SOURCE_DIR) /
                                    "examples/envs/static50.json");
}

// Small enough for a unit test: 4 x 128 samples per rollout, 2 epochs of minibatches of 64.
inline PpoConfig tiny_config() {
  PpoConfig c;
  c.n_envs = 4;
  c.n_steps = 128;
  c.n_epochs = 2;
  return c;
}

// A fresh folder under the build's temp dir, named after the running test.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() /
             ("tpgx_ppo_" + std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace tpgx::ppo::testing
