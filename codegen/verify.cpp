#include "codegen/verify.hpp"

#include <sstream>
#include <stdexcept>

#include "codegen/toolchain.hpp"
#include "core/tpg/agent_file.hpp"
#include "core/util/atomic_file.hpp"
#include "explain/episode.hpp"
#include "explain/trace.hpp"

namespace tpgx::codegen {

namespace {

// Records the teams a decision visits.
struct PathRecorder : tpg::NullObserver {
  std::vector<int>* path;
  void on_team(std::uint32_t team) { path->push_back(static_cast<int>(team)); }
};

std::string path_text(const std::vector<int>& path, std::uint32_t agent_teams) {
  std::string s;
  for (int id : path) {
    const bool team = id < static_cast<int>(agent_teams);
    if (!s.empty()) s += ' ';
    s += team ? 'T' : 'A';
    s += std::to_string(team ? id : id - static_cast<int>(agent_teams));
  }
  return s;
}

std::string csv_text(const ObservationTable& table) {
  std::string s;
  s.reserve(table.values.size() * 20);
  for (std::size_t i = 0; i < table.rows(); ++i) {
    for (std::size_t j = 0; j < table.width; ++j) {
      if (j) s += ',';
      s += format_double(table.row(i)[j]);
    }
    s += '\n';
  }
  return s;
}

}  // namespace

PathDecision engine_path_decision(const tpg::CompiledAgent& agent, tpg::DecisionState& state,
                                  tpg::VertexRef root, const double* observation) {
  PathDecision d;
  PathRecorder recorder;
  recorder.path = &d.path;
  const tpg::Decision decision = tpg::decide(agent, state, root, observation, recorder);
  d.action = decision.action_id;
  d.path.push_back(static_cast<int>(agent.teams.size() + decision.action_vertex));
  return d;
}

std::vector<ReplayRow> parse_replay_output(const std::string& text, std::uint32_t agent_teams) {
  std::vector<ReplayRow> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::istringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (cells.size() != 3 && cells.size() != 5)
      throw std::runtime_error("unexpected replay output line: " + line);
    ReplayRow r;
    r.root = static_cast<std::uint32_t>(std::stoul(cells[0]));
    r.observation = static_cast<std::uint32_t>(std::stoul(cells[1]));
    r.action = std::stoi(cells[2]);
    if (cells.size() == 5) {
      std::istringstream names(cells[4]);
      std::string name;
      while (names >> name) {
        const int index = std::stoi(name.substr(1));
        r.path.push_back(name[0] == 'T' ? index : static_cast<int>(agent_teams) + index);
      }
      if (r.path.size() != std::stoul(cells[3]))
        throw std::runtime_error("replay path length disagrees with its path: " + line);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

Verification verify_library(const GeneratedLibrary& lib, const tpg::Agent& reference,
                            const std::vector<std::uint32_t>& reference_roots,
                            const tpg::Agent& generated_from,
                            const std::function<ObservationTable(std::size_t root)>& observations,
                            const std::string& cc) {
  if (reference_roots.size() != lib.root_vertices.size())
    throw std::runtime_error("verification: one reference root per emitted root is needed");
  ScratchDir dir("codegen-verify");
  write_library_files(lib, dir.path());
  const auto exe = build_replay(lib, dir.path(), cc);
  Verification v;
  v.compiler = compiler_version(cc);
  v.roots = lib.root_vertices.size();
  v.paths_compared = lib.options.path && lib.options.precision == Precision::kDouble;
  const tpg::CompiledAgent decides = tpg::compile_agent(reference);
  const tpg::CompiledAgent walks = tpg::compile_agent(generated_from);
  tpg::DecisionState decides_state(decides), walks_state(walks);
  const auto note = [&v](const std::string& what) {
    if (v.first_difference.empty()) v.first_difference = what;
  };
  for (std::size_t k = 0; k < lib.root_vertices.size(); ++k) {
    const ObservationTable table = observations(k);
    const std::filesystem::path csv = dir.path() / "observations.csv";
    write_file_atomic(csv, csv_text(table));
    const ProcessResult run = run_process({exe.string(), std::to_string(k)}, csv);
    if (run.exit_status != 0)
      throw std::runtime_error("the replay tool failed (status " + std::to_string(run.exit_status) +
                               "): " + run.err);
    const std::vector<ReplayRow> rows = parse_replay_output(run.out, lib.agent_teams);
    if (rows.size() != table.rows())
      throw std::runtime_error("the replay tool printed " + std::to_string(rows.size()) +
                               " decisions for " + std::to_string(table.rows()) + " observations");
    const tpg::VertexRef reference_root = reference.roots.at(reference_roots[k]);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const ReplayRow& row = rows[i];
      const std::string where = "root " + std::to_string(k) + ", observation " + std::to_string(i);
      if (row.root != k || row.observation != i)
        throw std::runtime_error("the replay tool's rows are out of order at " + where);
      ++v.decisions;
      const tpg::Decision d = tpg::decide(decides, decides_state, reference_root, table.row(i));
      if (row.action != d.action_id) {
        ++v.action_differences;
        note(where + ": C chose action " + std::to_string(row.action) + ", the engine " +
             std::to_string(d.action_id));
      }
      if (!v.paths_compared) continue;
      const PathDecision p =
          engine_path_decision(walks, walks_state, lib.root_vertices[k], table.row(i));
      if (row.path != p.path) {
        ++v.path_differences;
        note(where + ": C path " + path_text(row.path, lib.agent_teams) + ", the engine's " +
             path_text(p.path, lib.agent_teams));
      }
    }
  }
  return v;
}

ObservationTable episode_observations(const tpg::Agent& reference,
                                      const forest::ForestConfig& config, SeedRange seeds,
                                      std::uint32_t root) {
  explain::check_agent_fits(reference, config);
  const tpg::CompiledAgent compiled = tpg::compile_agent(reference);
  const std::string hash = tpg::agent_hash(reference);
  ObservationTable table;
  table.width = static_cast<std::size_t>(reference.observation_size);
  explain::EpisodeTrace trace;
  for (std::uint64_t seed = seeds.first;; ++seed) {
    explain::trace_episode_into(trace, reference, compiled, hash, config, seed, root);
    table.values.insert(table.values.end(), trace.observations.begin(), trace.observations.end());
    if (seed == seeds.last) break;
  }
  return table;
}

}  // namespace tpgx::codegen
