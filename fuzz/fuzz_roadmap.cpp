// libFuzzer target: planner::Roadmap::load on a ring roadmap file (docs/roadmap-format.md).
// Accepted input or tangle::InputError are the expected outcomes (fuzz/readers.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz/readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return tangle::fuzz::fuzzOne("fuzz_roadmap", data, size);
}
