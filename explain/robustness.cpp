#include "explain/robustness.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "core/util/json_config.hpp"
#include "explain/json_values.hpp"

namespace tpgx::explain {

const char* const kCertifiedRadiusStatement =
    "the largest r (metres, L-infinity over the beams the decision read, each reading clipped to "
    "[0, range]) for which interval arithmetic proves that every team of the recorded path keeps "
    "its recorded winner, so no such observation can change the path or the action; sound (a "
    "proof, not a sample) but conservative: a larger perturbation may still keep the action";

namespace {

using ojson = nlohmann::ordered_json;
constexpr double kRobustnessInf = std::numeric_limits<double>::infinity();

}  // namespace

DecisionCertifier::DecisionCertifier(const tpg::Agent& agent, const EpisodeTrace& trace)
    : agent_(agent),
      trace_(trace),
      prepared_(agent.programs.size()),
      lo_(trace.observation_size),
      hi_(trace.observation_size),
      program_bounds_(agent.programs.size()),
      stamp_(agent.programs.size(), 0) {
  for (const EdgeBid& bid : trace.bids)
    if (bid.program >= agent.programs.size())
      throw ConfigError("the trace names program " + std::to_string(bid.program) +
                        " but the agent has " + std::to_string(agent.programs.size()) +
                        " (is it the trace's agent?)");
}

DecisionCertifier::~DecisionCertifier() = default;

const ProgramBounds& DecisionCertifier::bounds(std::uint32_t program) {
  std::unique_ptr<ProgramBounds>& p = prepared_.at(program);
  if (!p)
    p = std::make_unique<ProgramBounds>(agent_, agent_.programs[program], PeriodicBounds::kTight);
  return *p;
}

void DecisionCertifier::beam_box(std::size_t step, std::uint16_t beam, double radius, double& lo,
                                 double& hi) const {
  const double o = trace_.observation(step)[beam];
  if (!(radius > 0)) {
    lo = hi = o;
    return;
  }
  // Rounded outward at every operation, so the box holds every reading within radius metres.
  const double delta = std::nextafter(radius / trace_.config.reading_range(), kRobustnessInf);
  lo = std::max(0.0, std::nextafter(o - delta, -kRobustnessInf));
  hi = std::min(1.0, std::nextafter(o + delta, kRobustnessInf));
}

bool DecisionCertifier::provable(std::size_t step, double radius, std::uint32_t* team,
                                 std::uint32_t* edge) {
  const auto observation = trace_.observation(step);
  std::copy(observation.begin(), observation.end(), lo_.begin());
  std::copy(observation.begin(), observation.end(), hi_.begin());
  for (const ProgramRun& run : trace_.programs(step))
    for (const BeamRead& read : trace_.read_values(run))
      beam_box(step, read.beam, radius, lo_[read.beam], hi_[read.beam]);
  if (++now_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    now_ = 1;
  }
  auto bid = [&](std::uint32_t program) -> const BidInterval& {
    if (stamp_[program] != now_) {
      stamp_[program] = now_;
      program_bounds_[program] = bounds(program)(lo_.data(), hi_.data(), registers_);
    }
    return program_bounds_[program];
  };
  for (const TeamVisit& visit : trace_.path(step)) {
    const auto edges = trace_.edges(visit);
    if (edges.size() < 2) continue;
    const double winner_lo = bid(edges[visit.winner].program).ranked_lo();
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
      if (e == visit.winner) continue;
      const double other_hi = bid(edges[e].program).ranked_hi();
      // Ties go to the last edge: an earlier edge may equal the winner, a later one may not.
      const bool kept = e < visit.winner ? winner_lo >= other_hi : winner_lo > other_hi;
      if (!kept) {
        if (team) *team = visit.team;
        if (edge) *edge = e;
        return false;
      }
    }
  }
  return true;
}

CertifiedRadius DecisionCertifier::certify(std::size_t step) {
  CertifiedRadius c;
  c.step = static_cast<std::uint32_t>(step);
  c.read_beams = static_cast<std::uint32_t>(trace_.read_beams(step).size());
  auto test = [&](double r) {
    ++c.evaluations;
    return provable(step, r, &c.limiting_team, &c.limiting_edge);
  };
  if (!test(0.0)) {
    c.recorded_proven = false;
    c.limited = true;
    return c;
  }
  if (test(trace_.config.reading_range())) {
    c.radius = kRobustnessInf;  // every reading in [0, range]: any perturbation, once clipped
    return c;
  }
  // Positive doubles are ordered as their bit patterns: bisect those, so the search ends at
  // adjacent doubles (provable at lo, not at hi) in at most 64 evaluations.
  std::uint64_t lo = 0, hi = std::bit_cast<std::uint64_t>(trace_.config.reading_range());
  std::uint32_t team = c.limiting_team, edge = c.limiting_edge;
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    std::uint32_t t = 0, e = 0;
    ++c.evaluations;
    if (provable(step, std::bit_cast<double>(mid), &t, &e)) {
      lo = mid;
    } else {
      hi = mid;
      team = t;
      edge = e;
    }
  }
  c.radius = std::bit_cast<double>(lo);
  c.limited = true;
  c.limiting_team = team;
  c.limiting_edge = edge;
  return c;
}

RobustnessSummary certify_episode(const tpg::Agent& agent, const EpisodeTrace& trace,
                                  std::size_t count) {
  RobustnessSummary s;
  DecisionCertifier certifier(agent, trace);
  std::vector<double> radii;
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    s.steps.push_back(certifier.certify(k));
    radii.push_back(s.steps.back().radius);
  }
  s.radius = summarise(radii);
  std::vector<std::uint32_t> order(s.steps.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return s.steps[a].radius < s.steps[b].radius;
  });
  if (order.size() > count) order.resize(count);
  s.least_robust = std::move(order);
  return s;
}

ojson certified_radius_json(const CertifiedRadius& r) {
  ojson j{{"radius", json_double<ojson>(r.radius)}, {"limited", r.limited}};
  j["limiting_team"] = r.limited ? ojson(r.limiting_team) : ojson(nullptr);
  j["limiting_edge"] = r.limited ? ojson(r.limiting_edge) : ojson(nullptr);
  j["read_beams"] = r.read_beams;
  j["recorded_proven"] = r.recorded_proven;
  j["evaluations"] = r.evaluations;
  return j;
}

ojson robustness_to_json(const EpisodeTrace& trace, const RobustnessSummary& s) {
  ojson j = document_header(kRobustnessFormatName, kRobustnessFormatVersion, trace.agent_hash);
  j["seed"] = trace.seed;
  j["root"] = trace.root;
  j["steps_taken"] = trace.steps.size();
  j["lidar_range"] = json_double<ojson>(trace.config.reading_range());
  j["statement"] = kCertifiedRadiusStatement;
  j["radius"] = distribution_to_json(s.radius);
  ojson least = ojson::array();
  for (std::uint32_t k : s.least_robust) {
    ojson row{{"step", k}};
    const ojson radius = certified_radius_json(s.steps[k]);
    for (const auto& [key, value] : radius.items()) row[key] = value;
    row["action"] = trace.steps[k].action_id;
    row["action_label"] = trace.steps[k].action_label;
    least.push_back(std::move(row));
  }
  j["least_robust"] = std::move(least);
  ojson radii = ojson::array();
  for (const CertifiedRadius& r : s.steps) radii.push_back(json_double<ojson>(r.radius));
  j["radii"] = std::move(radii);
  return j;
}

}  // namespace tpgx::explain
