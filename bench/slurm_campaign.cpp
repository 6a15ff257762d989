#include "bench/slurm_campaign.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "bench/merge.hpp"
#include "bench/slurm.hpp"
#include "bench/text.hpp"
#include "bench/writers.hpp"
#include "plan/json_io.hpp"
#include "sim/error.hpp"

namespace tangle::bench {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::string campaignFile(const std::string& out) { return out + "/slurm/campaign.json"; }
std::string shardDir(const std::string& out, int task) { return out + "/shards/" + std::to_string(task); }

double epochNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

json jobToJson(const slurm::ArrayJob& j) {
  return {{"dir", j.dir.string()},     {"command", j.command},         {"tasks", j.tasks},
          {"max_running", j.maxRunning}, {"name", j.name},             {"partition", j.partition},
          {"time", j.time},            {"cpus_per_task", j.cpusPerTask}, {"memory", j.memory},
          {"workdir", j.workdir.string()}};
}

// The campaign file: the job, every submission, and when the first one went out.
struct Campaign {
  slurm::ArrayJob job;
  json submissions = json::array();  // [{job_id, tasks, submitted}]
  double submitted = 0;              // epoch seconds of the first submission
};

void save(const Campaign& c, const std::string& out) {
  writeFile(campaignFile(out), json{{"format", "tangle-bench-slurm"},
                                    {"job", jobToJson(c.job)},
                                    {"submissions", c.submissions},
                                    {"submitted", c.submitted}}
                                   .dump(1) + "\n");
}

Campaign load(const std::string& out) {
  const std::string path = campaignFile(out);
  if (!fs::exists(path)) throw InputError(path, "", "no Slurm campaign here (tangle-bench --slurm writes it)");
  const json j = plan::json_io::readFile(path, "the Slurm campaign");
  if (!j.is_object() || j.value("format", std::string()) != "tangle-bench-slurm")
    throw InputError(path, "format", "not a tangle-bench Slurm campaign file");
  Campaign c;
  try {
    const json& jb = j.at("job");
    c.job.dir = jb.at("dir").get<std::string>();
    c.job.command = jb.at("command").get<std::vector<std::string>>();
    c.job.tasks = jb.at("tasks").get<int>();
    c.job.maxRunning = jb.at("max_running").get<int>();
    c.job.name = jb.at("name").get<std::string>();
    c.job.partition = jb.at("partition").get<std::string>();
    c.job.time = jb.at("time").get<std::string>();
    c.job.cpusPerTask = jb.at("cpus_per_task").get<int>();
    c.job.memory = jb.at("memory").get<std::string>();
    c.job.workdir = jb.at("workdir").get<std::string>();
    c.submissions = j.at("submissions");
    c.submitted = j.at("submitted").get<double>();
  } catch (const json::exception& e) {
    throw InputError(path, "job", oneLine(e.what()));
  }
  return c;
}

std::string submitAndRecord(Campaign& c, const std::string& out, const std::vector<int>& only) {
  const double at = epochNow();
  const std::string id = slurm::submit(c.job, only);
  if (c.submissions.empty()) c.submitted = at;
  std::vector<int> tasks = only;
  if (tasks.empty())
    for (int t = 1; t <= c.job.tasks; ++t) tasks.push_back(t);
  c.submissions.push_back({{"job_id", id}, {"tasks", tasks}, {"submitted", at}});
  save(c, out);
  std::fprintf(stderr, "tangle-bench: submitted Slurm array job %s: task(s) %s of %d%s -> %s (task logs: %s/logs)\n",
               id.c_str(), slurm::formatTaskList(tasks).c_str(), c.job.tasks,
               c.job.maxRunning > 0 ? (", at most " + std::to_string(c.job.maxRunning) + " at once").c_str() : "",
               slurm::scriptPath(c.job.dir).c_str(), c.job.dir.c_str());
  return id;
}

slurm::ArrayReport waitFor(const Campaign& c, const std::string& id, const std::vector<int>& tasks) {
  slurm::WaitOptions w;
  w.pollMin = 0.25;
  w.pollMax = 5;  // a campaign's tail costs at most this much extra
  w.settle = 5;
  int last = -1;
  w.progress = [&](const std::vector<slurm::QueueEntry>&, int done, int total) {
    if (done == last) return;
    last = done;
    std::fprintf(stderr, "tangle-bench: Slurm job %s: %d/%d task(s) done\n", id.c_str(), done, total);
  };
  return slurm::wait(c.job, id, tasks, w);
}

void printNoWait(const std::string& out) {
  std::fprintf(stderr,
               "tangle-bench: not waiting. Later: `tangle-bench resubmit %s` waits for the job, reruns only failed or "
               "missing shards and merges; or merge by hand: tangle-bench merge %s/shards/* --out %s\n",
               out.c_str(), out.c_str(), out.c_str());
}

// Merges when every task succeeded; else says which failed and how to rerun only them.
int finish(Campaign& c, const std::string& out, const std::vector<std::string>& command) {
  const slurm::ArrayReport all = slurm::collect(c.job);
  if (!all.ok()) {
    std::fprintf(stderr, "tangle-bench: Slurm: %s\n", all.summary().c_str());
    std::fprintf(stderr, "tangle-bench: rerun only those shards and merge: tangle-bench resubmit %s   (by hand: %s)\n",
                 out.c_str(), slurm::resubmitCommand(c.job, all.toResubmit()).c_str());
    return 4;
  }
  const double doneAt = epochNow();
  std::vector<std::string> dirs;
  json ids = json::array();
  for (const json& s : c.submissions) ids.push_back(s.at("job_id"));
  for (int t = 1; t <= c.job.tasks; ++t) dirs.push_back(shardDir(out, t));
  json info = {{"job_ids", ids},
               {"tasks", c.job.tasks},
               {"max_running", c.job.maxRunning},
               {"partition", c.job.partition},
               {"time", c.job.time},
               {"cpus_per_task", c.job.cpusPerTask},
               {"job_dir", c.job.dir.string()},
               {"submit_to_done_seconds", doneAt - c.submitted}};
  const std::string table = mergeAndWrite(dirs, out, command, info);
  const double total = epochNow() - c.submitted;
  // The figure of the target, kept with the results (written again with it).
  BenchResults b = readResults(out + "/results.json");
  b.slurm["submit_to_table_seconds"] = total;
  writeFile(out + "/results.json", resultsJson(b).dump(1) + "\n");
  std::fputs(table.c_str(), stdout);
  std::fflush(stdout);
  std::fprintf(stderr, "tangle-bench: Slurm path: first submission -> merged table %.1f s (tasks done after %.1f s)\n",
               total, doneAt - c.submitted);
  return 0;
}

}  // namespace

