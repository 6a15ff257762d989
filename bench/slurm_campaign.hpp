#pragma once
// tangle-bench on Slurm (docs/cluster.md): the campaign as a job array of shards. OUT/slurm is
// the job folder (job.sh, per-task logs, status files, campaign.json), OUT/shards/K the shard of
// array task K, and OUT itself the merged results, as one run over all of them would write them.
#include <string>
#include <vector>

#include "bench/results.hpp"

namespace tangle::bench {

struct SlurmOptions {
  std::string partition, time, memory;  // "": the cluster's defaults
  int tasks = 0;                        // array tasks (= shards); 0: one per kRunsPerTask runs
  int maxRunning = 0;                   // the %M cap; 0: none
  int cpusPerTask = 2;                  // a solve runs two threads (docs/manipulation.md)
  bool noWait = false;                  // submit and return; `tangle-bench resubmit OUT` or merge later
};

// Runs per array task when --tasks is not given: about 5 minutes of the 50-seed table's mean run
// (1.6 s), long against Slurm's per-task cost (~1-3 s dispatch, plus the queue wait).
constexpr int kRunsPerTask = 200;

// Writes the job, submits it, waits, merges into b.outDir. `b` holds the checked options, the
// scenarios, the command and the machine; `self` is this tangle-bench (the tasks run it).
// Returns the exit code: 0 merged, 4 some tasks failed or are missing (the command that reruns
// only them is printed), 0 after submitting with noWait.
int runOnSlurm(BenchResults b, const SlurmOptions& o, const std::string& self);

// `tangle-bench resubmit OUT`: waits for what is still queued of OUT's job, submits again only
// the failed and missing tasks, waits, and merges. Same exit codes.
int resubmitCampaign(const std::string& out, bool noWait, const std::vector<std::string>& command);

// `tangle-bench merge SHARD... --out DIR`: mergeShards + every output; returns the table.
std::string mergeAndWrite(const std::vector<std::string>& shardDirs, const std::string& out,
                          const std::vector<std::string>& command, const nlohmann::json& slurm = nullptr);

}  // namespace tangle::bench
