#pragma once
// The one way level 2 spreads independent jobs over threads: job j runs on worker j % workers
// (worker 0 is the calling thread), each worker in increasing j. Results go to slots indexed by
// j, so nothing depends on the thread count but the timing.
#include <cstddef>
#include <thread>
#include <vector>

namespace tangle::planner {

// Calls job(j, worker) for j in [0, count). `stop()` is asked before each job: a worker that
// sees true stops taking jobs.
template <class Job, class Stop>
void forEachParallel(std::size_t count, int workers, const Job& job, const Stop& stop) {
  auto work = [&](int w) {
    for (std::size_t j = static_cast<std::size_t>(w); j < count; j += static_cast<std::size_t>(workers)) {
      if (stop()) return;
      job(j, w);
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
}

}  // namespace tangle::planner
