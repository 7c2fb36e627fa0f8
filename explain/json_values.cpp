#include "explain/json_values.hpp"

namespace tpgx::explain {

nlohmann::ordered_json document_header(const char* format, int version,
                                       const std::string& agent_hash) {
  nlohmann::ordered_json j;
  j["format"] = format;
  j["version"] = version;
  j["agent_hash"] = agent_hash;
  return j;
}

nlohmann::ordered_json uav_state_json(double time, double x, double y, double vx, double vy) {
  using ojson = nlohmann::ordered_json;
  return ojson{{"time", json_double<ojson>(time)},
               {"x", json_double<ojson>(x)},
               {"y", json_double<ojson>(y)},
               {"vx", json_double<ojson>(vx)},
               {"vy", json_double<ojson>(vy)}};
}

}  // namespace tpgx::explain
