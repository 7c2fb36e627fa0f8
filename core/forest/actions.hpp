#pragma once
// The discrete actions: nb_directions headings, counter-clockwise from forward (+y), each with
// nb_actions / nb_directions speeds. With the study's 40 and 4: index = 10 * direction + (k - 1),
// directions forward (+y), left (-x), backward (-y), right (+x), speed k / 10 * max_speed.
#include <string>

#include "core/forest/config.hpp"

namespace tpgx::forest {

struct ActionVelocity {
  double vx, vy;  // the commanded velocity, m/s
};

// Throws std::out_of_range naming the index when it lies outside [0, nb_actions).
void check_action(const ForestConfig& config, int action);

// Throws std::out_of_range for an index outside [0, nb_actions).
ActionVelocity action_velocity(const ForestConfig& config, int action);
// A readable label for reports: "fwd 0.6 m/s", "left 1.0 m/s"; headings off the axes read
// "45 deg 0.5 m/s". Throws std::out_of_range as action_velocity.
std::string action_label(const ForestConfig& config, int action);

}  // namespace tpgx::forest
