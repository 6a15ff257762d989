#pragma once
// The benchmark's child processes: every run is `tangle solve` (then `tangle execute` on its
// plan), at most `jobs` at a time, each with its wall and CPU time (wait4's rusage); what a run
// gave is read back from its report.json and execution.json.
#include <string>
#include <vector>

#include "bench/results.hpp"

namespace tangle::bench {

// How a child ended.
struct Exit {
  int code = -1, signal = 0;
  double cpu = 0;  // user + system seconds
};
// Runs one command to completion, stdout and stderr to `log`.
Exit runToEnd(const std::vector<std::string>& argv, const std::string& log);

// Whether `tangle execute` works in this binary (prints why not).
bool executeAvailable(const std::string& tangle, const std::string& outDir);

// Solves (and, with `execute`, plays) every run: one result per spec, in the specs' order.
// Progress goes to stderr: a bar on a terminal, one line per run otherwise.
std::vector<RunResult> runAll(const std::vector<RunSpec>& specs, const Options& o, const std::string& tangle,
                              bool execute, double& seconds);

// bench_ring over the same problems and seeds (level 1 against OMPL planners); its command,
// exit, time and table as results.json's "baselines" (null when there is no bench_ring).
nlohmann::json runBaselines(const Options& o, const std::string& benchRing, const std::string& outDir);

}  // namespace tangle::bench
