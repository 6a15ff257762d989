#include "plan/json_io.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/error.hpp"

namespace tangle::plan::json_io {

std::string indexed(const std::string& name, std::size_t i) { return name + "[" + std::to_string(i) + "]"; }

const json& member(const json& obj, const std::string& key, const std::string& where, const std::string& path) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(where, path, "missing");
  return *it;
}

double number(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_number()) throw InputError(where, path, std::string("expected a number, got ") + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(where, path, "not a finite number");
  return x;
}

std::string string(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_string()) throw InputError(where, path, std::string("expected a string, got ") + v.type_name());
  return v.get<std::string>();
}

std::int64_t integer(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_number_integer()) throw InputError(where, path, std::string("expected an integer, got ") + v.type_name());
  return v.get<std::int64_t>();
}

bool boolean(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_boolean()) throw InputError(where, path, std::string("expected true or false, got ") + v.type_name());
  return v.get<bool>();
}

std::vector<double> numbers(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_array())
    throw InputError(where, path, std::string("expected an array of numbers, got ") + v.type_name());
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& x = v[i];
    if (!x.is_number())
      throw InputError(where, path, "value " + std::to_string(i) + " is " + x.type_name() + ", not a number");
    const double d = x.get<double>();
    if (!std::isfinite(d)) throw InputError(where, path, "value " + std::to_string(i) + " is not a finite number");
    out.push_back(d);
  }
  return out;
}

sim::Pose pose7(const json& v, const std::string& where, const std::string& path) {
  const std::vector<double> a = numbers(v, where, path);
  if (a.size() != 7)
    throw InputError(where, path, "expected 7 numbers x,y,z,qw,qx,qy,qz, got " + std::to_string(a.size()));
  return sim::parsePose7(a, where, path);
}

json readFile(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "", "cannot open " + what);
  try {
    return json::parse(f);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

void writeFile(const std::string& path, const json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw InputError(path, "", "cannot write");
    f << j.dump(1) << "\n";
    if (!f) throw InputError(path, "", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path, "", "cannot write: " + ec.message());
}

}  // namespace tangle::plan::json_io
