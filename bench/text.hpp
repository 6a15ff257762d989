#pragma once
// Small text helpers of the benchmark's outputs and messages.
#include <filesystem>
#include <string>

namespace tangle::bench {

std::string oneLine(std::string s);                      // line breaks to spaces, no trailing space
std::string readText(const std::filesystem::path& p);    // "" if unreadable
std::string fmt(const char* format, double v);           // printf of one number
std::string secs(double v);                              // seconds with about three significant digits
std::string clock(double seconds);                       // "1h02m03s", "4m05s", "6s"
// Written to p.tmp and renamed over p (no reader sees half a file); throws std::runtime_error.
void writeFile(const std::filesystem::path& p, const std::string& text);

}  // namespace tangle::bench
