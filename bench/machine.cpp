#include "bench/machine.hpp"

#include <mujoco/mujoco.h>
#include <ompl/config.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "bench/text.hpp"

namespace tangle::bench {
namespace {

std::string capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string loadAverage() {
  std::istringstream in(readText("/proc/loadavg"));
  std::string a, b, c;
  in >> a >> b >> c;
  return a.empty() ? "unknown" : a + " " + b + " " + c;
}

Machine probeMachine() {
  Machine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  unsigned processors = 0;
  for (std::string l; std::getline(cpuinfo, l);) {
    const auto colon = l.find(':');
    if (colon == std::string::npos) continue;
    std::string key = l.substr(0, colon);
    while (!key.empty() && (key.back() == '\t' || key.back() == ' ')) key.pop_back();
    if (key == "processor") ++processors;
    if (key == "model name" && m.cpu == "unknown") {
      m.cpu = l.substr(colon + 1);
      m.cpu.erase(0, m.cpu.find_first_not_of(' '));
    }
  }
  m.cores = std::max(processors, std::thread::hardware_concurrency());
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) == 0 && host[0]) m.hostname = host;
  m.mujoco = mj_versionString();
  // Debian's ompl/config.h leaves OMPL_VERSION empty; the numeric macros are always set.
  m.ompl = OMPL_VERSION;
  if (m.ompl.empty())
    m.ompl = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
             std::to_string(OMPL_PATCH_VERSION);
  const std::string git = "git -C " + quoted(TANGLE_SOURCE_DIR);
  const std::string head = capture(git + " rev-parse HEAD 2>/dev/null");
  if (head.size() == 40) {
    m.commit = head;
    m.dirty = !capture(git + " status --porcelain --untracked-files=no 2>/dev/null").empty();
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  m.date = b;
  m.loadStart = loadAverage();
  return m;
}

}  // namespace tangle::bench
