#include "explain/answer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/forest/actions.hpp"
#include "explain/json_values.hpp"
#include "explain/ppo_attribution.hpp"

namespace tpgx::explain {
namespace {

using ojson = nlohmann::ordered_json;
constexpr double kNoDistance = std::numeric_limits<double>::quiet_NaN();

std::string signed_number(double v) {
  if (!std::isfinite(v)) return answer_number(v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.3g", v);
  return buf;
}

// "b18 (fwd) at 1.23 m" in the forest, "x18 = 0.41" elsewhere.
std::string beam_reading(const InputNames& names, std::uint16_t beam, double value,
                         double distance) {
  if (std::isnan(distance)) return names.label(beam) + " = " + answer_number(value);
  return names.label(beam) + " at " + answer_metres(distance);
}

std::string quoted_action(int id, const std::string& label) {
  return "action " + std::to_string(id) + (label.empty() ? "" : " \"" + label + "\"");
}

std::string paragraph(const DecisionAnswer& a, const InputNames& names) {
  std::string t =
      "Step " + std::to_string(a.step) + ": " + quoted_action(a.action_id, a.action_label);
  if (!a.has_path)
    return t +
           ". The root is an action vertex: every observation gives this action, so no beam "
           "matters.";
  t += ". T" + std::to_string(a.team) + " picked it: ";
  if (a.has_runner_up) {
    t += "edge " + std::to_string(a.edge) + " (P" + std::to_string(a.program) + ") bid " +
         answer_number(a.bid) + " against " + answer_number(a.runner_up_bid) + " for edge " +
         std::to_string(a.runner_up_edge) + " (P" + std::to_string(a.runner_up_program) +
         "), a margin of " + answer_number(a.margin) + ".";
  } else {
    t += "its only edge (P" + std::to_string(a.program) + "), unopposed.";
  }
  if (a.weakest_team != a.team && a.weakest_margin < a.margin)
    t += " The closest call on the path was at T" + std::to_string(a.weakest_team) + " (margin " +
         answer_number(a.weakest_margin) + ").";
  if (a.read_beam_count == 0) {
    t += " It read no beam: this decision is the same for every observation.";
  } else if (!a.has_attribution) {
    t += " It read " + std::to_string(a.read_beam_count) + " beam(s); give the agent to rank them.";
  } else if (a.top_beams.empty()) {
    t += " None of the " + std::to_string(a.read_beam_count) +
         " beams it read moves the margin away from its baseline value (every Shapley value is "
         "0).";
  } else {
    t += a.top_beams.size() == 1 ? " The beam that mattered most: "
                                 : " The beams that mattered most: ";
    for (std::size_t i = 0; i < a.top_beams.size(); ++i) {
      const AnswerBeam& b = a.top_beams[i];
      if (i > 0) t += i + 1 == a.top_beams.size() ? " and " : ", ";
      t += beam_reading(names, b.beam, b.value, b.distance) + " (" + (i == 0 ? "Shapley " : "") +
           signed_number(b.shapley) + ")";
    }
    t += ".";
  }
  if (a.nearest_flip) {
    const AnswerFlip& f = *a.nearest_flip;
    const bool metres = !std::isnan(f.distance);
    t += " Nearest flip: " + names.label(f.beam) + " from " +
         (metres ? answer_metres(f.distance) : answer_number(f.value)) +
         (f.lower ? " down to " : " up to ") +
         (metres ? answer_metres(f.threshold_distance) : answer_number(f.threshold)) + " gives " +
         quoted_action(f.new_action_id, f.new_action_label) + ".";
  } else if (a.has_attribution && a.read_beam_count > 0) {
    t += " No single read beam changes the action anywhere in its range.";
  }
  if (a.certified_radius) {
    if (std::isinf(*a.certified_radius))
      t += " Certified: no reading of the read beams within the LiDAR range can change this "
           "decision.";
    else
      t += " Certified: no change of the read beams by less than " +
           answer_metres(*a.certified_radius) + " each can change this decision.";
  }
  return t;
}

}  // namespace

std::string answer_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string answer_metres(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", metres);
  return buf;
}

InputNames trace_input_names(const EpisodeTrace& trace) {
  return trace.has_environment ? env_input_names(trace.config) : generic_input_names();
}

DecisionAnswer answer_decision(const EpisodeTrace& trace, const StepExplanation& e,
                               const InputNames& names, std::optional<double> certified_radius) {
  const TraceStep& s = trace.steps[e.step];
  DecisionAnswer a;
  a.step = e.step;
  a.action_id = s.action_id;
  a.action_label = s.action_label;
  a.read_beam_count = e.read_beams.size();
  a.certified_radius = certified_radius;
  const auto path = trace.path(e.step);
  a.has_path = !path.empty();
  const auto distance = [&](double value) {
    return trace.has_environment ? value * trace.config.reading_range() : kNoDistance;
  };
  if (a.has_path) {
    const TeamVisit& last = path.back();
    const auto edges = trace.edges(last);
    a.team = last.team;
    a.edge = last.winner;
    a.program = edges[last.winner].program;
    a.bid = edges[last.winner].ranked_bid;
    a.margin = last.margin;
    for (std::uint32_t k = 0; k < edges.size(); ++k) {
      if (k == last.winner) continue;
      if (!a.has_runner_up || edges[k].ranked_bid >= a.runner_up_bid) {
        a.has_runner_up = true;
        a.runner_up_edge = k;
        a.runner_up_program = edges[k].program;
        a.runner_up_bid = edges[k].ranked_bid;
      }
    }
    const TeamVisit* weakest = &path[0];
    for (const TeamVisit& v : path)
      if (v.margin < weakest->margin) weakest = &v;
    a.weakest_team = weakest->team;
    a.weakest_margin = weakest->margin;
  }
  a.has_attribution = e.has_agent;
  if (e.has_agent) {
    std::vector<const BeamAttribution*> ranked;
    for (const BeamAttribution& b : e.attribution.beams)
      if (b.shapley != 0) ranked.push_back(&b);
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto* x, const auto* y) {
      return std::abs(x->shapley) > std::abs(y->shapley);
    });
    for (std::size_t i = 0; i < ranked.size() && i < kAnswerBeams; ++i)
      a.top_beams.push_back(
          {ranked[i]->beam, ranked[i]->value, distance(ranked[i]->value), ranked[i]->shapley});
    double best = std::numeric_limits<double>::infinity();
    for (const BeamThreshold& t : e.thresholds)
      for (const Crossing* c : {&t.lower, &t.upper}) {
        if (!c->found || !(std::abs(c->threshold - t.value) < best)) continue;
        best = std::abs(c->threshold - t.value);
        AnswerFlip f;
        f.beam = t.beam;
        f.lower = c == &t.lower;
        f.value = t.value;
        f.threshold = c->threshold;
        f.distance = distance(t.value);
        f.threshold_distance = distance(c->threshold);
        f.new_action_id = c->new_action_id;
        f.new_action_label = c->new_action_label;
        a.nearest_flip = f;
      }
  }
  a.text = paragraph(a, names);
  return a;
}

