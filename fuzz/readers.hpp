#pragma once
// The input readers the fuzzers drive, one function per target, shared by the libFuzzer
// entry points (fuzz/fuzz_*.cpp) and the regression replay (tests/test_fuzz_regressions.cpp)
// so both run exactly the same code on an input.
//
// Contract of every reader: it returns a checked value or throws tangle::InputError. Each
// function below returns normally in both cases; anything else (another exception, a value
// that breaks the reader's documented invariants, a crash or a sanitizer report) is a bug, and
// is surfaced as a std::logic_error the fuzzer turns into an abort.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "planner/object/roadmap.hpp"
#include "planner/scenario.hpp"
#include "sim/error.hpp"
#include "plan/plan.hpp"
#include "sim/pose.hpp"

#ifndef TANGLE_SOURCE_DIR
#error "TANGLE_SOURCE_DIR must be defined (tangle_target_defaults does it)"
#endif

namespace tangle::fuzz {

namespace fs = std::filesystem;

// A private scratch folder laid out like the source tree, so the relative paths of a real
// scenario (../models/scene.xml, roadmaps/ring_card.yaml) resolve from the file written into
// <dir>/scenarios/: <dir>/models and <dir>/scenarios/roadmaps link to the committed ones.
// Removed when the process exits normally.
class Scratch {
 public:
  static Scratch& get() {
    static Scratch s;
    return s;
  }
  // Writes `data` to a file named `name` in <dir>/scenarios/ and returns its path.
  std::string write(const std::string& name, std::string_view data) const {
    const fs::path p = dir_ / "scenarios" / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();
    if (!out) throw std::runtime_error("fuzz scratch: cannot write " + p.string());
    return p.string();
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

 private:
  Scratch() {
    std::string tmpl = (fs::temp_directory_path() / "tangle-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("fuzz scratch: mkdtemp failed");
    dir_ = tmpl;
    const fs::path src = TANGLE_SOURCE_DIR;
    fs::create_directories(dir_ / "scenarios");
    fs::create_directory_symlink(src / "models", dir_ / "models");
    fs::create_directory_symlink(src / "scenarios" / "roadmaps", dir_ / "scenarios" / "roadmaps");
  }
  fs::path dir_;
};

inline void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("reader invariant broken: " + what);
}

inline bool finitePose(const sim::Pose& p) {
  return p.p.allFinite() && p.q.coeffs().allFinite() && std::abs(p.q.norm() - 1.0) < 1e-6;
}

// Returns true if the input was accepted, false if it was rejected with InputError.
// Runs `read`: true if it accepted its input, false if it rejected it with InputError (any
// other exception escapes, which the fuzzer reports).
template <class Read>
bool acceptedOrRejected(Read read) {
  try {
    read();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

inline bool runPose(std::string_view data) {
  return acceptedOrRejected([&] {
    const sim::Pose p = planner::parsePoseSpec(std::string(data), "fuzz", "pose");
    require(finitePose(p), "parsePoseSpec returned a non-finite or non-unit pose");
  });
}

inline bool runScenario(std::string_view data) {
  const std::string path = Scratch::get().write("fuzz_scenario.yaml", data);
  return acceptedOrRejected([&] {
    const planner::Scenario s = planner::loadScenario(path);
    require(finitePose(s.ringStart) && finitePose(s.ringGoal), "ring start/goal not a finite unit pose");
    require(!s.hasCardPose || finitePose(s.cardPose), "card_pose not a finite unit pose");
    for (const auto& o : s.obstacles) require(finitePose(o.pose), "obstacle pose not a finite unit pose");
  });
}

inline bool runRoadmap(std::string_view data) {
  const std::string path = Scratch::get().write("fuzz_roadmap.yaml", data);
  return acceptedOrRejected([&] {
    const planner::Roadmap r = planner::Roadmap::load(path);
    for (int v = 0; v < r.vertexCount(); ++v) require(finitePose(r.vertex(v)), "roadmap vertex not finite");
    for (const auto& e : r.edges())
      require(e.a >= 0 && e.b >= 0 && e.a < r.vertexCount() && e.b < r.vertexCount() && e.a != e.b,
              "roadmap edge out of range");
  });
}

inline bool runPlan(std::string_view data) {
  const std::string path = Scratch::get().write("fuzz_plan.json", data);
  return acceptedOrRejected([&] {
    const plan::Plan p = plan::readPlan(path);
    require(!p.samples.empty(), "accepted a plan without samples");
  });
}

// Target name (as in fuzz/corpus/<name>/ and fuzz/regressions/<name>/) to reader.
inline bool runTarget(std::string_view target, std::string_view data) {
  if (target == "fuzz_pose") return runPose(data);
  if (target == "fuzz_scenario") return runScenario(data);
  if (target == "fuzz_roadmap") return runRoadmap(data);
  if (target == "fuzz_plan") return runPlan(data);
  throw std::invalid_argument("unknown fuzz target '" + std::string(target) + "'");
}

// The libFuzzer body: an expected outcome returns 0; anything else aborts with the reason.
inline int fuzzOne(std::string_view target, const uint8_t* data, size_t size) {
  try {
    runTarget(target, std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%.*s: unexpected %s\n", static_cast<int>(target.size()), target.data(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%.*s: unexpected non-std exception\n", static_cast<int>(target.size()), target.data());
    std::abort();
  }
  return 0;
}

}  // namespace tangle::fuzz
