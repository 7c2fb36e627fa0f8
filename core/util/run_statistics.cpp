#include "core/util/run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/util/rng.hpp"

namespace tpgx {

namespace {
void require_values(const std::vector<double>& values) {
  if (values.empty()) throw std::invalid_argument("an aggregate over no runs");
}
}  // namespace

double median_of(std::vector<double> values) { return percentile_of(std::move(values), 0.5); }

double interquartile_mean_of(std::vector<double> values) {
  require_values(values);
  std::sort(values.begin(), values.end());
  // trim_mean cuts int(0.25 * n) values from each end.
  const std::size_t cut = values.size() / 4;
  const double sum = std::accumulate(values.begin() + static_cast<std::ptrdiff_t>(cut),
                                     values.end() - static_cast<std::ptrdiff_t>(cut), 0.0);
  return sum / static_cast<double>(values.size() - 2 * cut);
}

double mean_of(const std::vector<double>& values) {
  require_values(values);
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double percentile_of(std::vector<double> values, double q) {
  require_values(values);
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (h - static_cast<double>(below)) * (values[above] - values[below]);
}

double aggregate_of(RunAggregate aggregate, std::vector<double> values) {
  switch (aggregate) {
    case RunAggregate::kMedian:
      return median_of(std::move(values));
    case RunAggregate::kInterquartileMean:
      return interquartile_mean_of(std::move(values));
    case RunAggregate::kMean:
      return mean_of(values);
  }
  throw std::invalid_argument("unknown aggregate");
}

Interval bootstrap_interval(const std::vector<double>& values, RunAggregate aggregate,
                            const BootstrapSettings& s) {
  require_values(values);
  if (s.reps < 1 || !(s.size > 0 && s.size < 1))
    throw std::invalid_argument("bootstrap: reps >= 1 and 0 < size < 1");
  Rng rng(hash_seq({s.seed, static_cast<std::uint64_t>(aggregate)}));
  std::vector<double> statistics(static_cast<std::size_t>(s.reps)), sample(values.size());
  for (double& stat : statistics) {
    for (double& v : sample) v = values[rng.below(values.size())];
    stat = aggregate_of(aggregate, sample);
  }
  const double tail = (1 - s.size) / 2;
  return {percentile_of(statistics, tail), percentile_of(statistics, 1 - tail)};
}

RunSummary summarize_runs(const std::vector<double>& values, const BootstrapSettings& s) {
  require_values(values);
  RunSummary r;
  r.runs = values.size();
  r.median = median_of(values);
  r.interquartile_mean = interquartile_mean_of(values);
  r.mean = mean_of(values);
  r.min = *std::min_element(values.begin(), values.end());
  r.max = *std::max_element(values.begin(), values.end());
  r.median_interval = bootstrap_interval(values, RunAggregate::kMedian, s);
  r.interquartile_mean_interval = bootstrap_interval(values, RunAggregate::kInterquartileMean, s);
  r.mean_interval = bootstrap_interval(values, RunAggregate::kMean, s);
  return r;
}

}  // namespace tpgx
