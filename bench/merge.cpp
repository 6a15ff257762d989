#include "bench/merge.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "bench/campaign.hpp"
#include "bench/slurm.hpp"
#include "bench/text.hpp"
#include "bench/writers.hpp"
#include "sim/error.hpp"

namespace tangle::bench {

namespace fs = std::filesystem;
using nlohmann::json;

std::string shardFile(const std::string& shardDir) {
  const fs::path p(shardDir);
  return (p.filename() == "shard.json" ? p : p / "shard.json").string();
}

namespace {

struct Shard {
  std::string file;
  BenchResults b;
  int index = 0, count = 0;
  long runsTotal = 0;
};

std::string show(const json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

// What must be equal in every shard of one campaign: field name (as in shard.json) -> value.
// Every option counts but the inputs as typed (the scenario list below is what they meant).
std::vector<std::pair<std::string, json>> identity(const Shard& s) {
  std::vector<std::pair<std::string, json>> id{{"machine.git_commit", s.b.machine.commit},
                                               {"machine.git_dirty", s.b.machine.dirty},
                                               {"shard.count", s.count},
                                               {"shard.runs_total", s.runsTotal}};
  const json options = resultsJson(s.b).at("options");
  for (const auto& [key, value] : options.items())
    if (key != "inputs") id.push_back({"options." + key, value});
  id.push_back({"scenarios", static_cast<long>(s.b.scenarios.size())});
  for (std::size_t i = 0; i < s.b.scenarios.size(); ++i) {
    const std::string at = "scenarios[" + std::to_string(i) + "]";
    const json scenario = scenarioToJson(s.b.scenarios[i]);
    for (const auto& [key, value] : scenario.items()) id.push_back({at + "." + key, value});
  }
  return id;
}

void placeRun(const fs::path& from, const fs::path& to, const std::string& shard, const std::string& run) {
  std::error_code ec;
  if (!fs::is_directory(from, ec))
    throw InputError(shard, "runs", "run " + run + ": its folder " + from.string() + " is missing");
  if (fs::equivalent(from, to, ec)) return;
  fs::remove_all(to, ec);
  fs::create_directories(to.parent_path());
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::create_hard_links, ec);
  if (ec) {  // another file system: copy
    fs::remove_all(to, ec);
    fs::copy(from, to, fs::copy_options::recursive);
  }
}

std::string joinDistinct(const std::vector<std::string>& items, const std::string& sep) {
  std::vector<std::string> seen;
  for (const auto& s : items)
    if (!s.empty() && std::find(seen.begin(), seen.end(), s) == seen.end()) seen.push_back(s);
  std::string out;
  for (const auto& s : seen) out += (out.empty() ? "" : sep) + s;
  return out.empty() ? "unknown" : out;
}

}  // namespace

BenchResults mergeShards(const std::vector<std::string>& shardDirs, const std::string& outArg) {
  if (shardDirs.empty()) throw InputError("command line", "merge", "no shard folder given");
  std::vector<Shard> shards;
  for (const std::string& d : shardDirs) {
    Shard s;
    s.file = shardFile(d);
    if (!fs::exists(s.file)) throw InputError(s.file, "", "no shard.json: not a folder written by tangle-bench --shard");
    s.b = readResults(s.file);
    if (s.b.shard.is_null()) throw InputError(s.file, "shard", "not a shard (a whole run's results.json)");
    s.index = s.b.shard["index"].get<int>();
    s.count = s.b.shard["count"].get<int>();
    s.runsTotal = s.b.shard["runs_total"].get<long>();
    if (s.index > s.count) throw InputError(s.file, "shard.index", "shard " + std::to_string(s.index) + " of " + std::to_string(s.count));
    shards.push_back(std::move(s));
  }
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.index < b.index; });

  // One campaign: every shard against the first.
  const Shard& ref = shards.front();
  const auto refId = identity(ref);
  for (std::size_t i = 1; i < shards.size(); ++i) {
    const Shard& s = shards[i];
    if (s.index == shards[i - 1].index)
      throw InputError(s.file, "shard.index", "shard " + std::to_string(s.index) + "/" + std::to_string(s.count) +
                                                  " given twice (also " + shards[i - 1].file + ")");
    const auto id = identity(s);
    for (std::size_t k = 0; k < std::min(id.size(), refId.size()); ++k)
      if (id[k].second != refId[k].second)
        throw InputError(s.file, id[k].first,
                         show(id[k].second) + " here, " + show(refId[k].second) + " in " + ref.file +
                             ": shards of different campaigns do not merge");
  }

  const std::string out = fs::absolute(outArg).lexically_normal().string();
  BenchResults m;
  m.options = ref.b.options;
  m.options.out = out;
  m.scenarios = ref.b.scenarios;
  m.executeAvailable = ref.b.executeAvailable;
  m.outDir = out;

  // The campaign's run list, and where each run is.
  const std::vector<RunSpec> specs = runList(m.options, m.scenarios, out);
  if (static_cast<long>(specs.size()) != ref.runsTotal)
    throw InputError(ref.file, "shard.runs_total",
                     std::to_string(ref.runsTotal) + " runs, but its options and scenarios make " + std::to_string(specs.size()));
  std::map<std::string, std::size_t> position;
  for (std::size_t i = 0; i < specs.size(); ++i) position[specs[i].name] = i;
  std::vector<const RunResult*> found(specs.size(), nullptr);
  std::vector<const Shard*> from(specs.size(), nullptr);
  for (const Shard& s : shards) {
    const auto mine = slurm::shardPositions(specs.size(), {s.index, s.count});
    const std::set<std::size_t> allowed(mine.begin(), mine.end());
    for (const RunResult& r : s.b.runs) {
      const auto it = position.find(r.name);
      if (it == position.end() || r.problem != specs[it->second].problem || r.seed != specs[it->second].seed ||
          r.strategy != specs[it->second].strategy)
        throw InputError(s.file, "runs", "run " + r.name + " is not one of the campaign's");
      if (!allowed.count(it->second))
        throw InputError(s.file, "runs", "run " + r.name + " belongs to shard " +
                                             std::to_string(slurm::shardOf(it->second, s.count)) + ", not " +
                                             std::to_string(s.index));
      if (found[it->second]) throw InputError(s.file, "runs", "run " + r.name + " given twice");
      found[it->second] = &r;
      from[it->second] = &s;
    }
  }
  std::vector<std::string> missing;
  std::set<int> given;
  for (const Shard& s : shards) given.insert(s.index);
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (!found[i]) missing.push_back(specs[i].name + " (shard " + std::to_string(slurm::shardOf(i, ref.count)) + ")");
  if (!missing.empty()) {
    std::vector<int> absent;
    for (int k = 1; k <= ref.count; ++k)
      if (!given.count(k)) absent.push_back(k);
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 20) list += ", and " + std::to_string(missing.size() - 20) + " more";
    throw InputError(ref.file, "runs",
                     std::to_string(missing.size()) + " of " + std::to_string(specs.size()) + " runs missing" +
                         (absent.empty() ? "" : " (shards not given: " + slurm::formatTaskList(absent) + " of " +
                                                    std::to_string(ref.count) + ")") +
                         ": " + list);
  }

  // The runs in campaign order, their folders below out/runs.
  for (std::size_t i = 0; i < specs.size(); ++i) {
    RunResult r = *found[i];
    const fs::path src = r.dir;
    r.dir = specs[i].dir;
    placeRun(src, r.dir, from[i]->file, r.name);
    m.runs.push_back(std::move(r));
  }

  // Where and when it ran: every shard's machine, in shard order.
  std::vector<std::string> hosts, cpus;
  m.machine = ref.b.machine;
  m.benchSeconds = 0;
  m.merged = json::array();
  for (const Shard& s : shards) {
    hosts.push_back(s.b.machine.hostname);
    cpus.push_back(s.b.machine.cpu);
    m.machine.date = std::min(m.machine.date, s.b.machine.date);
    m.benchSeconds += s.b.benchSeconds;
    m.merged.push_back({{"dir", fs::absolute(fs::path(s.file).parent_path()).lexically_normal().string()},
                        {"index", s.index},
                        {"count", s.count},
                        {"runs", s.b.runs.size()},
                        {"command_line", s.b.commandLine},
                        {"host", s.b.machine.hostname},
                        {"date", s.b.machine.date},
                        {"bench_seconds", s.b.benchSeconds}});
    if (m.baselines.is_null() && !s.b.baselines.is_null()) {
      m.baselines = s.b.baselines;
      m.baselineTable = s.b.baselineTable;
    }
  }
  m.machine.hostname = joinDistinct(hosts, ", ");
  m.machine.cpu = joinDistinct(cpus, " / ");
  m.machine.loadStart = ref.b.machine.loadStart;
  m.machine.loadEnd = shards.back().b.machine.loadEnd;
  return m;
}

}  // namespace tangle::bench
