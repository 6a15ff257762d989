// libFuzzer target: planner::parsePoseSpec on the raw string ("x,y,z[:rotations]" or 7 numbers).
// Accepted input or tangle::InputError are the expected outcomes (fuzz/readers.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz/readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return tangle::fuzz::fuzzOne("fuzz_pose", data, size);
}
