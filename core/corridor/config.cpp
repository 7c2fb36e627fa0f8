#include "core/corridor/config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/util/json_config.hpp"

namespace tpgx::corridor {

CorridorConfig corridor_config_from_json(const nlohmann::json& json, const std::string& origin) {
  CorridorConfig c;
  JsonFields f(json, origin);
  std::string kind;
  f.read("kind", kind);
  if (kind != kCorridorKind) f.fail("kind", "expected \"corridor\", got \"" + kind + "\"");
  f.read("version", c.version, 1, 1);
  f.read("width", c.width, 0.1, 100);
  f.read("length", c.length, 0.1, 1000);
  f.read("n_pillars", c.n_pillars, 0, 100);
  f.read("pillar_radius", c.pillar_radius, 0.01, 100);
  f.read("agent_radius", c.agent_radius, 0.001, 100);
  f.read("n_beams", c.n_beams, 1, 360);
  f.read("beam_range", c.beam_range, 0.01, 1000);
  f.read("nb_actions", c.nb_actions, 1, 360);
  f.read("step_length", c.step_length, 0.001, 100);
  f.read("sim_step", c.sim_step, 1e-6, 10);
  f.read("max_steps", c.max_steps, 1, 1'000'000);
  f.reject_unknown();
  // The agent starts at (0, 0): it must fit between the walls, and a pillar must leave room.
  if (!(2 * c.agent_radius < c.width))
    f.fail("agent_radius", "the agent (2 * agent_radius) must be narrower than the corridor");
  if (c.n_pillars > 0 && !(2 * c.pillar_radius < c.width))
    f.fail("pillar_radius", "a pillar (2 * pillar_radius) must be narrower than the corridor");
  return c;
}

nlohmann::json corridor_config_to_json(const CorridorConfig& c) {
  return {{"kind", kCorridorKind},
          {"version", c.version},
          {"width", c.width},
          {"length", c.length},
          {"n_pillars", c.n_pillars},
          {"pillar_radius", c.pillar_radius},
          {"agent_radius", c.agent_radius},
          {"n_beams", c.n_beams},
          {"beam_range", c.beam_range},
          {"nb_actions", c.nb_actions},
          {"step_length", c.step_length},
          {"sim_step", c.sim_step},
          {"max_steps", c.max_steps}};
}

double action_heading(const CorridorConfig& c, int action) {
  if (action < 0 || action >= c.nb_actions)
    throw std::out_of_range("corridor action " + std::to_string(action) + " outside [0, " +
                            std::to_string(c.nb_actions) + ")");
  if (c.nb_actions == 1) return M_PI / 2;
  return M_PI * action / (c.nb_actions - 1);
}

std::string action_label(const CorridorConfig& c, int action) {
  const long degrees = std::lround(action_heading(c, action) * 180 / M_PI) - 90;
  if (degrees == 0) return "fwd";
  return (degrees > 0 ? "left " : "right ") + std::to_string(std::labs(degrees)) + " deg";
}

}  // namespace tpgx::corridor
