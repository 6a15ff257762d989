// tangle-bench outputs with the fields of timing and of where they ran taken out, so that two
// runs of one campaign (one machine against shards merged, or a Slurm job array) compare equal
// exactly when they agree on everything else: runs, seeds, success, failures, grasp switches,
// arm-planning calls, samples, options, scenario files.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.hpp"

namespace benchcompare {

inline nlohmann::json results(const std::filesystem::path& dir) {
  nlohmann::json j = nlohmann::json::parse(testutil::slurp(dir / "results.json"));
  for (const char* k : {"machine", "command", "command_line", "bench_seconds", "merged", "slurm"}) j.erase(k);
  for (auto& r : j["runs"]) {
    for (const char* k : {"time", "wall_time", "cpu_time", "host", "cpu_model", "commit"}) r.erase(k);
    if (r["physics"].is_object()) r["physics"].erase("wall_time");
  }
  for (auto& g : j["summary"])
    for (const char* k : {"time_total", "time_mean", "wall_time_mean"}) g.erase(k);
  return j;
}

// Fields of a line (a trailing empty field is dropped, on both sides of a comparison alike).
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::istringstream in(s);
  std::vector<std::string> fields;
  for (std::string f; std::getline(in, f, sep);) fields.push_back(std::move(f));
  return fields;
}

// table.md: the time columns (mean .. simplification), the time-limit and machine lines, and the
// failed runs' times blanked.
inline std::string table(const std::filesystem::path& dir) {
  std::istringstream in(testutil::slurp(dir / "table.md"));
  std::string out;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("Time limit:", 0) == 0 || l.rfind("Machine:", 0) == 0) continue;
    if (l.rfind("| ", 0) == 0 && l.find("---") == std::string::npos) {
      std::vector<std::string> cols = split(l, '|');
      for (std::size_t i = 5; i <= 12 && i < cols.size(); ++i) cols[i] = " t ";
      l.clear();
      for (std::size_t i = 0; i < cols.size(); ++i) l += (i ? "|" : "") + cols[i];
    }
    out += std::regex_replace(l, std::regex(R"(\([0-9.e+-]+ s\)$)"), "(t s)") + "\n";
  }
  return out;
}

// results.csv without the time columns, run folders relative to the output folder.
inline std::string csv(const std::filesystem::path& dir) {
  std::string text = testutil::slurp(dir / "results.csv");
  const std::string prefix = std::filesystem::absolute(dir).lexically_normal().string() + "/";
  for (auto at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at)) text.erase(at, prefix.size());
  std::istringstream in(text);
  std::string header, out;
  std::getline(in, header);
  const std::vector<std::string> names = split(header, ',');
  const std::set<std::string> drop{"time_total", "time_ring_planning", "time_grasp_search", "time_arm_planning",
                                   "time_simplification", "wall_time", "cpu_time"};
  const auto keep = [&](const std::string& line) {
    const std::vector<std::string> f = split(line, ',');  // failure texts may hold commas: compare whole then
    if (f.size() != names.size()) return line + "\n";
    std::string l;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (!drop.count(names[i])) l += f[i] + ",";
    return l + "\n";
  };
  out += keep(header);
  for (std::string l; std::getline(in, l);) out += keep(l);
  return out;
}

// An OMPL log without where and when it ran, the command line and the runs' times.
inline std::string omplLog(const std::filesystem::path& file) {
  std::istringstream in(testutil::slurp(file));
  std::string out;
  bool block = false;
  for (std::string l; std::getline(in, l);) {
    if (l == "<<<|") block = true;
    if (block) {
      if (l == "|>>>") block = false;
      continue;
    }
    if (l.rfind("Running on", 0) == 0 || l.rfind("Starting at", 0) == 0 || l.find("seconds spent") != std::string::npos)
      continue;
    std::vector<std::string> f = split(l, ';');
    if (f.size() > 10) {  // a run: time; solved; phase; seed; wall; cpu; ring; grasp; arm; simplify; ...
      for (std::size_t i : {0, 4, 5, 6, 7, 8, 9}) f[i] = "t";
      l.clear();
      for (std::size_t i = 0; i < f.size(); ++i) l += (i ? ";" : "") + f[i];
    }
    out += l + "\n";
  }
  return out;
}

}  // namespace benchcompare
