#pragma once
// The data a report page shows, as one compact JSON document (embedded in index.html; the page's
// report.js is its only reader, and docs/report.md describes it, version 2). Long arrays of exact
// doubles (bids, read values, Shapley values, thresholds) travel as base64 of little-endian
// float64, so the page decodes the very doubles of the trace; what the page only draws
// (positions, LiDAR distances, PPO attributions) is rounded or float32. What the page can derive
// exactly (ranked bids, margins, read sets) is not repeated.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/tpg/agent.hpp"
#include "explain/answer.hpp"
#include "explain/attribution.hpp"
#include "explain/ppo_attribution.hpp"
#include "explain/robustness.hpp"
#include "explain/stats.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"
#include "render/trajectory_scene.hpp"

namespace tpgx::webview {

inline constexpr const char* kReportDataFormat = "tpg-explain-report";
inline constexpr int kReportDataVersion = 2;

// What a PPO model did or would do at each step of the report's episode, and why.
struct PpoPart {
  std::string origin, hash;
  bool compare = false;         // true: on a TPG agent's episode (report --compare)
  std::vector<int> actions;     // per step: the model's greedy action on the step's observation
  std::vector<int> runner_ups;  // per step
  std::vector<double> margins;  // per step: F(x), the chosen action's logit margin (double)
  std::vector<explain::PpoAttribution> attributions;  // for `attributed` steps
  std::vector<std::size_t> attributed;                // ascending
  std::vector<explain::PpoAnswer> answers;            // for `attributed` steps
};

// Everything a report is made of, computed beforehand (report.hpp does it).
struct ReportParts {
  explicit ReportParts(const explain::EpisodeTrace& episode) : trace(episode) {}
  const tpg::Agent* agent = nullptr;  // null: the episode of a PPO model
  std::string agent_origin;           // how the agent (or model) was named on the command line
  const explain::EpisodeTrace& trace;
  const explain::UsageStats* stats = nullptr;  // null: no simulator episodes (observations, PPO)
  std::vector<explain::FragileStep> fragile;
  std::vector<explain::StepExplanation> explanations;             // ascending steps, with the agent
  std::vector<explain::DecisionAnswer> answers;                   // one per explanation
  std::optional<std::pair<std::string, render::Viewport>> image;  // file, world-to-pixel mapping
  std::string graph_svg, whole_graph_svg;  // the default (what decided the episode) and all
  std::size_t graph_teams = 0, whole_graph_teams = 0;
  std::string graph_kind;                        // what the default graph shows, in words
  std::string importance_svg, importance_scope;  // the rose and beeswarm, and over what
  const PpoPart* ppo = nullptr;
  std::vector<std::string> notes;  // what the report leaves out, and why
  // The timeline strip (webview/report_timeline.hpp), of a simulated TPG episode; either may be
  // null (both null: no strip, "timeline" is null).
  const explain::RobustnessSummary* robustness = nullptr;
  const explain::WhatifResult* whatif = nullptr;
};

nlohmann::ordered_json report_data(const ReportParts& parts);

// Base64 of little-endian float64 / float32 values (what report.js decodes).
std::string packed_doubles(const std::vector<double>& values);
std::string packed_floats(const std::vector<float>& values);

}  // namespace tpgx::webview
