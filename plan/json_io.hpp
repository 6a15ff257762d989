#pragma once
// Checked reads of JSON fields and whole JSON files, for the readers of plan.json and
// report.json: every problem is InputError(where, field, reason) with field a JSON path.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/pose.hpp"

namespace tangle::plan::json_io {

using nlohmann::json;

std::string indexed(const std::string& name, std::size_t i);  // "samples[3]"
const json& member(const json& obj, const std::string& key, const std::string& where, const std::string& path);
double number(const json& v, const std::string& where, const std::string& path);  // finite
std::string string(const json& v, const std::string& where, const std::string& path);
std::int64_t integer(const json& v, const std::string& where, const std::string& path);
bool boolean(const json& v, const std::string& where, const std::string& path);
std::vector<double> numbers(const json& v, const std::string& where, const std::string& path);  // finite
sim::Pose pose7(const json& v, const std::string& where, const std::string& path);  // x,y,z,qw,qx,qy,qz

// The file parsed; "cannot open <what>" or "not valid JSON: ..." as InputError(path, "", ...).
json readFile(const std::string& path, const std::string& what);
// Written to path.tmp and renamed over `path`, so no reader sees a half-written file.
void writeFile(const std::string& path, const json& j);

}  // namespace tangle::plan::json_io
