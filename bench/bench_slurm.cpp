// bench_slurm: the fixed cost of the Slurm path (docs/cluster.md) — submit a job array of
// trivial tasks through bench/slurm, wait for it, and time each phase. Needs a cluster
// (SLURM_CONF; scripts/slurm-local.sh start DIR prints it).
//   bench_slurm --out DIR [--tasks 4,20] [--max-running M] [--reps R] [--partition P]
//               [--command "/bin/true"] [--poll-min S] [--poll-max S] [--cluster-dir D]
// Per array size, medians (and min/max) over the repetitions of:
//   submit    sbatch's own latency (writing the script + sbatch --parsable)
//   total     submit -> wait() returned (every task's status read): the fixed overhead
//   first     submit -> first task started (its own clock)
//   tail      last task ended -> wait() returned (polling and settling)
//   busy      sum of the tasks' own durations (the work; ~0 for /bin/true)
// and the CPU time of this process's children (sbatch, squeue) and, with --cluster-dir, of the
// cluster's daemons (slurmctld, slurmd, munged: /proc/PID/stat, from DIR/started/*.pid).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <vector>

#include "bench/slurm.hpp"
#include "sim/error.hpp"

namespace fs = std::filesystem;
namespace sl = tangle::slurm;
using Clock = std::chrono::system_clock;

namespace {

double now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

double childCpu() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// utime + stime of the cluster's daemons, seconds (0 if unknown).
double daemonCpu(const fs::path& clusterDir) {
  if (clusterDir.empty()) return 0;
  double total = 0;
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  for (const char* d : {"slurmctld", "slurmd", "munged"}) {
    std::ifstream pf(clusterDir / "started" / (std::string(d) + ".pid"));
    long pid = 0;
    if (!(pf >> pid)) continue;
    std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(st, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    std::vector<std::string> f{std::istream_iterator<std::string>(rest), {}};
    if (f.size() > 12) total += (std::stod(f[11]) + std::stod(f[12])) / tick;  // fields 14, 15
  }
  return total;
}

struct Stat {
  double median, lo, hi;
};
Stat stat(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.front(), v.back()};
}
std::string show(const Stat& s) {
  char b[96];
  std::snprintf(b, sizeof b, "%.2f (%.2f-%.2f)", s.median, s.lo, s.hi);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_slurm: the fixed overhead of a Slurm job array submitted and waited for by bench/slurm"};
  std::string out, partition, command = "/bin/true", clusterDir;
  std::vector<int> sizes{4, 20};
  int maxRunning = 2, reps = 5;
  double pollMin = 0.25, pollMax = 1;
  app.add_option("--out", out, "folder for the job folders")->required();
  app.add_option("--tasks", sizes, "array sizes")->delimiter(',');
  app.add_option("--max-running", maxRunning, "the %M cap (0: none)");
  app.add_option("--reps", reps, "repetitions per size")->check(CLI::Range(1, 1000));
  app.add_option("--partition", partition, "partition (default: the cluster's)");
  app.add_option("--command", command, "what each task runs (through bash -c)");
  app.add_option("--poll-min", pollMin, "first squeue interval, s");
  app.add_option("--poll-max", pollMax, "largest squeue interval, s");
  app.add_option("--cluster-dir", clusterDir, "the slurm-local.sh folder, for the daemons' CPU time");
  CLI11_PARSE(app, argc, argv);
  try {
    const fs::path root = fs::absolute(out);
    std::printf("| tasks | cap | reps | submit (s) | total (s) | first start (s) | tail (s) | busy (s) | "
                "sbatch+squeue CPU (s) | daemons CPU (s) | squeue calls |\n|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    for (int n : sizes) {
      std::vector<double> submitT, totalT, firstT, tailT, busyT, cpuT, daemonT, polls;
      for (int r = 0; r < reps; ++r) {
        sl::ArrayJob job;
        job.dir = root / ("n" + std::to_string(n) + "-rep" + std::to_string(r));
        fs::remove_all(job.dir);
        job.tasks = n;
        job.maxRunning = maxRunning;
        job.partition = partition;
        job.name = "bench-slurm";
        job.command = {"/bin/bash", "-c", command};
        sl::WaitOptions o;
        o.pollMin = pollMin;
        o.pollMax = pollMax;
        o.settle = 5;
        o.timeout = 600;
        int calls = 0;
        o.progress = [&](const std::vector<sl::QueueEntry>&, int, int) { ++calls; };
        const double cpu0 = childCpu(), d0 = daemonCpu(clusterDir);
        const double t0 = now();
        const std::string id = sl::submit(job);
        const double t1 = now();
        const sl::ArrayReport rep = sl::wait(job, id, {}, o);
        const double t2 = now();
        if (!rep.ok()) {
          std::fprintf(stderr, "bench_slurm: %d tasks: %s\n", n, rep.summary().c_str());
          return 1;
        }
        double first = 1e300, last = 0, busy = 0;
        for (const auto& t : rep.tasks) {
          first = std::min(first, t.status->start);
          last = std::max(last, t.status->end);
          busy += t.status->end - t.status->start;
        }
        submitT.push_back(t1 - t0);
        totalT.push_back(t2 - t0);
        firstT.push_back(first - t0);
        tailT.push_back(t2 - last);
        busyT.push_back(busy);
        cpuT.push_back(childCpu() - cpu0);
        daemonT.push_back(daemonCpu(clusterDir) - d0);
        polls.push_back(calls);
        std::fprintf(stderr, "bench_slurm: %d tasks, rep %d: job %s, %.2f s\n", n, r + 1, id.c_str(), t2 - t0);
      }
      std::printf("| %d | %d | %d | %s | %s | %s | %s | %s | %s | %s | %.0f |\n", n, maxRunning, reps,
                  show(stat(submitT)).c_str(), show(stat(totalT)).c_str(), show(stat(firstT)).c_str(),
                  show(stat(tailT)).c_str(), show(stat(busyT)).c_str(), show(stat(cpuT)).c_str(),
                  clusterDir.empty() ? "-" : show(stat(daemonT)).c_str(), stat(polls).median);
    }
  } catch (const tangle::InputError& e) {
    std::fprintf(stderr, "bench_slurm: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_slurm: %s\n", e.what());
    return 3;
  }
  return 0;
}
