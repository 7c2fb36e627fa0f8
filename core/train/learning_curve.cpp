#include "core/train/learning_curve.hpp"

#include <fstream>
#include <sstream>

#include "core/util/atomic_file.hpp"
#include "core/util/csv.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::train {
namespace {

constexpr const char* kMagic = "# tpg-explain-learning-curve";
constexpr int kVersion = 1;
constexpr const char* kColumns = "iteration,env_steps,wall_seconds,eval_accuracy,eval_distance";

[[noreturn]] void bad(const std::filesystem::path& path, int line, const std::string& what) {
  throw ConfigError(path.string() + ": line " + std::to_string(line) + ": " + what);
}

}  // namespace

void write_learning_curve(const std::filesystem::path& path, const LearningCurve& curve) {
  std::ostringstream out;
  out << kMagic << " version " << kVersion << " algo " << curve.algo << " eval_seeds "
      << curve.eval_seeds << "\n"
      << kColumns << "\n";
  for (const CurvePoint& p : curve.points)
    out << p.iteration << "," << p.env_steps << "," << format_double(p.wall_seconds) << ","
        << format_double(p.accuracy) << "," << format_double(p.distance) << "\n";
  write_file_atomic(path, out.str());
}

LearningCurve read_learning_curve(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot read the learning curve");
  LearningCurve curve;
  std::string line;
  if (!std::getline(in, line)) bad(path, 1, "empty file");
  {
    // "# tpg-explain-learning-curve version N algo A eval_seeds S"
    std::istringstream head(line);
    std::string hash, name, word_version, word_algo, word_seeds;
    int version = 0;
    head >> hash >> name >> word_version >> version >> word_algo >> curve.algo >> word_seeds >>
        curve.eval_seeds;
    if (!head || hash + " " + name != kMagic || word_version != "version" || word_algo != "algo" ||
        word_seeds != "eval_seeds")
      bad(path, 1, std::string("expected '") + kMagic + " version N algo A eval_seeds S'");
    if (version != kVersion)
      bad(path, 1,
          "version " + std::to_string(version) + " is not supported (this build reads " +
              std::to_string(kVersion) + ")");
  }
  if (!std::getline(in, line) || line != kColumns)
    bad(path, 2, std::string("expected the column names ") + kColumns);
  for (int number = 3; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    CurvePoint p;
    char c1 = 0, c2 = 0, c3 = 0, c4 = 0;
    std::istringstream row(line);
    row >> p.iteration >> c1 >> p.env_steps >> c2 >> p.wall_seconds >> c3 >> p.accuracy >> c4 >>
        p.distance;
    if (!row || c1 != ',' || c2 != ',' || c3 != ',' || c4 != ',' || !(row >> std::ws).eof())
      bad(path, number, "expected 5 comma-separated numbers");
    if (!curve.points.empty() && p.iteration <= curve.points.back().iteration)
      bad(path, number, "iterations must increase");
    curve.points.push_back(p);
  }
  return curve;
}

LearningCurve resume_learning_curve(const std::filesystem::path& path, const std::string& algo,
                                    const std::string& eval_seeds, long iteration) {
  LearningCurve curve{algo, eval_seeds, {}};
  if (!std::filesystem::exists(path)) return curve;
  LearningCurve old = read_learning_curve(path);
  if (old.algo != algo || old.eval_seeds != eval_seeds)
    throw ConfigError(path.string() + ": a learning curve of " + old.algo + " on seeds " +
                      old.eval_seeds + ", not of " + algo + " on " + eval_seeds);
  for (const CurvePoint& p : old.points)
    if (p.iteration <= iteration) curve.points.push_back(p);
  return curve;
}

}  // namespace tpgx::train
