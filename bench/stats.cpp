#include "bench/stats.hpp"

#include <algorithm>
#include <set>

namespace tangle::bench {

using nlohmann::json;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : NAN;  // undefined for one run
  s.median = quantile(v, 0.5);
  s.p95 = quantile(v, 0.95);
  return s;
}

std::vector<Group> groups(const std::vector<RunResult>& runs, const Options& o) {
  std::vector<std::pair<bool, std::string>> families;  // (built-in, family), first seen first
  for (const RunResult& r : runs)
    if (std::find(families.begin(), families.end(), std::pair{r.builtin, r.family}) == families.end())
      families.emplace_back(r.builtin, r.family);
  std::vector<Group> gs;
  for (const auto& [builtin, family] : families)
    for (const auto& s : strategiesOf(o)) {
      Group g;
      g.problemName = family;
      g.builtin = builtin;
      g.strategy = s;
      std::set<std::string> files;
      for (const RunResult& r : runs)
        if (r.builtin == builtin && r.family == family && r.strategy == s) {
          g.problem = builtin ? r.problem : family;
          files.insert(r.problem);
          g.all.push_back(&r);
          if (r.success) g.ok.push_back(&r);
        }
      g.scenarios = static_cast<int>(files.size());
      if (!g.all.empty()) gs.push_back(std::move(g));
    }
  return gs;
}

Stats solveTimes(const Group& g) {
  std::vector<double> t;
  for (const RunResult* r : g.ok) t.push_back(r->solve.time.total);
  return stats(t);
}

double planningOverRecheck(const Group& g) {
  std::vector<double> r;
  for (const RunResult* run : g.ok)
    if (run->solve.time.recheck > 0) r.push_back((run->solve.time.total - run->solve.time.setup) / run->solve.time.recheck);
  return quantile(r, 0.5);
}

json groupSummary(const Group& g, bool execute) {
  const Stats s = solveTimes(g);
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j = {{"problem", g.problem},
            {"family", g.problemName},
            {"builtin", g.builtin},
            {"scenarios", g.scenarios},
            {"strategy", g.strategy},
            {"runs", g.all.size()},
            {"successes", g.ok.size()},
            {"success_rate", g.all.empty() ? 0.0 : static_cast<double>(g.ok.size()) / static_cast<double>(g.all.size())},
            {"time_total", {{"mean", num(s.mean)}, {"std", num(s.stddev)}, {"median", num(s.median)}, {"p95", num(s.p95)}}},
            {"time_mean",
             {{"ring_planning", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.ringPlanning; }))},
              {"grasp_search", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.graspSearch; }))},
              {"arm_planning", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.armPlanning; }))},
              {"simplification", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.simplification; }))},
              {"setup", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.time.setup; }))}}},
            {"planning_over_recheck_median", num(planningOverRecheck(g))},
            {"wall_time_mean", num(meanOf(g.all, [](const RunResult& r) { return r.wall; }))},
            {"grasp_switches_mean", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.graspSwitches; }))},
            {"arm_planning_calls_mean", num(meanOf(g.ok, [](const RunResult& r) { return r.solve.armPlanningCalls; }))}};
  if (execute) {
    int passed = 0;
    for (const RunResult* r : g.all) passed += r->executed && r->physicsPassed;
    j["physics_passed"] = passed;
  }
  return j;
}

}  // namespace tangle::bench
