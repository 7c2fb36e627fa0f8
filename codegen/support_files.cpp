#include "codegen/support_files.hpp"

#include <sstream>

namespace tpgx::codegen {

namespace {

std::string joined(const char* const* flags, std::size_t count) {
  std::string s;
  for (std::size_t i = 0; i < count; ++i) {
    if (i) s += ' ';
    s += flags[i];
  }
  return s;
}

std::string replay_source(const GeneratedLibrary& lib) {
  const CodegenOptions& o = lib.options;
  const std::string& p = o.prefix;
  const std::string P = macro_prefix(p);
  const bool single = o.precision == Precision::kFloat;
  std::ostringstream s;
  s << "/* " << p << "_replay.c: a host tool around " << p
    << ".c (it uses stdio and malloc, the library does not).\n"
       "   Reads observations as CSV on standard input, one per line, "
    << P
    << "_OBSERVATION_SIZE values each\n"
       "   (nan, inf, -inf allowed), and prints, root by root (or only the root given as the\n"
       "   argument): root_index,obs_index,action_id";
  if (o.path) s << ",path_length,path (path: vertex names T<t> and A<a>)";
  s << ".\n   Without the path this is the output of `tpg-explain act --all-roots`. */\n";
  s << "#include <stdio.h>\n#include <stdlib.h>\n\n#include \"" << p << ".h\"\n\n";
  s << "#define N " << P << "_OBSERVATION_SIZE\n";
  s << "#define ROOTS " << (o.all_roots ? P + "_NUM_ROOTS" : std::string("1")) << "\n\n";
  s << R"(/* Reads one cell into *value; returns the character that ended it (',', '\n' or EOF), or -2
   when the cell is not a number. *empty tells whether the cell held anything. */
static int read_cell(double* value, int* empty) {
  char token[64];
  int length = 0, c;
  while ((c = getchar()) != EOF && c != ',' && c != '\n') {
    if (c == '\r' || c == ' ' || c == '\t') continue;
    if (length + 1 >= (int)sizeof token) return -2;
    token[length++] = (char)c;
  }
  token[length] = '\0';
  *empty = length == 0;
  if (length > 0) {
    char* end;
    *value = strtod(token, &end);
    if (*end != '\0') return -2;
  }
  return c;
}

int main(int argc, char** argv) {
  double* rows = NULL;
  unsigned long count = 0, capacity = 0, line = 0, i;
  int first = 0, last = ROOTS - 1, r;
  if (argc > 2) {
    fprintf(stderr, "usage: %s [ROOT] < observations.csv\n", argv[0]);
    return 2;
  }
  if (argc == 2) {
    char* end;
    const long root = strtol(argv[1], &end, 10);
    if (*end != '\0' || root < 0 || root >= ROOTS) {
      fprintf(stderr, "ROOT must be in [0, %d)\n", ROOTS);
      return 2;
    }
    first = last = (int)root;
  }
  for (;;) {
    double row[N];
    int k = 0, end, empty;
    ++line;
    for (;;) {
      double v = 0;
      end = read_cell(&v, &empty);
      if (end == -2 || (empty && end == ',') || (!empty && k == N)) {
        fprintf(stderr, "line %lu: expected %d numbers separated by commas\n", line, N);
        return 2;
      }
      if (!empty) row[k++] = v;
      if (end != ',') break;
    }
    if (k == 0 && end == EOF) break;
    if (k == 0) continue;
    if (k != N) {
      fprintf(stderr, "line %lu: %d values, expected %d\n", line, k, N);
      return 2;
    }
    if (count == capacity) {
      double* grown;
      capacity = capacity ? 2 * capacity : 256;
      grown = (double*)realloc(rows, capacity * N * sizeof(double));
      if (!grown) {
        fprintf(stderr, "out of memory\n");
        return 2;
      }
      rows = grown;
    }
    for (k = 0; k < N; ++k) rows[count * N + (unsigned long)k] = row[k];
    ++count;
    if (end == EOF) break;
  }
  for (r = first; r <= last; ++r) {
    for (i = 0; i < count; ++i) {
)";
  if (single) {
    s << "      float x[N];\n      int k;\n"
         "      for (k = 0; k < N; ++k) x[k] = (float)rows[i * N + (unsigned long)k];\n";
  } else {
    s << "      const double* x = rows + i * N;\n";
  }
  const std::string decide = o.all_roots ? p + "_decide_root(r, x)" : p + "_decide(x)";
  s << "      const int action = " << decide << ";\n";
  if (o.path) {
    const std::string with_path = o.all_roots ? p + "_decide_root_path(r, x, path, &length)"
                                              : p + "_decide_path(x, path, &length)";
    s << "      int path[" << P << "_MAX_PATH], length = 0, j;\n"
      << "      if (" << with_path << " != action) {\n"
      << "        fprintf(stderr, \"root %d, observation %lu: the path variant chose another "
         "action\\n\", r, i);\n"
      << "        return 3;\n      }\n"
      << "      printf(\"%d,%lu,%d,%d,\", r, i, action, length);\n"
      << "      for (j = 0; j < length; ++j) {\n"
      << "        const int team = path[j] < " << P << "_NUM_TEAMS;\n"
      << "        printf(\"%s%c%d\", j ? \" \" : \"\", team ? 'T' : 'A', team ? path[j] : path[j] "
         "- "
      << P << "_NUM_TEAMS);\n      }\n      printf(\"\\n\");\n";
  } else {
    s << "      printf(\"%d,%lu,%d\\n\", r, i, action);\n";
  }
  s << "    }\n  }\n  free(rows);\n  return ferror(stdout) ? 1 : 0;\n}\n";
  return s.str();
}

std::string makefile(const GeneratedLibrary& lib) {
  const std::string& p = lib.options.prefix;
  std::ostringstream s;
  s << "# " << p << ": the generated library (" << p
    << ".c needs only libm) and its host replay tool.\n"
       "# Keep -std=c99 (GCC fuses a*b+c in GNU modes) and never add -ffast-math.\n"
       "CC ?= cc\nCFLAGS ?= -std=c99 -O2 -Wall -Wextra -pedantic\n"
       "ARM_CC ?= arm-none-eabi-gcc\nARM_CFLAGS ?= -std=c99 -Wall -Wextra -pedantic "
    << joined(kCortexM4Flags, std::size(kCortexM4Flags)) << "\n\n";
  s << "all: lib" << p << ".a " << p << "_replay\n\n";
  s << p << ".o: " << p << ".c " << p << ".h\n\t$(CC) $(CFLAGS) -c " << p << ".c -o $@\n\n";
  s << "lib" << p << ".a: " << p << ".o\n\t$(AR) rcs $@ " << p << ".o\n\n";
  s << p << "_replay: " << p << "_replay.c " << p << ".c " << p << ".h\n\t$(CC) $(CFLAGS) " << p
    << "_replay.c " << p << ".c -o $@ -lm\n\n";
  s << "# An object for a Cortex-M4F board (link it with your firmware and -lm).\n";
  s << "cortex-m4: " << p << "_cortex_m4.o\n";
  s << p << "_cortex_m4.o: " << p << ".c " << p << ".h\n\t$(ARM_CC) $(ARM_CFLAGS) -c " << p
    << ".c -o $@\n\n";
  s << "clean:\n\trm -f " << p << ".o lib" << p << ".a " << p << "_replay " << p
    << "_cortex_m4.o\n\n.PHONY: all cortex-m4 clean\n";
  return s.str();
}

std::string readme(const GeneratedLibrary& lib) {
  const CodegenOptions& o = lib.options;
  const std::string& p = o.prefix;
  const std::string P = macro_prefix(p);
  const std::string t(c_type(o.precision));
  const std::string obs = "const " + t + " observation[" + P + "_OBSERVATION_SIZE]";
  std::ostringstream s;
  s << "# " << p << ": a TPG agent in C\n\n"
    << "Generated by `tpg-explain codegen` from agent `" << o.agent_hash << "` (agent root";
  s << (o.roots.size() > 1 ? "s" : "");
  for (std::size_t k = 0; k < o.roots.size(); ++k) s << (k ? ", " : " ") << o.roots[k];
  s << "). Do not edit; regenerate. " << p << ".c and " << p
    << ".h are C99 and need only libm.\n\n## API (" << p << ".h)\n\n";
  s << "- `int " << p << "_decide(" << obs << ")`: the action id chosen from "
    << (o.all_roots ? "root 0" : "the root") << ".\n";
  if (o.all_roots)
    s << "- `int " << p << "_decide_root(int root_index, " << obs
      << ")`: from root `root_index` in [0, " << P << "_NUM_ROOTS) (-1 otherwise), numbered as "
      << "`tpg-explain act --all-roots` numbers them.\n";
  if (o.path) {
    s << "- `int " << p << "_decide_path(" << obs << ", int path[" << P
      << "_MAX_PATH], int* path_length)`";
    if (o.all_roots) s << " and `" << p << "_decide_root_path(root_index, ...)`";
    s << ": the same decision, and the visited vertices in `path[0..*path_length)`: team `t` "
         "as `t`, action vertex `a` as `"
      << P
      << "_NUM_TEAMS + a` (`T<t>`, `A<a>` in `tpg-explain trace`), of the agent named above.\n";
  }
  s << "\nThe caller owns every byte of state (the stack and the path buffer): the functions are "
       "reentrant, allocate nothing, write no global and do not recurse.\n\n## Guarantees\n\n";
  if (o.precision == Precision::kDouble) {
    s << "The decisions are the tpg-explain engine's, bit for bit, where libm is glibc's (every "
         "bid is the engine's double; NaN ranks -inf; ties go to the last edge). Elsewhere "
         "+ - * / max min relu are still exact IEEE operations, but another libm's exp, log, cos, "
         "sin and tan may differ by an ulp, which can flip a close comparison.\n";
  } else {
    s << "Single precision: this variant can decide differently from the double engine (see "
         "`tpg-explain codegen --verify` for how often on your observations).\n";
  }
  s << "\nCompile with `-std=c99` (or `-ffp-contract=off`), never with `-ffast-math`; " << p
    << ".c stops with an #error where it can tell.\n\n## Build\n\n"
    << "- `make`: lib" << p << ".a and `" << p << "_replay` (reads an observation CSV on stdin and "
    << "prints its decisions: compare with `tpg-explain act`).\n"
    << "- `make cortex-m4`: an object for a Cortex-M4F (`"
    << joined(kCortexM4Flags, std::size(kCortexM4Flags)) << "`).\n- Or add " << p
    << ".c to your firmware's build and link `-lm`.\n\n"
    << "`" << P << "_ON_PROGRAM(program)`, when defined before compiling " << p
    << ".c, is called each time a program runs (profiling).\n";
  return s.str();
}

}  // namespace

std::vector<GeneratedFile> support_files(const GeneratedLibrary& lib) {
  const std::string& p = lib.options.prefix;
  return {{p + "_replay.c", replay_source(lib)},
          {"Makefile", makefile(lib)},
          {"README.md", readme(lib)}};
}

}  // namespace tpgx::codegen
