// The config file and the model file: validation errors, exact round trip, greedy policy.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/ppo/model.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "tests/ppo/ppo_testing.hpp"

namespace tpgx::ppo {
namespace {

std::string config_error(const nlohmann::json& j) {
  try {
    ppo_config_from_json(j, "ppo.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PpoConfig, DefaultsAreSb3s) {
  const PpoConfig c = ppo_config_from_json(nlohmann::json::object(), "x");
  EXPECT_EQ(c.learning_rate, 3e-4);
  EXPECT_EQ(c.n_steps, 2048);
  EXPECT_EQ(c.n_envs, 16);
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.n_epochs, 10);
  EXPECT_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.gae_lambda, 0.95);
  EXPECT_EQ(c.clip_range, 0.2);
  EXPECT_EQ(c.ent_coef, 0.0);
  EXPECT_EQ(c.vf_coef, 0.5);
  EXPECT_EQ(c.max_grad_norm, 0.5);
  EXPECT_EQ(c.adam_eps, 1e-5);
  EXPECT_EQ(c.pi_layers, (std::vector<int>{64, 64}));
  EXPECT_EQ(c.activation, Activation::Relu);
  EXPECT_EQ(c.observation, ObservationScale::Normalised);
}

TEST(PpoConfig, ShippedExampleIsTheDefaults) {
  const PpoConfig c =
      load_ppo_config(std::filesystem::path(TPGX_SOURCE_DIR) / "examples/ppo/sb3_defaults.json");
  EXPECT_EQ(c, PpoConfig{});
}

TEST(PpoConfig, RoundTripsEveryField) {
  PpoConfig c;
  c.gamma = 0.95;
  c.pi_layers = {32, 16, 8};
  c.activation = Activation::Tanh;
  c.observation = ObservationScale::Metres;
  c.normalize_advantage = false;
  EXPECT_EQ(ppo_config_from_json(ppo_config_to_json(c), "x"), c);
}

TEST(PpoConfig, ErrorsNameFileAndField) {
  EXPECT_EQ(config_error({{"gama", 0.9}}), "ppo.json: field 'gama': unknown key");
  EXPECT_NE(config_error({{"gamma", 1.5}}).find("ppo.json: field 'gamma': value 1.5 is outside"),
            std::string::npos);
  EXPECT_NE(config_error({{"n_steps", "2048"}}).find("field 'n_steps': expected an integer"),
            std::string::npos);
  EXPECT_NE(config_error({{"version", 2}}).find("field 'version'"), std::string::npos);
  EXPECT_NE(config_error({{"activation", "gelu"}})
                .find("field 'activation': 'gelu' is not one of 'relu', 'tanh'"),
            std::string::npos);
  EXPECT_NE(config_error({{"observation", "feet"}}).find("field 'observation'"), std::string::npos);
  EXPECT_NE(config_error({{"net_arch", {{"pi", {64, 0}}}}})
                .find("field 'net_arch.pi[1]': value 0 is outside [1, 4096]"),
            std::string::npos);
  EXPECT_NE(config_error({{"net_arch", {{"qf", {64}}}}}).find("field 'net_arch.qf': unknown key"),
            std::string::npos);
  EXPECT_NE(
      config_error({{"n_envs", 1}, {"n_steps", 8}, {"batch_size", 64}}).find("field 'batch_size'"),
      std::string::npos);
  EXPECT_NE(config_error({{"n_epochs", 0}}).find("field 'n_epochs'"), std::string::npos);
}

TEST(PpoModel, FileRoundTripIsExact) {
  const auto dir = testing::scratch_dir();
  PpoModel m(PpoConfig{}, testing::static50(), 11);
  m.steps_trained = 12345;
  m.updates = 3;
  // Arbitrary float bit patterns, not only the initial ones.
  Rng rng(3);
  for (std::size_t i = 0; i < m.policy.parameter_count(); ++i)
    m.policy.parameters()[i] =
        static_cast<float>(rng.uniform(-3, 3) * std::pow(10.0, rng.uniform(-8, 2)));
  save_model(m, dir / "a.json");
  const PpoModel back = load_model(dir / "a.json");
  ASSERT_EQ(back.policy.parameter_count(), m.policy.parameter_count());
  for (std::size_t i = 0; i < m.policy.parameter_count(); ++i)
    ASSERT_EQ(back.policy.parameters()[i], m.policy.parameters()[i]) << i;
  for (std::size_t i = 0; i < m.value.parameter_count(); ++i)
    ASSERT_EQ(back.value.parameters()[i], m.value.parameters()[i]) << i;
  EXPECT_EQ(back.config, m.config);
  EXPECT_EQ(back.env, m.env);
  EXPECT_EQ(back.seed, 11u);
  EXPECT_EQ(back.steps_trained, 12345u);
  EXPECT_EQ(back.updates, 3);
  save_model(back, dir / "b.json");
  EXPECT_EQ(read_file(dir / "a.json"), read_file(dir / "b.json"));
  EXPECT_TRUE(is_model_file(dir / "a.json"));
  EXPECT_LT(std::filesystem::file_size(dir / "a.json"), 1u << 20);
}

// Every bundled PPO model loads and writes back to the same bytes.
TEST(PpoModel, BundledModelsRewriteByteForByte) {
  int models = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(TPGX_SOURCE_DIR) / "examples" / "agents")) {
    if (!is_model_file(entry.path())) continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_EQ(model_to_json(load_model(entry.path())).dump(1) + "\n", read_file(entry.path()));
    ++models;
  }
  EXPECT_GE(models, 3);
}

