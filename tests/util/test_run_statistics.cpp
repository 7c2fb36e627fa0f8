// Seed statistics (run_statistics.hpp) against independent references: numpy's median and
// linear percentile, scipy's trim_mean(x, 0.25), and the exact bootstrap distribution obtained by
// enumerating every one of the n^n resamples; the run table loader (run_table.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/util/json_config.hpp"
#include "core/util/rng.hpp"
#include "core/util/run_statistics.hpp"
#include "core/util/run_table.hpp"

namespace tpgx {
namespace {

TEST(RunStatistics, MedianAndPercentilesAsNumpy) {
  EXPECT_EQ(median_of({3, 1, 2}), 2);
  EXPECT_EQ(median_of({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median_of({7}), 7);
  // numpy.percentile([1, 2, 3, 4], [0, 25, 50, 90, 100]) = 1, 1.75, 2.5, 3.7, 4
  EXPECT_DOUBLE_EQ(percentile_of({4, 2, 3, 1}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(percentile_of({4, 2, 3, 1}, 0.9), 3.7);
  EXPECT_EQ(percentile_of({4, 2, 3, 1}, 0), 1);
  EXPECT_EQ(percentile_of({4, 2, 3, 1}, 1), 4);
  EXPECT_THROW(median_of({}), std::invalid_argument);
}

// trim_mean(x, 0.25) drops int(n / 4) values from each end: n = 3 keeps all, 4 and 5 drop one
// each side, 8 drops two, 10 drops two (int(2.5)).
TEST(RunStatistics, InterquartileMeanAsScipyTrimMean) {
  auto reference = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t cut = static_cast<std::size_t>(0.25 * static_cast<double>(v.size()));
    double sum = 0;
    for (std::size_t i = cut; i < v.size() - cut; ++i) sum += v[i];
    return sum / static_cast<double>(v.size() - 2 * cut);
  };
  EXPECT_EQ(interquartile_mean_of({1, 2, 100}), 103 / 3.0);
  EXPECT_EQ(interquartile_mean_of({1, 2, 3, 100}), 2.5);
  EXPECT_EQ(interquartile_mean_of({100, 4, 3, 2, 1}), 3);
  Rng rng(1);
  for (int n = 1; n <= 12; ++n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& x : v) x = rng.uniform(0, 100);
    EXPECT_DOUBLE_EQ(interquartile_mean_of(v), reference(v)) << n;
  }
}

// The exact bootstrap distribution of a statistic: every index tuple of n draws from n values,
// each with probability n^-n.
std::vector<double> exact_bootstrap(const std::vector<double>& values, RunAggregate aggregate) {
  const std::size_t n = values.size();
  std::vector<double> out;
  std::vector<std::size_t> idx(n, 0);
  std::vector<double> sample(n);
  while (true) {
    for (std::size_t i = 0; i < n; ++i) sample[i] = values[idx[i]];
    out.push_back(aggregate_of(aggregate, sample));
    std::size_t k = 0;
    while (k < n && ++idx[k] == n) idx[k++] = 0;
    if (k == n) break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

double exact_quantile(const std::vector<double>& sorted, double p) {  // min{x : F(x) >= p}
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::max<std::size_t>(k, 1) - 1];
}

// With 50,000 resamples the interval's ends fall between the exact 2% and 3% (97% and 98%)
// quantiles of the bootstrap distribution (about 7 standard deviations of margin); resampling
// without replacement, or the wrong percentiles, gives ends outside.
TEST(RunStatistics, BootstrapIntervalMatchesTheExactBootstrapDistribution) {
  const std::vector<double> accuracies{41, 55, 62, 71, 90};
  for (const RunAggregate aggregate :
       {RunAggregate::kMedian, RunAggregate::kInterquartileMean, RunAggregate::kMean}) {
    const std::vector<double> exact = exact_bootstrap(accuracies, aggregate);
    ASSERT_EQ(exact.size(), 3125u);
    const Interval ci = bootstrap_interval(accuracies, aggregate, {50000, 0.95, 7});
    EXPECT_GE(ci.low, exact_quantile(exact, 0.02)) << static_cast<int>(aggregate);
    EXPECT_LE(ci.low, exact_quantile(exact, 0.03)) << static_cast<int>(aggregate);
    EXPECT_GE(ci.high, exact_quantile(exact, 0.97)) << static_cast<int>(aggregate);
    EXPECT_LE(ci.high, exact_quantile(exact, 0.98)) << static_cast<int>(aggregate);
    EXPECT_LT(ci.low, ci.high);
  }
  // Reproducible from its seed; constant runs give a point interval.
  const Interval a = bootstrap_interval(accuracies, RunAggregate::kMedian, {2000, 0.95, 3});
  const Interval b = bootstrap_interval(accuracies, RunAggregate::kMedian, {2000, 0.95, 3});
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const Interval flat = bootstrap_interval({5, 5, 5}, RunAggregate::kInterquartileMean);
  EXPECT_EQ(flat.low, 5);
  EXPECT_EQ(flat.high, 5);
}

TEST(RunStatistics, SummaryHoldsEveryAggregate) {
  const RunSummary s = summarize_runs({91, 11, 58, 24, 49}, {5000, 0.95, 1});
  EXPECT_EQ(s.runs, 5u);
  EXPECT_EQ(s.median, 49);
  EXPECT_DOUBLE_EQ(s.interquartile_mean, (24 + 49 + 58) / 3.0);
  EXPECT_DOUBLE_EQ(s.mean, 233 / 5.0);
  EXPECT_EQ(s.min, 11);
  EXPECT_EQ(s.max, 91);
  EXPECT_LE(s.median_interval.low, s.median);
  EXPECT_GE(s.median_interval.high, s.median);
}

std::string statistics_error_of(const std::string& text) {
  try {
    parse_run_table(text, "runs.csv");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunTable, ParsesGroupsSeedsAndFigures) {
  const RunTable t = parse_run_table(
      "# tpg-explain-runs 1\nsetting,mode,seed,acc,dist\n"
      "static50,gegelati-1.4,1,91,21.2\n# a comment\n\nstatic50, gegelati-1.4 ,2,88.5,20\n",
      "runs.csv");
  EXPECT_EQ(t.group_columns, (std::vector<std::string>{"setting", "mode"}));
  EXPECT_EQ(t.figure_columns, (std::vector<std::string>{"acc", "dist"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1].group[1], "gegelati-1.4");
  EXPECT_EQ(t.rows[1].seed, 2u);
  EXPECT_EQ(t.rows[1].figures[0], 88.5);
  const RunTable again = parse_run_table(run_table_to_csv(t), "again.csv");
  EXPECT_EQ(run_table_to_csv(again), run_table_to_csv(t));
}

TEST(RunTable, ARunListedTwiceIsRefused) {
  EXPECT_EQ(statistics_error_of(
                "# tpg-explain-runs 1\nsetting,mode,seed,acc\ns,m,1,3\ns,n,1,3\ns,m,1,4\n"),
            "runs.csv: line 5, column 'seed': the run with seed 1 of s,m is already on line 3");
  EXPECT_EQ(statistics_error_of("# tpg-explain-runs 1\nseed,acc\n7,3\n7,3\n"),
            "runs.csv: line 4, column 'seed': the run with seed 7 is already on line 3");
}

TEST(RunTable, ErrorsNameTheLineAndTheColumn) {
  EXPECT_NE(statistics_error_of("seed,acc\n1,2\n").find("line 1: expected the version line"),
            std::string::npos);
  EXPECT_NE(statistics_error_of("").find("runs.csv: empty"), std::string::npos);
  EXPECT_NE(
      statistics_error_of("# tpg-explain-runs 1\nsetting,acc\n").find("no column named 'seed'"),
      std::string::npos);
  EXPECT_NE(
      statistics_error_of("# tpg-explain-runs 1\nseed,acc\n1,nan\n").find("line 3, column 'acc'"),
      std::string::npos);
  EXPECT_NE(statistics_error_of("# tpg-explain-runs 1\nseed,acc\n-1,2\n").find("column 'seed'"),
            std::string::npos);
  EXPECT_NE(
      statistics_error_of("# tpg-explain-runs 1\nseed,acc\n1,2,3\n").find("3 cells, expected 2"),
      std::string::npos);
  EXPECT_NE(statistics_error_of("# tpg-explain-runs 1\nseed,acc,acc\n").find("'acc': named twice"),
            std::string::npos);
  EXPECT_NE(statistics_error_of("# tpg-explain-runs 1\n").find("no header line"),
            std::string::npos);
}

}  // namespace
}  // namespace tpgx
