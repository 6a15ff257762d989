#pragma once
// What the benchmark ran on: CPU, cores, host, library versions, the commit, the time, the load.
#include <string>

#include "bench/results.hpp"

namespace tangle::bench {

std::string loadAverage();  // /proc/loadavg's 1/5/15 minute figures
Machine probeMachine();     // loadStart filled in; loadEnd is the caller's, at the end

}  // namespace tangle::bench
