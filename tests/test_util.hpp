// Small helpers the test files share: whole-file reads and writes, and the start/goal linking
// numbers each problem asks for (the test side's own statement of the four problems).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace testutil {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// Linking numbers of the ring with hole_a / hole_b at the start (a0, b0) and goal (a1, b1).
inline bool topologyOf(const std::string& problem, int a0, int b0, int a1, int b1) {
  const bool oneHole = std::abs(a0) + std::abs(b0) == 1;
  if (problem == "takeout") return oneHole && a1 == 0 && b1 == 0;
  if (problem == "flipreinsert") return oneHole && a1 == -a0 && b1 == -b0;
  if (problem == "changehole") return oneHole && std::abs(a1) + std::abs(b1) == 1 && (a0 != 0) != (a1 != 0);
  if (problem == "centerhook") return std::abs(a0) == 1 && b0 == -a0 && a1 == -a0 && b1 == -b0;
  return false;
}

}  // namespace testutil