std::string mergeAndWrite(const std::vector<std::string>& shardDirs, const std::string& out,
                          const std::vector<std::string>& command, const json& slurmInfo) {
  fs::create_directories(out);
  BenchResults b = mergeShards(shardDirs, out);
  b.command = command;
  b.commandLine.clear();
  for (const auto& a : command) b.commandLine += (b.commandLine.empty() ? "" : " ") + a;
  b.slurm = slurmInfo;
  return writeOutputs(b, b.outDir);
}

int runOnSlurm(BenchResults b, const SlurmOptions& so, const std::string& self) {
  const Options& o = b.options;
  const std::string out = b.outDir;
  const std::size_t runs = b.scenarios.size() * strategiesOf(o).size() * static_cast<std::size_t>(o.runs);
  Campaign c;
  c.job.dir = out + "/slurm";
  c.job.tasks = so.tasks > 0 ? so.tasks : slurm::tasksFor(runs, kRunsPerTask);
  if (static_cast<std::size_t>(c.job.tasks) > runs)
    throw InputError("command line", "--tasks",
                     std::to_string(c.job.tasks) + " tasks for " + std::to_string(runs) + " runs: a task would have none");
  c.job.maxRunning = so.maxRunning;
  c.job.partition = so.partition;
  c.job.time = so.time;
  c.job.cpusPerTask = so.cpusPerTask;
  c.job.memory = so.memory;
  c.job.name = "tangle-bench";
  c.job.workdir = out;
  // Every task: this campaign's options, its shard, its folder.
  std::vector<std::string>& cmd = c.job.command;
  cmd = {self, "--problems"};
  for (const auto& in : o.inputs) cmd.push_back(in);
  cmd.insert(cmd.end(), {"--runs", std::to_string(o.runs), "--seed", std::to_string(o.seed), "--strategy", o.strategy,
                         "--jobs", std::to_string(o.jobs)});
  if (o.timeLimit > 0) cmd.insert(cmd.end(), {"--time-limit", fmt("%.17g", o.timeLimit)});
  if (!o.support.empty()) cmd.insert(cmd.end(), {"--support", o.support});
  if (o.execute) cmd.insert(cmd.end(), {"--execute", "--grasp", o.grasp});
  if (o.baselines) cmd.push_back("--baselines");
  cmd.insert(cmd.end(), {"--shard", "{task}/{tasks}", "--out", out + "/shards/{task}"});
  slurm::validate(c.job);
  // A new campaign in this folder: nothing of an earlier one may pass for this one's.
  fs::remove_all(out + "/shards");
  fs::remove_all(out + "/slurm");
  fs::create_directories(out + "/shards");
  slurm::writeScript(c.job);
  std::fprintf(stderr, "tangle-bench: %zu runs as %d Slurm array task(s) of about %zu runs each\n", runs, c.job.tasks,
               (runs + static_cast<std::size_t>(c.job.tasks) - 1) / static_cast<std::size_t>(c.job.tasks));
  const std::string id = submitAndRecord(c, out, {});
  if (so.noWait) {
    printNoWait(out);
    return 0;
  }
  const slurm::ArrayReport rep = waitFor(c, id, {});
  if (rep.timedOut) std::fprintf(stderr, "tangle-bench: stopped waiting for job %s\n", id.c_str());
  return finish(c, out, b.command);
}

