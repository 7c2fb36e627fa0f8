// GEGELATI 1.4.0's own decisions on a .dot graph: run by hand, never by the build or CI, to make
// the fixtures of tests/tpg/fixtures/gegelati_export/ (see its README.md). It needs a GEGELATI
// 1.4.0 installation (the public repository gegelati/gegelati at commit e531a2f, built and
// installed by its own instructions); this project builds nothing of GEGELATI. Compile with
//   g++ -std=c++17 -O2 -DCODE_GENERATION decide_with_gegelati.cpp \
//       -I$PREFIX/include/GEGELATI/include -L$PREFIX/lib \
//       -lGEGELATI -Wl,-rpath,$PREFIX/lib -o decide_with_gegelati
// Usage: decide_with_gegelati GRAPH.dot OBSERVATIONS.csv > DECISIONS.csv
// Output: root_index,obs_index,action_id,path_length for every root of the imported graph (in
// TPGGraph::getRootVertices() order) and every observation, as the shared fixtures' expected_*.csv.
#include <gegelati.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The study's instruction set, in its index order (spec/tpg.md).
void add_study_instructions(Instructions::Set& set) {
  using Binary = Instructions::LambdaInstruction<double, double>;
  using Unary = Instructions::LambdaInstruction<double>;
  set.add(*new Binary([](double a, double b) { return a - b; }));
  set.add(*new Binary([](double a, double b) { return a + b; }));
  set.add(*new Binary([](double a, double b) { return a * b; }));
  set.add(*new Binary([](double a, double b) { return a / b; }));
  set.add(*new Binary([](double a, double b) { return (a < b) ? b : a; }));
  set.add(*new Unary([](double a) { return std::exp(a); }));
  set.add(*new Unary([](double a) { return std::log(a); }));
  set.add(*new Unary([](double a) { return std::cos(a); }));
  set.add(*new Unary([](double a) { return std::sin(a); }));
  set.add(*new Unary([](double a) { return std::tan(a); }));
  set.add(*new Unary([](double a) { return a > 0 ? a : 0.0; }));
}

std::vector<std::vector<double>> read_rows(const char* path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: decide_with_gegelati GRAPH.dot OBSERVATIONS.csv\n";
    return 2;
  }
  const std::vector<std::vector<double>> rows = read_rows(argv[2]);
  if (rows.empty()) {
    std::cerr << argv[2] << ": no observations\n";
    return 2;
  }
  const std::size_t width = rows.front().size();
  Instructions::Set set;
  add_study_instructions(set);
  Data::PrimitiveTypeArray<double> observation(width);
  std::vector<std::reference_wrapper<const Data::DataHandler>> sources{observation};
  Environment env(set, sources, 16, 5);  // the study's nbRegisters and nbProgramConstant
  TPG::TPGGraph graph(env);
  File::TPGGraphDotImporter importer(argv[1], env, graph);
  TPG::TPGExecutionEngine engine(env);
  const auto roots = graph.getRootVertices();
  std::printf("root_index,obs_index,action_id,path_length\n");
  for (std::size_t r = 0; r < roots.size(); ++r)
    for (std::size_t o = 0; o < rows.size(); ++o) {
      for (std::size_t i = 0; i < width; ++i) observation.setDataAt(typeid(double), i, rows[o][i]);
      const auto path = engine.executeFromRoot(*roots[r]);
      const auto* action = dynamic_cast<const TPG::TPGAction*>(path.back());
      std::printf("%zu,%zu,%llu,%zu\n", r, o,
                  static_cast<unsigned long long>(action->getActionID()), path.size());
    }
  return 0;
}
