#include "tests/tpg/extra_opcode/fingerprints.hpp"

#include <sstream>
#include <vector>

#include "core/tpg/agent_file.hpp"
#include "core/tpg/compiled_agent.hpp"
#include "core/tpg/decision.hpp"
#include "core/tpg/evolution/archive.hpp"
#include "core/tpg/evolution/params.hpp"
#include "core/tpg/evolution/population.hpp"
#include "core/util/rng.hpp"
#include "core/util/sha256.hpp"

namespace tpgx::tpg {

std::string engine_fingerprints(const std::string& source_dir) {
  std::ostringstream out;
  for (const char* name : {"static50", "static100", "dynamic"}) {
    const Agent agent = load_agent(source_dir + "/examples/agents/" + name + ".json");
    const CompiledAgent compiled = compile_agent(agent);
    DecisionState state(compiled);
    Rng rng(17);
    std::string actions;
    std::vector<double> obs(static_cast<std::size_t>(agent.observation_size));
    for (int k = 0; k < 300; ++k) {
      for (double& v : obs) v = rng.uniform01() * 3.0;
      actions +=
          std::to_string(decide(compiled, state, agent.roots[0], obs.data()).action_id) + ",";
    }
    out << name << " hash " << agent_hash(agent) << " file " << sha256_hex(agent_file_text(agent))
        << " decisions " << sha256_hex(actions) << "\n";
  }
  for (const char* params_file : {"study_best.json", "study_best_gegelati.json"}) {
    TrainParams params = load_train_params(source_dir + "/examples/params/" + params_file);
    params.tpg.nbRoots = 30;
    std::vector<std::string> labels;
    for (int a = 0; a < 40; ++a)
      labels.push_back(std::to_string(a));  // (no "a" + to_string: GCC 12 -Wrestrict)
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      Rng rng(seed);
      Population pop = initial_population(params, labels, 72, rng);
      out << params_file << " seed " << seed << " initial " << sha256_hex(pop.to_json().dump());
      const Archive archive(static_cast<std::size_t>(params.archiveSize));
      for (int round = 0; round < 3; ++round) {
        populate(pop, params, archive, rng);
        out << " round" << round << " " << sha256_hex(pop.to_json().dump());
      }
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace tpgx::tpg
