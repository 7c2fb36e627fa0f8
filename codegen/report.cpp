#include "codegen/report.hpp"

#include <sstream>

#include "explain/episode.hpp"

namespace tpgx::codegen {

namespace {

using Json = nlohmann::ordered_json;

Json size_json(const explain::AgentSize& s) {
  return {{"teams", s.teams},
          {"edges", s.edges},
          {"programs", s.programs},
          {"lines", s.lines},
          {"effective_lines", s.effective_lines}};
}

struct Removal {
  std::size_t teams, edges, programs, effective_lines;
};
Removal removal(const PreparedAgent& p) {
  return {p.reached.teams - p.reached_pruned.teams, p.reached.edges - p.reached_pruned.edges,
          p.reached.programs - p.reached_pruned.programs,
          p.reached.effective_lines - p.reached_pruned.effective_lines};
}

// Bytes of the decision function's own variables: bids, the winner, the path count, and the
// remembered bids and their flags.
std::size_t locals_bytes(const GeneratedLibrary& lib) {
  const std::size_t value = lib.options.precision == Precision::kDouble ? 8 : 4;
  return 2 * value + 2 * sizeof(int) + lib.shape.remembered_programs * value +
         lib.shape.memoized_programs * sizeof(int);
}

}  // namespace

Json codegen_report_json(const CodegenReport& r) {
  const GeneratedLibrary& lib = *r.library;
  const LibraryShape& s = lib.shape;
  Json doc;
  doc["format"] = "tpg-explain-codegen-report";
  doc["version"] = 1;
  doc["source_agent_hash"] = r.source_agent_hash;
  doc["generated_from_hash"] = lib.options.agent_hash;
  doc["prefix"] = lib.options.prefix;
  doc["precision"] = std::string(c_type(lib.options.precision));
  doc["all_roots"] = lib.options.all_roots;
  doc["path"] = lib.options.path;
  Json roots = Json::array();
  for (std::size_t k = 0; k < lib.root_vertices.size(); ++k)
    roots.push_back({{"root_index", k},
                     {"agent_root", lib.options.roots[k]},
                     {"vertex", explain::vertex_name(lib.root_vertices[k])}});
  doc["roots"] = roots;
  Json files = Json::array();
  for (const GeneratedFile& f : lib.files) files.push_back(f.name);
  doc["files"] = files;
  doc["written"] = {{"teams", s.teams},
                    {"edges", s.edges},
                    {"programs", s.programs},
                    {"program_functions", s.program_functions},
                    {"constant_programs", s.constant_programs},
                    {"unneeded_programs", s.unneeded_programs},
                    {"memoized_programs", s.memoized_programs},
                    {"lines", s.lines},
                    {"effective_lines", s.effective_lines},
                    {"intron_lines_left_out", s.lines - s.effective_lines},
                    {"operations", s.operations},
                    {"libm_calls", s.libm_calls},
                    {"max_path", s.max_path}};
  const Removal gone = removal(*r.prepared);
  doc["prune_exact"] = {{"applied", r.prepared->pruned},
                        {"reached", size_json(r.prepared->reached)},
                        {"after", size_json(r.prepared->reached_pruned)},
                        {"removes",
                         {{"teams", gone.teams},
                          {"edges", gone.edges},
                          {"programs", gone.programs},
                          {"effective_lines", gone.effective_lines}}}};
  doc["worst_case"] = {{"exact", r.worst.exact},
                       {"paths", r.worst.paths},
                       {"teams", r.worst.worst.teams},
                       {"programs", r.worst.worst.programs},
                       {"arithmetic_lines", r.worst.worst.arithmetic_lines},
                       {"libm_calls", r.worst.worst.libm_calls}};
  doc["scratch"] = {{"locals_bytes", locals_bytes(lib)},
                    {"path_buffer_bytes", lib.options.path ? s.max_path * sizeof(int) : 0}};
  if (r.cortex_m4) {
    const CortexM4Build& m = *r.cortex_m4;
    Json j = {{"compiler", m.compiler}, {"version", m.version}, {"flags", m.flags},
              {"text", m.text},         {"rodata", m.rodata},   {"data", m.data},
              {"bss", m.bss},           {"stack", m.stack}};
    j["linked_code"] = m.linked_code ? Json(*m.linked_code) : Json(nullptr);
    j["linked_data"] = m.linked_data ? Json(*m.linked_data) : Json(nullptr);
    doc["cortex_m4"] = j;
  } else {
    doc["cortex_m4"] = nullptr;
  }
  if (r.verification) {
    const Verification& v = *r.verification;
    doc["verification"] = {{"on", r.verified_on},
                           {"compiler", v.compiler},
                           {"roots", v.roots},
                           {"decisions", v.decisions},
                           {"action_differences", v.action_differences},
                           {"path_differences", v.path_differences},
                           {"paths_compared", v.paths_compared},
                           {"identical", v.identical()},
                           {"first_difference", v.first_difference}};
  } else {
    doc["verification"] = nullptr;
  }
  return doc;
}

std::string codegen_report_text(const CodegenReport& r) {
  const GeneratedLibrary& lib = *r.library;
  const LibraryShape& s = lib.shape;
  std::ostringstream out;
  out << "wrote";
  for (const GeneratedFile& f : lib.files) out << " " << f.name;
  out << "\n  " << lib.root_vertices.size()
      << (lib.root_vertices.size() == 1 ? " root, " : " roots, ") << s.teams << " teams, "
      << s.edges << " edges, " << s.programs << " programs (" << s.program_functions
      << " as C functions, " << s.constant_programs << " with bids known here, "
      << s.unneeded_programs << " never needed, " << s.memoized_programs
      << " remembered along a path), " << s.effective_lines << " effective lines ("
      << s.lines - s.effective_lines << " intron lines left out), " << s.operations
      << " computed at run time (" << s.libm_calls << " libm calls)\n";
  const Removal gone = removal(*r.prepared);
  out << "  the exact tier of prune " << (r.prepared->pruned ? "removed " : "would remove ")
      << gone.teams << " teams, " << gone.edges << " edges, " << gone.programs << " programs, "
      << gone.effective_lines << " effective lines"
      << (r.prepared->pruned ? " (--prune exact)" : " (use --prune exact)") << "\n";
  out << "worst case of one decision (" << (r.worst.exact ? "every one of " : "bound over ")
      << r.worst.paths << " paths): " << r.worst.worst.teams << " teams, " << r.worst.worst.programs
      << " programs, " << r.worst.worst.arithmetic_lines << " arithmetic lines, "
      << r.worst.worst.libm_calls << " libm calls; " << locals_bytes(lib) << " bytes of locals\n";
  if (r.cortex_m4) {
    const CortexM4Build& m = *r.cortex_m4;
    out << "Cortex-M4 (" << m.version << ";";
    for (const std::string& f : m.flags) out << " " << f;
    out << "): " << m.text << " bytes of code, " << m.rodata << " rodata, " << m.data << " data, "
        << m.bss << " bss, " << m.stack << " bytes of stack (libm's excluded)";
    if (m.linked_code)
      out << "; a firmware grows by " << *m.linked_code << " bytes of code and " << *m.linked_data
          << " of data with libm";
    out << "\n";
  } else {
    out << "Cortex-M4: " << r.cortex_m4_compiler << " not found, no sizes\n";
  }
  if (r.verification) {
    const Verification& v = *r.verification;
    out << "verification on " << r.verified_on << " (" << v.compiler << "): " << v.decisions
        << " decisions from " << v.roots << (v.roots == 1 ? " root: " : " roots: ");
    if (lib.options.precision == Precision::kFloat) {
      out << v.action_differences << " chose another action than the double engine (single "
          << "precision: measured, not guaranteed)";
      if (!v.first_difference.empty()) out << "; first: " << v.first_difference;
      out << "\n";
    } else if (v.identical()) {
      out << "identical " << (v.paths_compared ? "actions and paths" : "actions") << "\n";
    } else {
      out << v.action_differences << " different actions";
      if (v.paths_compared) out << ", " << v.path_differences << " different paths";
      out << "; first: " << v.first_difference << "\n";
    }
  }
  return out.str();
}

}  // namespace tpgx::codegen
