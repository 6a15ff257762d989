// libFuzzer target: planner::loadScenario on a scenario YAML file (docs/scenario-format.md).
// Accepted input or tangle::InputError are the expected outcomes (fuzz/readers.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz/readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return tangle::fuzz::fuzzOne("fuzz_scenario", data, size);
}
