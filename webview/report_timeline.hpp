#pragma once
// The report's timeline strip (docs/report.md, "Timeline strip"): each step's certified radius,
// the critical steps and the point of no return of the counterfactual rollouts, as the data field
// "timeline" of the page (report.js draws it above the step slider).
#include <nlohmann/json.hpp>

#include "explain/robustness.hpp"
#include "explain/trace.hpp"
#include "explain/whatif.hpp"

namespace tpgx::webview {

// `whatif` may be null (not computed for this report); `robustness` may be null too.
nlohmann::ordered_json timeline_json(const explain::EpisodeTrace& trace,
                                     const explain::RobustnessSummary* robustness,
                                     const explain::WhatifResult* whatif);

}  // namespace tpgx::webview
