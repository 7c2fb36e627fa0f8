#pragma once
// The left-right mirror of an environment, for the params key pMirrorEdge
// (core/tpg/evolution/edge_mirror.hpp).
#include <optional>

#include "core/env/env_config.hpp"
#include "core/tpg/evolution/edge_mirror.hpp"

namespace tpgx::train {

// The drone forest's mirror about its forward axis: beam i (at 360 i / n degrees from +x) plays
// the part of beam (n / 2 - i) mod n, in the previous scan's block too; heading h (counter-
// clockwise from forward, of nb_directions) that of (nb_directions - h) mod nb_directions at
// the same speed, so "left 0.3" mirrors "right 0.3" and forward and back stay. None for an odd
// number of beams, with sector minima (sectors are not symmetric about the forward beam), and
// for the corridor.
std::optional<tpg::EdgeMirror> environment_mirror(const env::EnvConfig& config);

}  // namespace tpgx::train
