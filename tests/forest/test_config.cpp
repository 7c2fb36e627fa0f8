// The env config: defaults, round trip, every kind of error naming file and field, the examples.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <fstream>

#include "core/forest/config.hpp"
#include "core/util/json_config.hpp"
#include "tests/forest/forest_testing.hpp"

namespace tpgx::forest {
namespace {

using nlohmann::json;

// The message of the ConfigError that reading `text` (as file "env.json") throws.
std::string error_of(const std::string& text) {
  try {
    forest_config_from_json(json::parse(text), "env.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

MATCHER_P(NamesField, field, "") {
  return arg.find("env.json") != std::string::npos &&
         arg.find("field '" + std::string(field) + "'") != std::string::npos;
}

TEST(ForestConfig, DefaultsAreTheStudys) {
  const ForestConfig c;
  EXPECT_EQ(c.sim_step, 0.1);
  EXPECT_EQ(c.x_lim, (Interval{-10, 10}));
  EXPECT_EQ(c.y_lim, (Interval{-2, 24}));
  EXPECT_EQ(c.goal_y(), 22);
  EXPECT_FALSE(c.is_dynamic());
  EXPECT_EQ(c.n_lidar_beams, 72);
  EXPECT_EQ(c.nb_actions, 40);
  EXPECT_EQ(c.max_steps, 1200);
  EXPECT_EQ(forest_config_from_json(json::object(), "x"), c);
}

TEST(ForestConfig, RoundTripsExactly) {
  ForestConfig c;
  c.sim_step = 0.1 + 0.2;  // not the shortest decimal of anything
  c.x_lim = {-7.3, 1.0 / 3};
  c.y_static_limit = 9.99;
  c.n_trees = 77;
  c.tree_radius_lim = {0.3, 0.3};
  c.max_tree_speed = 0.7;
  c.max_steps = 321;
  const json j = forest_config_to_json(c);
  EXPECT_EQ(j.size(), 19u);
  EXPECT_EQ(forest_config_from_json(json::parse(j.dump()), "x"), c);
}

TEST(ForestConfig, ProgressScoreRoundTripsAndOnlyItIsWritten) {
  ForestConfig c;
  EXPECT_FALSE(forest_config_to_json(c).contains("tpg_score"));  // older files read the same
  c.tpg_score = TpgScore::kProgress;
  const json j = forest_config_to_json(c);
  EXPECT_EQ(j.at("tpg_score"), "progress");
  EXPECT_EQ(forest_config_from_json(json::parse(j.dump()), "x"), c);
  EXPECT_EQ(forest_config_from_json(json{{"tpg_score", "study"}}, "x").tpg_score, TpgScore::kStudy);
  try {
    forest_config_from_json(json{{"tpg_score", "distance"}}, "env.json");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("env.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tpg_score"), std::string::npos) << e.what();
  }
}

TEST(ForestConfig, StaticLimitDefaultsToTheTopOfTheArea) {
  const ForestConfig c = forest_config_from_json(json::parse(R"({"y_lim": {"max": 30}})"), "x");
  EXPECT_EQ(c.y_lim, (Interval{-2, 30}));
  EXPECT_EQ(c.y_static_limit, 30);
  EXPECT_FALSE(c.is_dynamic());
}

TEST(ForestConfig, MissingOrBrokenFileNamesTheFile) {
  try {
    load_forest_config("/nonexistent/dir/env.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/env.json"), std::string::npos);
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("tpgx_forest_broken_env_" + std::to_string(getpid()) + ".json");
  std::ofstream(path) << "{\"n_trees\": 50,";
  try {
    load_forest_config(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(ForestConfig, WrongTypesNameTheField) {
  EXPECT_THAT(error_of(R"({"n_trees": "50"})"), NamesField("n_trees"));
  EXPECT_THAT(error_of(R"({"n_trees": 50.5})"), NamesField("n_trees"));
  EXPECT_THAT(error_of(R"({"sim_step": true})"), NamesField("sim_step"));
  EXPECT_THAT(error_of(R"({"x_lim": 3})"), NamesField("x_lim"));
  EXPECT_THAT(error_of(R"({"x_lim": {"min": "a"}})"), NamesField("x_lim.min"));
  EXPECT_THAT(error_of(R"([1, 2])"), ::testing::HasSubstr("env.json"));
}

TEST(ForestConfig, OutOfRangeValuesNameTheField) {
  EXPECT_THAT(error_of(R"({"version": 2})"), NamesField("version"));
  EXPECT_THAT(error_of(R"({"sim_step": -0.1})"), NamesField("sim_step"));
  EXPECT_THAT(error_of(R"({"n_lidar_beams": 0})"), NamesField("n_lidar_beams"));
  EXPECT_THAT(error_of(R"({"tree_radius_lim": {"min": 0}})"), NamesField("tree_radius_lim.min"));
  EXPECT_THAT(error_of(R"({"max_steps": 0})"), NamesField("max_steps"));
  EXPECT_THAT(error_of(R"({"n_trees": -1})"), NamesField("n_trees"));
}

TEST(ForestConfig, InconsistentFieldsNameTheField) {
  EXPECT_THAT(error_of(R"({"x_lim": {"min": 5, "max": 1}})"), NamesField("x_lim.max"));
  EXPECT_THAT(error_of(R"({"x_lim": {"min": 1, "max": 5}})"), NamesField("x_lim"));
  EXPECT_THAT(error_of(R"({"tree_radius_lim": {"min": 0.8}})"), NamesField("tree_radius_lim.max"));
  EXPECT_THAT(error_of(R"({"y_static_limit": 25})"), NamesField("y_static_limit"));
  EXPECT_THAT(error_of(R"({"y_lim": {"max": 1.5}})"), NamesField("y_lim.max"));
  EXPECT_THAT(error_of(R"({"nb_actions": 42})"), NamesField("nb_actions"));
  EXPECT_THAT(error_of(R"({"max_tree_speed": 500, "sim_step": 1})"), NamesField("max_tree_speed"));
}

TEST(ForestConfig, UnknownKeysAreRejected) {
  EXPECT_THAT(error_of(R"({"n_tree": 50})"), NamesField("n_tree"));
  EXPECT_THAT(error_of(R"({"y_lim": {"mid": 0}})"), NamesField("y_lim.mid"));
}

TEST(ForestConfig, ExamplesLoad) {
  EXPECT_EQ(load_forest_config(forest_test::example_env("static50.json")), forest_test::static50());
  EXPECT_EQ(load_forest_config(forest_test::example_env("static100.json")),
            forest_test::static100());
  const ForestConfig dynamic = load_forest_config(forest_test::example_env("dynamic.json"));
  EXPECT_EQ(dynamic, forest_test::dynamic());
  EXPECT_TRUE(dynamic.is_dynamic());
}

}  // namespace
}  // namespace tpgx::forest
