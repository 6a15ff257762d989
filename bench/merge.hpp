#pragma once
// Shards of one campaign made whole again (tangle-bench merge, docs/cluster.md): the shard
// folders that `tangle-bench ... --shard K/N --out SHARD` wrote, checked to belong together (one
// commit, the same options, the same scenario files by content hash, the same shard count, each
// shard once, every run of the campaign present), their run folders placed below out/runs, and
// the runs in the order of one run over all of them. The writers (bench/writers.hpp) then make
// the same table.md, results.json/csv, OMPL logs and plots from it.
#include <string>
#include <vector>

#include "bench/results.hpp"

namespace tangle::bench {

// The shard file of a shard folder (SHARD/shard.json).
std::string shardFile(const std::string& shardDir);

// Every check failure throws InputError(shard.json path, field, one line: what differs and from
// which shard; or which runs are missing). Run folders are hard-linked into out/runs when the
// file system allows, else copied. machine: the shards' hosts and CPU models listed, the earliest
// date; benchSeconds: the shards' sum; merged: one entry per shard.
BenchResults mergeShards(const std::vector<std::string>& shardDirs, const std::string& out);

}  // namespace tangle::bench
