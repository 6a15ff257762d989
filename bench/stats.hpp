#pragma once
// The benchmark's statistics: runs grouped by problem and strategy, and the figures of a group
// (mean, sample standard deviation, median and 95th percentile of the solve times).
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "bench/results.hpp"

namespace tangle::bench {

struct Stats {
  int n = 0;
  double mean = NAN, stddev = NAN, median = NAN, p95 = NAN;  // NAN when undefined (stddev of one run)
};
double quantile(std::vector<double> v, double q);  // linear between order statistics
Stats stats(const std::vector<double>& v);

template <class F>
double meanOf(const std::vector<const RunResult*>& rs, F f) {
  if (rs.empty()) return NAN;
  double s = 0;
  for (const RunResult* r : rs) s += f(*r);
  return s / static_cast<double>(rs.size());
}

// A table row: the runs of one family (a built-in problem, or the scenario files of one folder)
// and one strategy. problem: the built-in's key ("takeout"), else the family; problemName: what
// the row shows (the built-in's name "TakeOut", else the family).
struct Group {
  std::string problem, problemName, strategy;
  bool builtin = false;
  int scenarios = 0;                      // distinct scenario files among the runs
  std::vector<const RunResult*> all, ok;  // every run, the solved ones
};
// Families in the order their first run appears, then strategiesOf(o).
std::vector<Group> groups(const std::vector<RunResult>& runs, const Options& o);
// Total solve times of the solved runs.
Stats solveTimes(const Group& g);
// Median over the solved runs of (time.total - time.setup) / time.recheck (runs without a recheck
// left out): the planning's cost in units of its own plan's check cost, comparable across
// machines (the set-up, model compilation, does not scale with the plan). NAN if none.
double planningOverRecheck(const Group& g);
// results.json's "summary" entry of a group.
nlohmann::json groupSummary(const Group& g, bool execute);

}  // namespace tangle::bench