nlohmann::ordered_json answer_json(const DecisionAnswer& a) {
  ojson j;
  j["text"] = a.text;
  j["action"] = a.action_id;
  j["action_label"] = a.action_label;
  if (a.has_path) {
    j["team"] = a.team;
    j["edge"] = a.edge;
    j["program"] = a.program;
    j["bid"] = json_double<ojson>(a.bid);
    j["runner_up"] = a.has_runner_up ? ojson{{"edge", a.runner_up_edge},
                                             {"program", a.runner_up_program},
                                             {"bid", json_double<ojson>(a.runner_up_bid)}}
                                     : ojson(nullptr);
    j["margin"] = json_double<ojson>(a.margin);
    j["weakest"] =
        ojson{{"team", a.weakest_team}, {"margin", json_double<ojson>(a.weakest_margin)}};
  } else {
    j["team"] = nullptr;
  }
  j["read_beams"] = a.read_beam_count;
  ojson beams = ojson::array();
  for (const AnswerBeam& b : a.top_beams)
    beams.push_back(ojson{{"beam", b.beam},
                          {"value", json_double<ojson>(b.value)},
                          {"distance", json_double<ojson>(b.distance)},
                          {"shapley", json_double<ojson>(b.shapley)}});
  j["top_beams"] = a.has_attribution ? std::move(beams) : ojson(nullptr);
  if (a.nearest_flip) {
    const AnswerFlip& f = *a.nearest_flip;
    j["nearest_flip"] = ojson{{"beam", f.beam},
                              {"direction", f.lower ? "lower" : "upper"},
                              {"value", json_double<ojson>(f.value)},
                              {"threshold", json_double<ojson>(f.threshold)},
                              {"distance", json_double<ojson>(f.distance)},
                              {"threshold_distance", json_double<ojson>(f.threshold_distance)},
                              {"new_action", f.new_action_id},
                              {"new_action_label", f.new_action_label}};
  } else {
    j["nearest_flip"] = nullptr;
  }
  j["certified_radius"] =
      a.certified_radius ? json_double<ojson>(*a.certified_radius) : ojson(nullptr);
  return j;
}

