#pragma once
// Small deterministic agents built in code, for tests and benchmarks that must run without any
// trained agent or fixture file.
#include <cstdint>

#include "core/tpg/agent.hpp"

namespace tpgx::testkit {

struct RandomAgentOptions {
  int teams = 6;            // team i points only to teams j > i (acyclic); team 0 is a root
  int action_vertices = 8;  // distinct action ids drawn from [0, env_actions)
  int min_edges = 2, max_edges = 4;
  int max_lines = 10;           // lines per program, 1..max_lines
  double shared_program = 0.2;  // probability that an edge reuses an existing program
  int observation_size = 72;
  int env_actions = 40;
  // Draw from every instruction the engine knows (min too), not only the study's 11.
  bool every_instruction = false;
};

// A valid random agent (study instruction set unless options.every_instruction, 16 registers,
// 5 constants), a pure function of `seed`. Its bids include NaN and infinities, as real agents' do.
tpg::Agent make_random_agent(std::uint64_t seed, const RandomAgentOptions& options = {});

// A two-team agent for long episodes: it creeps forward at 0.1 m/s while the forward beam
// (beam 18) sees nothing within half the range, backs off at 0.1 m/s otherwise, and side-steps
// through a second team when the front-left beams see a tree. Study forest only (72 beams,
// 40 actions).
tpg::Agent make_cautious_agent();

}  // namespace tpgx::testkit