TEST(PpoModel, LoaderErrorsAreClear) {
  const auto dir = testing::scratch_dir();
  const PpoModel m(PpoConfig{}, testing::static50(), 1);
  const nlohmann::json good = nlohmann::json::parse(model_to_json(m).dump());
  auto error = [&](const nlohmann::json& j) {
    try {
      model_from_json(j, "m.json");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  nlohmann::json j = good;
  j["format"] = "tpg-explain-agent";
  EXPECT_NE(error(j).find("m.json: field 'format': expected \"tpg-explain-ppo-model\""),
            std::string::npos);
  j = good;
  j["version"] = 9;
  EXPECT_NE(error(j).find("field 'version': version 9 is not supported"), std::string::npos);
  j = good;
  j["network"]["policy"]["layers"][1]["weights"][3].erase(0);
  EXPECT_NE(error(j).find("field 'network.policy.layers[1].weights[3]': expected 64 numbers"),
            std::string::npos);
  j = good;
  j["network"]["value"]["layers"][2]["bias"][0] = "x";
  EXPECT_NE(error(j).find("field 'network.value.layers[2].bias[0]': expected a number, got \"x\""),
            std::string::npos);
  j = good;
  j["config"]["net_arch"]["pi"] = {32, 32};
  EXPECT_NE(error(j).find("field 'network.policy.sizes': expected [72,32,32,40]"),
            std::string::npos);
  j = good;
  j["provenance"]["updates"] = "3";
  EXPECT_NE(error(j).find("m.json: field 'provenance.updates': expected an integer, got \"3\""),
            std::string::npos);
  j = good;
  j["provenance"].erase("seed");
  EXPECT_NE(error(j).find("field 'provenance.seed': missing"), std::string::npos);
  j = good;
  j["extra"] = 1;
  EXPECT_NE(error(j).find("field 'extra': unknown key"), std::string::npos);
  write_file_atomic(dir / "agent.json", "{\"format\": \"tpg-explain-agent\", \"version\": 1}");
  EXPECT_FALSE(is_model_file(dir / "agent.json"));
  EXPECT_FALSE(is_model_file(dir / "missing.json"));
  EXPECT_THROW(load_model(dir / "agent.json"), ConfigError);
}

TEST(PpoModel, GreedyPolicyIsTheArgmaxOfTheLogits) {
  PpoModel m(PpoConfig{}, testing::static50(), 5);
  // Make action 17 win for every input: a large bias.
  m.policy.parameters()[m.policy.bias_offset(2) + 17] = 100;
  const train::Policy policy = greedy_policy(m)();
  std::vector<double> obs(72, 0.5);
  EXPECT_EQ(policy(obs.data()), 17);
  const train::EvalSummary s = train::evaluate(m.env, 0, 3, greedy_policy(m), 2);
  EXPECT_EQ(s.episodes.size(), 4u);
}

}  // namespace
}  // namespace tpgx::ppo