namespace {

// The largest |values| (nonzero), at most kAnswerBeams, ties: the lower beam.
std::vector<AnswerBeam> top_values(const EpisodeTrace& trace, std::size_t step,
                                   const std::vector<double>& values) {
  std::vector<std::uint16_t> order;
  for (std::size_t b = 0; b < values.size(); ++b)
    if (values[b] != 0) order.push_back(static_cast<std::uint16_t>(b));
  std::stable_sort(order.begin(), order.end(), [&](std::uint16_t x, std::uint16_t y) {
    return std::abs(values[x]) > std::abs(values[y]);
  });
  if (order.size() > kAnswerBeams) order.resize(kAnswerBeams);
  std::vector<AnswerBeam> out;
  const auto observation = trace.observation(step);
  for (std::uint16_t b : order)
    out.push_back(
        {b, observation[b],
         trace.has_environment ? observation[b] * trace.config.reading_range() : kNoDistance,
         values[b]});
  return out;
}

std::string beam_list(const InputNames& names, const std::vector<AnswerBeam>& beams) {
  std::string t;
  for (std::size_t i = 0; i < beams.size(); ++i) {
    if (i > 0) t += i + 1 == beams.size() ? " and " : ", ";
    t += beam_reading(names, beams[i].beam, beams[i].value, beams[i].distance) + " (" +
         signed_number(beams[i].shapley) + ")";
  }
  return t;
}

}  // namespace

PpoAnswer ppo_answer(const EpisodeTrace& trace, std::size_t step, const PpoAttribution& a,
                     const InputNames& names) {
  PpoAnswer p;
  p.step = static_cast<std::uint32_t>(step);
  p.action_id = a.action;
  p.runner_up_id = a.runner_up;
  p.action_label = trace.config.action_label(a.action);
  p.runner_up_label = trace.config.action_label(a.runner_up);
  p.margin = a.value;
  p.top_ig = top_values(trace, step, a.integrated_gradients);
  p.has_shapley = a.has_shapley;
  if (a.has_shapley) p.top_shapley = top_values(trace, step, a.shapley);
  p.completeness_error = a.ig_completeness_error;
  p.tolerance = a.ig_tolerance;
  p.ig_points = a.ig_points;
  std::string t = "Step " + std::to_string(step) + ": the PPO model chooses " +
                  quoted_action(p.action_id, p.action_label) + ", its logit ahead of " +
                  quoted_action(p.runner_up_id, p.runner_up_label) + " by " +
                  answer_number(p.margin) + ".";
  if (p.top_ig.empty()) {
    t += " No beam differs from the baseline: every attribution is 0.";
  } else {
    t += " By Integrated Gradients the beams that matter most are " + beam_list(names, p.top_ig) +
         " (completeness error " + answer_number(p.completeness_error) +
         (a.ig_exact
              ? ", integrated exactly over " + std::to_string(a.ig_regions) + " linear regions"
              : " over " + std::to_string(p.ig_points) + " points") +
         ").";
    if (p.has_shapley && !p.top_shapley.empty())
      t += " Sampled Shapley values: " + beam_list(names, p.top_shapley) + ".";
  }
  p.text = t;
  return p;
}

nlohmann::ordered_json ppo_answer_json(const PpoAnswer& p) {
  const auto beams = [](const std::vector<AnswerBeam>& list) {
    ojson a = ojson::array();
    for (const AnswerBeam& b : list)
      a.push_back(ojson{{"beam", b.beam},
                        {"value", json_double<ojson>(b.value)},
                        {"distance", json_double<ojson>(b.distance)},
                        {"attribution", json_double<ojson>(b.shapley)}});
    return a;
  };
  return ojson{{"text", p.text},
               {"action", p.action_id},
               {"action_label", p.action_label},
               {"runner_up", p.runner_up_id},
               {"runner_up_label", p.runner_up_label},
               {"margin", json_double<ojson>(p.margin)},
               {"top_integrated_gradients", beams(p.top_ig)},
               {"top_shapley", p.has_shapley ? beams(p.top_shapley) : ojson(nullptr)},
               {"completeness_error", json_double<ojson>(p.completeness_error)},
               {"ig_points", p.ig_points}};
}

}  // namespace tpgx::explain
