#pragma once
// Certified robustness of recorded decisions: the largest LiDAR perturbation radius r (metres,
// L-infinity over the beams a decision read) for which sound interval bounds prove that every
// recorded winner keeps winning, so neither the path nor the action can change for any
// observation within r of the recorded one (docs/explain.md, "Certified robustness").
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "core/tpg/agent.hpp"
#include "explain/interval_bounds.hpp"
#include "explain/stats.hpp"
#include "explain/trace.hpp"

namespace tpgx::explain {

struct CertifiedRadius {
  std::uint32_t step = 0;
  // Metres. +inf when the bounds prove the decision for every reading of the read beams in
  // [0, range] (also for a decision that reads no beam); 0 when nothing larger is provable.
  double radius = 0;
  // Where the proof fails just above `radius` (the adjacent larger double): the first team of
  // the path, and the edge whose upper bound reaches the recorded winner's lower bound.
  std::uint32_t limiting_team = 0, limiting_edge = 0;
  bool limited = false;           // false when radius is +inf
  bool recorded_proven = true;    // the bounds reproduce the recorded decision at r = 0
  std::uint32_t evaluations = 0;  // bound evaluations of the bisection
  std::uint32_t read_beams = 0;   // how many beams the decision read
};

// Certifies the decisions of one trace. The agent must be the trace's (the caller checks the
// hash); programs are prepared for interval evaluation once, when a step first needs them.
class DecisionCertifier {
 public:
  DecisionCertifier(const tpg::Agent& agent, const EpisodeTrace& trace);
  ~DecisionCertifier();
  DecisionCertifier(const DecisionCertifier&) = delete;
  DecisionCertifier& operator=(const DecisionCertifier&) = delete;

  // True when the bounds prove step `step`'s path for every observation whose read beams lie
  // within `radius` metres of the recorded values (clipped to [0, range]; the box is widened by
  // one ulp each side, so rounding of r / range cannot leave a point out). Monotone in radius:
  // the boxes are nested and interval arithmetic is inclusion-isotone. On failure, `team` and
  // `edge` (when given) name the first team of the path where the proof fails and the edge.
  bool provable(std::size_t step, double radius, std::uint32_t* team = nullptr,
                std::uint32_t* edge = nullptr);
  // The box of `provable` for one beam: [lo, hi] in observation units.
  void beam_box(std::size_t step, std::uint16_t beam, double radius, double& lo, double& hi) const;

  // The largest provable radius, by bisection over the doubles of [0, range] down to adjacent
  // doubles: `radius` is provable and the next double above it is not.
  CertifiedRadius certify(std::size_t step);

 private:
  const ProgramBounds& bounds(std::uint32_t program);

  const tpg::Agent& agent_;
  const EpisodeTrace& trace_;
  std::vector<std::unique_ptr<ProgramBounds>> prepared_;  // per program, made on first use
  std::vector<double> lo_, hi_;                           // the box, per beam
  std::vector<BidInterval> registers_, program_bounds_;
  std::vector<std::uint32_t> stamp_;  // per program: the evaluation its bound belongs to
  std::uint32_t now_ = 0;
};

struct RobustnessSummary {
  std::vector<CertifiedRadius> steps;       // one per step of the trace, in order
  Distribution radius;                      // of the radii (+inf counted as infinite)
  std::vector<std::uint32_t> least_robust;  // steps by radius, smallest first (ties: earlier)
};

// Every step of the trace; `least_robust` keeps the `count` smallest.
RobustnessSummary certify_episode(const tpg::Agent& agent, const EpisodeTrace& trace,
                                  std::size_t count = 10);

// {"radius" (m, "inf"), "limited", "limiting_team", "limiting_edge", "read_beams",
//  "recorded_proven", "evaluations"} of one decision.
nlohmann::ordered_json certified_radius_json(const CertifiedRadius& r);
inline constexpr const char* kRobustnessFormatName = "tpg-explain-robustness";
inline constexpr int kRobustnessFormatVersion = 1;
// The robustness document of a trace (docs/trace-format.md, "Robustness document").
nlohmann::ordered_json robustness_to_json(const EpisodeTrace& trace, const RobustnessSummary& s);

// What the certified radius means, in one sentence (reports print it).
extern const char* const kCertifiedRadiusStatement;

}  // namespace tpgx::explain
