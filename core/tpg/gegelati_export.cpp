#include "core/tpg/gegelati_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/tpg/gegelati_dot.hpp"
#include "core/tpg/program_analysis.hpp"

namespace tpgx::tpg {
namespace {

constexpr const char* kHowToExport =
    "agents trained with \"evolution\": \"gegelati-1.4\" (docs/training.md) read no constants and "
    "have integer ones; --lossy writes the file anyway and counts what changes";

bool is_int32(double c) {
  return std::isfinite(c) && c == std::floor(c) &&
         c >= static_cast<double>(std::numeric_limits<std::int32_t>::min()) &&
         c <= static_cast<double>(std::numeric_limits<std::int32_t>::max());
}

std::string line_text(const Line& l) {
  return std::to_string(int(l.instruction)) + "|" + std::to_string(int(l.destination)) + "&" +
         std::to_string(int(l.operands[0].source)) + "|" + std::to_string(l.operands[0].location) +
         "#" + std::to_string(int(l.operands[1].source)) + "|" +
         std::to_string(l.operands[1].location);
}

int source_size(const Agent& a, std::uint8_t source) {
  return source == kRegisters   ? a.nb_registers
         : source == kConstants ? a.nb_constants
                                : a.observation_size;
}

// The programs as GEGELATI must receive them: what the engine runs, nothing GEGELATI cannot.
std::vector<Program> programs_for_gegelati(const Agent& a, const GegelatiExportOptions& options,
                                           GegelatiExportChanges& changes) {
  const std::vector<int> arity = instruction_arities(a);
  // GEGELATI's locations lie below its largest address space.
  const int largest = std::max({a.nb_registers, a.nb_constants, a.observation_size});
  std::vector<Program> out = a.programs;
  for (std::size_t p = 0; p < out.size(); ++p) {
    Program& prog = out[p];
    const ProgramAnalysis analysis = analyse_program(a, a.programs[p]);
    for (double& c : prog.constants) {
      if (is_int32(c)) continue;
      if (!options.lossy) {
        std::ostringstream m;
        m.precision(17);
        m << "program " << p << ": constant " << (&c - prog.constants.data()) << " is " << c
          << ", not a 32-bit integer (GEGELATI 1.4.0's constants are int32); " << kHowToExport;
        throw GegelatiExportError(m.str());
      }
      c = std::isfinite(c) ? std::clamp(std::round(c), -2147483648.0, 2147483647.0) : 0.0;
      ++changes.constants_rounded;
    }
    for (std::size_t i = 0; i < prog.lines.size(); ++i) {
      Line& l = prog.lines[i];
      for (int k = 0; k < 2; ++k) {
        Operand& op = l.operands[k];
        if (op.location >= largest) {
          op.location = static_cast<std::uint16_t>(op.location % source_size(a, op.source));
          ++changes.locations_reduced;
        }
        // A unary instruction never reads its second operand (GEGELATI neither).
        if (op.source != kConstants || k >= arity[l.instruction]) continue;
        if (!analysis.effective[i]) {
          op.source = kRegisters;  // an intron: no effect on the bid, whatever it reads
          ++changes.intron_constant_reads;
        } else if (!options.lossy) {
          throw GegelatiExportError(
              "program " + std::to_string(p) + ", line " + std::to_string(i) + " (" +
              a.instruction_names[l.instruction] + ", '" + line_text(a.programs[p].lines[i]) +
              "'): operand " + std::to_string(k) + " reads constant " +
              std::to_string(op.location % a.nb_constants) +
              ", which GEGELATI 1.4.0's double instructions cannot read (it divides by a "
              "constant address space of 0); " +
              kHowToExport);
        } else {
          op.source = kRegisters;
          ++changes.effective_constant_reads;
        }
      }
    }
  }
  return out;
}

std::string dot_text(const Agent& a, const std::vector<Program>& programs) {
  std::vector<char> has_incoming_team(a.teams.size(), 0), has_incoming_action(a.actions.size(), 0);
  for (const Team& t : a.teams)
    for (const Edge& e : t.edges)
      (e.destination.is_team() ? has_incoming_team : has_incoming_action)[e.destination.index] = 1;

  std::ostringstream out;
  out << "// File exported with GEGELATI v1.4.0\n"
      << "// On the 1970-01-01 00:00:00\n"  // fixed: the file must not vary between runs
      << "// With the File::TPGGraphDotExporter (written by tpg-explain)\n"
      << "digraph{\n"
      << "\tgraph[pad = \"0.212, 0.055\" bgcolor = lightgray]\n"
      << "\tnode[shape=circle style = filled label = \"\"]\n";
  for (std::size_t t = 0; t < a.teams.size(); ++t)
    out << "\t\tT" << t << " [fillcolor=\"" << (has_incoming_team[t] ? "#66ddff" : "#1199bb")
        << "\"]\n";
  std::map<std::pair<std::uint32_t, VertexRef>, std::uint32_t> printed;  // (program, dest) -> P
  std::uint32_t next_p = 0, next_a = 0;
  auto action_node = [&](std::uint32_t action) {
    out << "\t\tA" << next_a
        << " [fillcolor=\"#ff3366\" shape=box margin=0.03 width=0 height=0 label=\""
        << a.actions[action].id << "\"]\n";
    return next_a++;
  };
  for (std::size_t t = 0; t < a.teams.size(); ++t) {
    for (const Edge& e : a.teams[t].edges) {
      // The format cannot say where a short-form edge leads when its program is shared by edges
      // with different destinations: such a program is written once per destination.
      const auto key = std::make_pair(e.program, e.destination);
      if (auto it = printed.find(key); it != printed.end()) {
        out << "\t\tT" << t << " -> P" << it->second << "\n";
        continue;
      }
      const std::uint32_t p = next_p++;
      printed[key] = p;
      const Program& prog = programs[e.program];
      out << "\t\tP" << p << " [fillcolor=\"#cccccc\" shape=point] //";
      for (double c : prog.constants) out << static_cast<long long>(c) << "|";
      out << "\n\t\tI" << p << " [shape=box style=invis label=\"";
      for (const Line& l : prog.lines) out << line_text(l) << "&#92;n";
      out << "\"]\n\t\tP" << p << " -> I" << p << "[style=invis]\n";
      if (e.destination.is_team()) {
        out << "\t\tT" << t << " -> P" << p << " -> T" << e.destination.index << "\n";
      } else {
        const std::uint32_t an = action_node(e.destination.index);
        out << "\t\tT" << t << " -> P" << p << " -> A" << an << "\n";
      }
    }
  }
  std::vector<std::uint32_t> root_actions;
  for (std::uint32_t i = 0; i < a.actions.size(); ++i)
    if (!has_incoming_action[i]) root_actions.push_back(action_node(i));
  out << "\t\t{ rank= same";
  for (std::size_t t = 0; t < a.teams.size(); ++t)
    if (!has_incoming_team[t]) out << " T" << t;
  for (std::uint32_t an : root_actions) out << " A" << an;
  out << " }\n}\n";
  return out.str();
}

// The effective lines as the engine runs them: instruction, destination, and each read operand
// with its location reduced modulo its source's size.
std::vector<std::array<int, 6>> effective_code(const Agent& a, const Program& prog) {
  const ProgramAnalysis analysis = analyse_program(a, prog);
  const std::vector<int> arity = instruction_arities(a);
  std::vector<std::array<int, 6>> code;
  for (std::size_t i = 0; i < prog.lines.size(); ++i) {
    if (!analysis.effective[i]) continue;
    const Line& l = prog.lines[i];
    std::array<int, 6> c{l.instruction, l.destination, -1, -1, -1, -1};
    for (int k = 0; k < arity[l.instruction]; ++k) {
      c[2 + 2 * k] = l.operands[k].source;
      c[3 + 2 * k] = l.operands[k].location % source_size(a, l.operands[k].source);
    }
    code.push_back(c);
  }
  return code;
}

// Imports `text` back and checks that every edge leads where it led and runs the same effective
// lines: then every decision of every root is the same, on every observation.
// `exact`: the written programs must also run the agent's own effective lines.
void check_round_trip(const Agent& a, const std::vector<Program>& programs, const std::string& text,
                      bool exact) {
  GegelatiImportOptions o;
  o.nb_registers = a.nb_registers;
  o.nb_constants = a.nb_constants;
  o.observation_size = a.observation_size;
  const Agent back = import_gegelati_dot_text(text, "the exported file", o);
  auto fail = [](const std::string& what) {
    throw std::logic_error("GEGELATI export is not exact (a bug): " + what);
  };
  if (back.teams.size() != a.teams.size()) fail("team count");
  Agent with_programs = a;
  with_programs.programs = programs;
  for (std::size_t t = 0; t < a.teams.size(); ++t) {
    const auto& ours = a.teams[t].edges;
    const auto& theirs = back.teams[t].edges;
    if (ours.size() != theirs.size()) fail("team " + std::to_string(t) + " edge count");
    for (std::size_t e = 0; e < ours.size(); ++e) {
      const VertexRef d = ours[e].destination, d2 = theirs[e].destination;
      const bool same_dest =
          d.is_team() == d2.is_team() &&
          (d.is_team() ? d.index == d2.index : a.actions[d.index].id == back.actions[d2.index].id);
      if (!same_dest) fail("team " + std::to_string(t) + " edge " + std::to_string(e) + " dest");
      const auto written = effective_code(with_programs, programs[ours[e].program]);
      if (written != effective_code(back, back.programs[theirs[e].program]) ||
          (exact && written != effective_code(a, a.programs[ours[e].program])))
        fail("team " + std::to_string(t) + " edge " + std::to_string(e) + " program");
    }
  }
}

}  // namespace

GegelatiExport export_gegelati_dot(const Agent& a, const GegelatiExportOptions& options) {
  if (a.instruction_names.size() > study_instruction_names().size() ||
      !std::equal(a.instruction_names.begin(), a.instruction_names.end(),
                  study_instruction_names().begin())) {
    std::string names;
    for (const std::string& n : a.instruction_names) names += (names.empty() ? "" : ", ") + n;
    throw GegelatiExportError(
        "GEGELATI export needs the study's instruction set in its order (minus, add, mult, div, "
        "max, exp, ln, cos, sin, tan, relu, or a prefix of it); this agent's is: " +
        names);
  }
  GegelatiExport result;
  const std::vector<Program> programs = programs_for_gegelati(a, options, result.changes);
  result.text = dot_text(a, programs);
  check_round_trip(a, programs, result.text, result.changes.exact());
  return result;
}

}  // namespace tpgx::tpg
