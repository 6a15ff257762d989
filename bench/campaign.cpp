#include "bench/campaign.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>

#include "bench/text.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::bench {

namespace fs = std::filesystem;

const std::vector<std::string>& builtinProblems() {
  static const std::vector<std::string> all{"takeout", "flipreinsert", "changehole", "centerhook"};
  return all;
}

namespace {

bool isBuiltin(const std::string& name) {
  const auto& b = builtinProblems();
  return std::find(b.begin(), b.end(), name) != b.end();
}

bool isScenarioFile(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".yaml" || ext == ".yml";
}

fs::path realPath(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

planner::Scenario load(const std::string& path) {
  try {
    return planner::loadScenario(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // a YAML parser's or file system's own exception
    throw InputError(path, "", oneLine(e.what()));
  }
}

class Collector {
 public:
  void builtin(const std::string& key) {
    const std::string path = sim::sourcePath("scenarios/" + key + ".yaml");
    if (seen(path)) return;
    const planner::Scenario s = load(path);
    ScenarioEntry e;
    e.key = key;
    e.name = e.family = planner::problemName(s.problem);
    e.builtin = true;
    add(std::move(e), path, s.timeLimit);
  }

  void file(const fs::path& p) {
    for (const auto& key : builtinProblems())  // a built-in's own file stays a built-in
      if (realPath(p) == realPath(sim::sourcePath("scenarios/" + key + ".yaml"))) return builtin(key);
    const std::string path = realPath(p).string();
    if (seen(path)) return;
    const planner::Scenario s = load(path);
    ScenarioEntry e;
    e.key = e.name = fs::path(path).stem().string();
    e.family = fs::path(path).parent_path().filename().string();
    if (e.family.empty()) e.family = e.key;
    add(std::move(e), path, s.timeLimit);
  }

  std::vector<ScenarioEntry> take() { return std::move(list_); }

 private:
  bool seen(const std::string& path) const { return paths_.count(realPath(path).string()) > 0; }

  void add(ScenarioEntry e, const std::string& path, double timeLimit) {
    e.path = realPath(path).string();
    e.timeLimit = timeLimit;
    if (const auto it = keys_.find(e.key); it != keys_.end())
      throw InputError(e.path, "", "scenario name '" + e.key + "' is also that of " + it->second +
                                       " (run folders and OMPL logs are named by the file stem; rename one)");
    e.sha256 = fileSha256(e.path);
    if (e.sha256.empty()) throw InputError(e.path, "", "cannot read the file");
    keys_[e.key] = e.path;
    paths_.insert({e.path, 0});
    list_.push_back(std::move(e));
  }

  std::vector<ScenarioEntry> list_;
  std::map<std::string, std::string> keys_;
  std::map<std::string, int> paths_;
};

}  // namespace

std::vector<ScenarioEntry> resolveScenarios(const std::vector<std::string>& inputs) {
  Collector c;
  for (const std::string& in : inputs) {
    if (in == "all") {
      for (const auto& b : builtinProblems()) c.builtin(b);
      continue;
    }
    if (isBuiltin(in)) {
      c.builtin(in);
      continue;
    }
    std::error_code ec;
    const fs::path p(in);
    if (in.empty() || !fs::exists(p, ec))
      throw InputError(in.empty() ? "command line" : in, in.empty() ? "--problems" : "",
                       "no such problem, scenario file or folder (expected takeout, flipreinsert, changehole, "
                       "centerhook, all, a scenario .yaml file or a folder of them)");
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      for (fs::recursive_directory_iterator it(p, fs::directory_options::follow_directory_symlink, ec), end;
           !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && isScenarioFile(it->path())) files.push_back(it->path());
      if (ec) throw InputError(in, "", "cannot list the folder: " + ec.message());
      if (files.empty()) throw InputError(in, "", "no scenario file (*.yaml, *.yml) below this folder");
      std::sort(files.begin(), files.end());
      for (const auto& f : files) c.file(f);
    } else {
      if (!isScenarioFile(p)) throw InputError(in, "", "not a scenario file (expected a .yaml or .yml file)");
      c.file(p);
    }
  }
  std::vector<ScenarioEntry> list = c.take();
  if (list.empty()) throw InputError("command line", "--problems", "no problem given");
  return list;
}

std::vector<std::string> absoluteInputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  for (const std::string& in : inputs)
    out.push_back(in == "all" || isBuiltin(in) || in.empty() ? in : fs::absolute(in).lexically_normal().string());
  return out;
}

std::vector<RunSpec> runList(const Options& o, const std::vector<ScenarioEntry>& scenarios, const std::string& out) {
  std::vector<RunSpec> runs;
  for (const ScenarioEntry& s : scenarios)
    for (const auto& strategy : strategiesOf(o))
      for (int i = 0; i < o.runs; ++i) {
        RunSpec r;
        r.problem = s.key;
        r.problemName = s.name;
        r.family = s.family;
        r.builtin = s.builtin;
        r.strategy = strategy;
        r.scenario = s.path;
        r.scenarioTimeLimit = s.timeLimit;
        r.seed = o.seed + static_cast<std::uint64_t>(i);
        r.name = s.key + "-" + strategy + "-" + std::to_string(r.seed);
        r.dir = out + "/runs/" + r.name;
        runs.push_back(std::move(r));
      }
  return runs;
}

// SHA-256 as FIPS 180-4 specifies it: 64-byte blocks, big-endian words, 64 rounds.
std::string sha256Hex(const std::string& bytes) {
  static constexpr std::array<std::uint32_t, 64> k{
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
      0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
      0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
      0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
      0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
      0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
      0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
  std::array<std::uint32_t, 8> h{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  const auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
  std::string m = bytes;
  const std::uint64_t bits = static_cast<std::uint64_t>(bytes.size()) * 8;
  m += static_cast<char>(0x80);
  while (m.size() % 64 != 56) m += '\0';
  for (int i = 7; i >= 0; --i) m += static_cast<char>((bits >> (8 * i)) & 0xff);
  for (std::size_t block = 0; block < m.size(); block += 64) {
    std::array<std::uint32_t, 64> w{};
    for (int i = 0; i < 16; ++i)
      for (int b = 0; b < 4; ++b) w[i] = (w[i] << 8) | static_cast<unsigned char>(m[block + 4 * i + b]);
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::array<std::uint32_t, 8> v = h;
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t s1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
      const std::uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
      const std::uint32_t t1 = v[7] + s1 + ch + k[i] + w[i];
      const std::uint32_t s0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
      const std::uint32_t maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
      const std::uint32_t t2 = s0 + maj;
      v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
    }
    for (int i = 0; i < 8; ++i) h[i] += v[i];
  }
  std::string hex;
  char buf[9];
  for (std::uint32_t x : h) {
    std::snprintf(buf, sizeof buf, "%08x", x);
    hex += buf;
  }
  return hex;
}

std::string fileSha256(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return "";
  return sha256Hex(readText(path));
}

}  // namespace tangle::bench
