#pragma once
// What a benchmark campaign runs: its scenarios (the four built-in problems, scenario YAML files,
// folders of them) and the ordered run list (scenario, then strategy, then seed), of which a
// shard (--shard K/N) takes its deterministic share (bench/slurm.hpp, shardPositions).
#include <string>
#include <vector>

#include "bench/results.hpp"

namespace tangle::bench {

// The built-in problems, in the order `all` expands to.
const std::vector<std::string>& builtinProblems();

// The inputs of --problems made into scenarios, each checked by loading it (planner/scenario):
//  - a built-in name (takeout, flipreinsert, changehole, centerhook) or "all";
//  - a scenario file (*.yaml / *.yml): key and name = the file stem, family = its folder's name;
//  - a folder: every *.yaml / *.yml below it (recursively), sorted by path.
// Order: the inputs' order, each file once. Paths become absolute. A bad file, an empty folder or
// two scenarios with the same key throw InputError naming the file (and field); nothing has run.
std::vector<ScenarioEntry> resolveScenarios(const std::vector<std::string>& inputs);

// Inputs as a shard or array task must see them: paths made absolute, names as they are.
std::vector<std::string> absoluteInputs(const std::vector<std::string>& inputs);

// Every run of the campaign: scenarios in order, then strategiesOf(o), then seeds o.seed.. in
// ascending order; run folders below out/runs.
std::vector<RunSpec> runList(const Options& o, const std::vector<ScenarioEntry>& scenarios, const std::string& out);

// Lower-case hex SHA-256 (FIPS 180-4) of a byte string / of a file's content ("" if unreadable).
std::string sha256Hex(const std::string& bytes);
std::string fileSha256(const std::string& path);

}  // namespace tangle::bench