int resubmitCampaign(const std::string& outArg, bool noWait, const std::vector<std::string>& command) {
  const std::string out = fs::absolute(outArg).lexically_normal().string();
  Campaign c = load(out);
  // What is still queued of the last submission finishes first (squeue forgets finished jobs).
  if (!c.submissions.empty()) {
    const json& last = c.submissions.back();
    const std::string id = last.at("job_id").get<std::string>();
    const slurm::CommandResult q =
        slurm::run({"squeue", "--noheader", "--array", "--jobs=" + id, "--states=all", "--format=%F|%K|%T|%r"});
    bool active = false;  // squeue fails on a job id it has forgotten: nothing is active then
    if (q.exitCode == 0)
      for (const auto& e : slurm::parseQueue(q.out)) active = active || !slurm::isFinalState(e.state);
    if (active) {
      std::fprintf(stderr, "tangle-bench: Slurm job %s still has tasks queued or running: waiting for them\n", id.c_str());
      waitFor(c, id, last.at("tasks").get<std::vector<int>>());
    }
  }
  const slurm::ArrayReport now = slurm::collect(c.job);
  if (!now.ok()) {
    std::fprintf(stderr, "tangle-bench: Slurm: %s; submitting those again\n", now.summary().c_str());
    const std::vector<int> again = now.toResubmit();
    for (int t : again) fs::remove_all(shardDir(out, t));
    const std::string id = submitAndRecord(c, out, again);
    if (noWait) {
      printNoWait(out);
      return 0;
    }
    waitFor(c, id, again);
  }
  return finish(c, out, command);
}

}  // namespace tangle::bench
