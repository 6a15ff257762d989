#pragma once
// The benchmark's outputs, all made from BenchResults (just measured, or read back from
// results.json): table.md (the paper's Table I beside ours), results.csv, results.json, one OMPL
// benchmark log per problem (ompl_benchmark_statistics reads it) and the box plots.
#include <nlohmann/json.hpp>

#include <string>

#include "bench/results.hpp"

namespace tangle::bench {

std::string markdownTable(const BenchResults& b);  // with bench_ring's table when there is one
std::string csv(const BenchResults& b);
nlohmann::json resultsJson(const BenchResults& b);
std::string omplLog(const BenchResults& b, const std::string& problem);
// bench/plot_times.py on dir/results.csv -> dir/times.png, dir/times.svg; false (and why on
// stderr) when it fails: a missing tool is reported, not fatal.
bool plotTimes(const std::string& dir);
// Every output above into `dir`; returns the table.
std::string writeOutputs(const BenchResults& b, const std::string& dir);

}  // namespace tangle::bench
