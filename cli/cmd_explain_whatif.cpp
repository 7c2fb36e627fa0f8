// tpg-explain whatif / robustness: counterfactual rollouts of a trace (explain/whatif.hpp) and the
// certified robustness radius of each of its decisions (explain/robustness.hpp).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cli/agent_input.hpp"
#include "cli/command.hpp"
#include "cli/numeric_options.hpp"
#include "core/forest/actions.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/seed_range.hpp"
#include "explain/robustness.hpp"
#include "explain/trace_json.hpp"
#include "explain/whatif.hpp"

namespace tpgx::cli {
namespace {

using namespace tpgx::explain;

// Writes the JSON document to `output` (atomically) when given, and prints text or JSON.
void emit(const nlohmann::ordered_json& doc, const std::string& output, bool json,
          const std::string& text) {
  const std::string dumped = doc.dump(1) + "\n";
  if (!output.empty()) write_file_atomic(output, dumped);
  std::cout << (json ? dumped : text);
}

// ---- whatif ---------------------------------------------------------------------------------

struct WhatifArgs {
  std::string trace, agent, steps, output;
  std::uint32_t hold = 1;
  std::size_t top = 10;
  int threads = 0;
  bool json = false, plain = false, quiet = false;
};

std::string outcome_text(const EpisodeTrace& t, const AlternativeOutcome& o) {
  std::string s = forest::outcome_name(o.outcome);
  s += " after " + std::to_string(o.steps) + " steps, y " + short_number(o.final_y);
  if (o.outcome != forest::Outcome::Goal)
    s += " (goal at " + short_number(t.config.goal_progress()) + ")";
  return s;
}

std::string action_text(const EpisodeTrace& t, int action) {
  return std::to_string(action) + " \"" + t.config.action_label(action) + "\"";
}

std::string whatif_text(const EpisodeTrace& t, const WhatifResult& r, double seconds) {
  std::ostringstream out;
  const std::string taken =
      r.hold == 1 ? "taken at" : "held for " + std::to_string(r.hold) + " steps from";
  out << "whatif: seed " << r.seed << ", root " << r.root << ", " << t.config.nb_actions()
      << " actions each " << taken << " steps " << r.first_step << ".." << r.last_step << " of "
      << t.steps.size() << ", the agent's policy afterwards\n";
  out << "recorded: " << outcome_text(t, r.recorded) << "\n";
  const PointOfNoReturn& p = r.point_of_no_return;
  if (!p.applies) {
    out << "point of no return: none (the episode did not end in a collision)\n";
  } else if (p.found) {
    out << "point of no return: step " << p.step << (p.at_or_before ? " or earlier" : "") << " (t "
        << short_number(t.steps[p.step].time) << " s, y " << short_number(t.steps[p.step].y)
        << "): from it on, no single alternative avoids the collision\n";
  } else if (p.last_step_rescuable) {
    out << "point of no return: none: even the last decision (step " << p.last_rescue_step
        << ") had an alternative avoiding the collision\n";
  } else {
    out << "point of no return: after step " << r.last_step
        << " (the examined range ends while a rescue is still possible)\n";
  }
  if (p.applies && p.has_rescue) {
    const StepWhatif& s = r.steps[p.last_rescue_step - r.first_step];
    out << "last rescue: step " << p.last_rescue_step << ", action "
        << action_text(t, p.rescue_action) << " -> "
        << outcome_text(t, s.alternatives[static_cast<std::size_t>(p.rescue_action)]) << "\n";
  }
  if (p.applies)
    out << "last step from which an alternative reaches the goal: "
        << (p.has_goal_rescue ? std::to_string(p.last_goal_step) : std::string("none")) << "\n";
  out << "critical steps (importance: max - min TPG score over the alternatives, then the spread "
         "of their final y):\n";
  for (std::uint32_t i : r.critical) {
    const StepWhatif& s = r.steps[i];
    const auto& own = s.alternatives[static_cast<std::size_t>(s.agent_action)];
    const auto& best = s.alternatives[static_cast<std::size_t>(s.best_action)];
    out << "  step " << s.step << ": importance " << short_number(s.importance)
        << ", final y spread " << short_number(s.distance_spread) << " m; agent "
        << action_text(t, s.agent_action) << " -> " << outcome_text(t, own) << "; best "
        << action_text(t, s.best_action) << " -> " << outcome_text(t, best)
        << (s.agent_among_best ? "; the agent's action is among the best"
                               : "; regret " + short_number(s.regret))
        << "\n";
  }
  std::size_t among = 0;
  for (const StepWhatif& s : r.steps) among += s.agent_among_best;
  out << "the agent's action is among the best at " << among << " of " << r.steps.size()
      << " steps\n";
  const RolloutCounts& c = r.counts;
  out << "rollouts: " << c.alternatives << " alternatives, " << c.rollouts << " played out ("
      << c.shared << " shared a rollout, " << c.rejoined << " rejoined the recorded trajectory), "
      << c.simulated_steps << " environment steps, " << short_number(seconds) << " s"
      << (r.shortcuts ? "" : " (plain: no shortcut)") << "\n";
  return out.str();
}

int run_whatif(const WhatifArgs& a) {
  const EpisodeTrace trace = load_trace(a.trace);
  const tpg::Agent agent = load_trace_agent(a.agent, trace);
  WhatifOptions o;
  if (!a.steps.empty()) {
    const SeedRange range = parse_seed_range(a.steps, "--steps");
    if (range.last > UINT32_MAX) throw ConfigError("--steps: the range ends past any trace");
    o.first_step = static_cast<std::uint32_t>(range.first);
    o.last_step = static_cast<std::uint32_t>(range.last);
  }
  o.hold = a.hold;
  o.threads = worker_threads(a.threads);
  o.shortcuts = !a.plain;
  o.critical_count = a.top;
  std::size_t reported = 0;
  if (!a.quiet)
    o.progress = [&reported](std::size_t done, std::size_t total) {
      if (done * 10 / total == reported && done != total) return;
      reported = done * 10 / total;
      std::cerr << "whatif: " << done << "/" << total << " steps\n";
    };
  const auto start = std::chrono::steady_clock::now();
  const WhatifResult r = whatif(agent, trace, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  emit(whatif_to_json(trace, r), a.output, a.json, whatif_text(trace, r, seconds));
  return kOk;
}

// ---- robustness -----------------------------------------------------------------------------

struct RobustnessArgs {
  std::string trace, agent, output;
  std::size_t least = 10;
  bool json = false;
};

std::string robustness_text(const EpisodeTrace& t, const RobustnessSummary& s) {
  std::ostringstream out;
  out << "certified radius of each of the " << t.steps.size() << " decisions (seed " << t.seed
      << ", root " << t.root << "): " << kCertifiedRadiusStatement << "\n";
  static const char* const kNames[] = {"min", "p05", "p25", "median", "p75", "p95", "max"};
  out << "radius (m):";
  for (std::size_t i = 0; i < s.radius.quantiles.size(); ++i)
    out << (i ? ", " : " ") << kNames[i] << " " << short_number(s.radius.quantiles[i]);
  out << "; exactly 0: " << s.radius.zero_count << ", unbounded (inf): " << s.radius.infinite_count
      << "\n";
  out << "least robust steps:\n";
  for (std::uint32_t k : s.least_robust) {
    const CertifiedRadius& c = s.steps[k];
    out << "  step " << k << ": " << short_number(c.radius) << " m";
    if (c.limited)
      out << " (the proof fails above it at T" << c.limiting_team << ", edge " << c.limiting_edge
          << ")";
    out << ", " << c.read_beams << " beams read, action " << t.steps[k].action_id << " \""
        << t.steps[k].action_label << "\"\n";
  }
  return out.str();
}

int run_robustness(const RobustnessArgs& a) {
  const EpisodeTrace trace = load_trace(a.trace);
  const tpg::Agent agent = load_trace_agent(a.agent, trace);
  const RobustnessSummary s = certify_episode(agent, trace, a.least);
  emit(robustness_to_json(trace, s), a.output, a.json, robustness_text(trace, s));
  return kOk;
}

void register_whatif_commands(CLI::App& app, Registry& registry) {
  auto w = std::make_shared<WhatifArgs>();
  CLI::App* whatif = registry.add(
      app, "whatif",
      "Counterfactual rollouts of a trace: every action substituted at every step, the point of "
      "no return, critical steps",
      [w] { return run_whatif(*w); });
  whatif->add_option("trace", w->trace, "Trace file (from `trace`)")->required();
  whatif->add_option("agent", w->agent, "The trace's agent")->required();
  whatif->add_option("--steps", w->steps, "Steps A..B to substitute (default: all)");
  whatif->add_option("--hold", w->hold, "Hold each alternative for H steps (default 1)")
      ->check(integer_in(1, 2147483647));
  whatif->add_option("--top", w->top, "How many critical steps to list (default 10)")
      ->check(integer_in(1, 2147483647));
  whatif->add_option("--threads", w->threads, "Threads (default: all cores; same results)")
      ->check(thread_count());
  whatif->add_flag("--plain", w->plain,
                   "No shortcut: every alternative played in full with the agent as given");
  whatif->add_flag("--quiet", w->quiet, "No progress on stderr");
  whatif->add_flag("--json", w->json, "Print the JSON document instead of text");
  whatif->add_option("-o,--output", w->output, "Also write the JSON document to FILE");

  auto r = std::make_shared<RobustnessArgs>();
  CLI::App* robustness =
      registry.add(app, "robustness",
                   "Certified robustness radius of every decision of a trace (interval bounds)",
                   [r] { return run_robustness(*r); });
  robustness->add_option("trace", r->trace, "Trace file (from `trace`)")->required();
  robustness->add_option("agent", r->agent, "The trace's agent")->required();
  robustness->add_option("--least", r->least, "How many least robust steps to list (default 10)");
  robustness->add_flag("--json", r->json, "Print the JSON document instead of text");
  robustness->add_option("-o,--output", r->output, "Also write the JSON document to FILE");
}

const CommandRegistrar kWhatifCommands(42, register_whatif_commands);

}  // namespace
}  // namespace tpgx::cli
