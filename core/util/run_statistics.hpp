#pragma once
// Aggregates of one figure over independent training runs (seeds), as rliable (Agarwal et al.,
// "Deep RL at the edge of the statistical precipice", 2021) computes them for one task: the
// median, the interquartile mean (the mean of the middle half) and percentile-bootstrap
// confidence intervals (runs resampled with replacement, 50,000 times by default, the interval's
// ends at the (1 - size) / 2 and (1 + size) / 2 percentiles with linear interpolation).
#include <cstdint>
#include <vector>

namespace tpgx {

enum class RunAggregate { kMedian, kInterquartileMean, kMean };

double median_of(std::vector<double> values);              // numpy.median
double interquartile_mean_of(std::vector<double> values);  // scipy.stats.trim_mean(x, 0.25)
double mean_of(const std::vector<double>& values);
double aggregate_of(RunAggregate aggregate, std::vector<double> values);
// numpy.percentile(values, 100 q) with method "linear" (q in [0, 1]).
double percentile_of(std::vector<double> values, double q);

struct Interval {
  double low = 0, high = 0;
};

struct BootstrapSettings {
  int reps = 50000;
  double size = 0.95;      // coverage
  std::uint64_t seed = 0;  // the resampling stream (results are reproducible)
};

// Percentile bootstrap interval of `aggregate` over `values` (at least one value).
Interval bootstrap_interval(const std::vector<double>& values, RunAggregate aggregate,
                            const BootstrapSettings& settings = {});

struct RunSummary {
  std::size_t runs = 0;
  double median = 0, interquartile_mean = 0, mean = 0, min = 0, max = 0;
  Interval median_interval, interquartile_mean_interval, mean_interval;
};
// Every aggregate and interval (each interval from its own resampling stream of settings.seed).
RunSummary summarize_runs(const std::vector<double>& values,
                          const BootstrapSettings& settings = {});

}  // namespace tpgx
