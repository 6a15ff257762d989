// Replays the inputs the fuzzers found (fuzz/regressions/<target>/) and the seed corpora
// (fuzz/corpus/<target>/) through the same readers the fuzzers drive (fuzz/readers.hpp), in the
// normal build: every input must be accepted or rejected with InputError — never a crash,
// another exception, or an accepted value that breaks the reader's invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/readers.hpp"
#include "tests/test_util.hpp"

namespace {

using testutil::slurp;

namespace fs = std::filesystem;

const std::vector<std::string> kTargets = {"fuzz_scenario", "fuzz_roadmap", "fuzz_plan", "fuzz_pose"};

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Runs every file under root/<target>/; returns how many were accepted.
int replay(const fs::path& root, const std::string& target, int* files) {
  int accepted = 0;
  *files = 0;
  for (const auto& f : filesIn(root / target)) {
    ++*files;
    SCOPED_TRACE(f.string());
    try {
      accepted += tangle::fuzz::runTarget(target, slurp(f)) ? 1 : 0;
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
  return accepted;
}

const fs::path kFuzz = fs::path(TANGLE_SOURCE_DIR) / "fuzz";

}  // namespace

TEST(FuzzRegressions, EveryKeptCrashInputIsAcceptedOrAnInputError) {
  int total = 0;
  for (const auto& t : kTargets) {
    int files = 0;
    replay(kFuzz / "regressions", t, &files);
    total += files;
  }
  EXPECT_GT(total, 0) << "fuzz/regressions/ holds no inputs";
}

TEST(FuzzRegressions, EverySeedCorpusStartsFromAValidInput) {
  for (const auto& t : kTargets) {
    int files = 0;
    const int accepted = replay(kFuzz / "corpus", t, &files);
    EXPECT_GT(files, 0) << "fuzz/corpus/" << t << " is empty";
    EXPECT_GT(accepted, 0) << "no seed in fuzz/corpus/" << t << " is accepted: the fuzzer would start "
                           << "from rejected inputs only (refresh the seeds from the shipped files)";
  }
}

TEST(FuzzRegressions, ShippedScenariosLoadThroughTheFuzzScratchLayout) {
  // The scenario fuzzer writes its input next to links to models/ and scenarios/roadmaps/; the
  // shipped scenarios must load from there, or the fuzzer never gets past the file checks.
  for (const auto& f : filesIn(fs::path(TANGLE_SOURCE_DIR) / "scenarios")) {
    if (f.extension() != ".yaml") continue;
    SCOPED_TRACE(f.string());
    EXPECT_TRUE(tangle::fuzz::runScenario(slurp(f)));
  }
}
