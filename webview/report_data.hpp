#pragma once
// The data a report page shows, as one compact JSON document (embedded in index.html; the page's
// report.js is its only reader, and docs/report.md describes it). Exact doubles where the page
// must match the trace (bids, margins, read values, attribution); rounded ones where it only
// draws (positions, LiDAR distances).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/tpg/agent.hpp"
#include "explain/attribution.hpp"
#include "explain/robustness.hpp"
#include "explain/stats.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"
#include "render/trajectory_scene.hpp"

namespace tpgx::webview {

inline constexpr const char* kReportDataFormat = "tpg-explain-report";
inline constexpr int kReportDataVersion = 1;

// Everything a report is made of, computed beforehand (report.hpp does it).
struct ReportParts {
  const tpg::Agent& agent;
  std::string agent_origin;  // how the agent was named on the command line
  const explain::EpisodeTrace& trace;
  const explain::UsageStats& stats;
  const std::vector<explain::FragileStep>& fragile;
  const std::vector<explain::StepExplanation>& explanations;  // ascending steps, with the agent
  std::string image_file;       // the trajectory picture, relative to index.html
  render::Viewport image_view;  // its world-to-pixel mapping
  std::string graph_svg;        // the graph picture (Graphviz SVG)
  // The timeline strip (webview/report_timeline.hpp); either may be null.
  const explain::RobustnessSummary* robustness = nullptr;
  const explain::WhatifResult* whatif = nullptr;
};

nlohmann::ordered_json report_data(const ReportParts& parts);

}  // namespace tpgx::webview
