#include "planner/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "sim/error.hpp"

namespace tangle::planner {

namespace fs = std::filesystem;

std::string problemName(Problem p) {
  switch (p) {
    case Problem::TakeOut: return "TakeOut";
    case Problem::FlipReinsert: return "FlipReinsert";
    case Problem::ChangeHole: return "ChangeHole";
    case Problem::CenterHook: return "CenterHook";
  }
  return "?";
}

GraspSet graspSetFor(const Scenario& s) {
  if (s.graspSet) return *s.graspSet;
  return s.startSupport == Support::Resting || s.goalSupport == Support::Resting ? GraspSet::Faces : GraspSet::Paper;
}

Support parseSupport(const std::string& word, const std::string& where, const std::string& field) {
  if (word == "real") return Support::Resting;
  if (word == "resting" || word == "fixture") return plan::parseName<Support>(word, where, field);
  throw InputError(where, field, "unknown support '" + word + "' (real, resting or fixture)");
}

std::pair<Support, Support> parseSupportPair(const std::string& spec, const std::string& where, const std::string& field) {
  const auto comma = spec.find(',');
  const Support start = parseSupport(spec.substr(0, comma), where, field);
  return {start, comma == std::string::npos ? start : parseSupport(spec.substr(comma + 1), where, field)};
}

sim::Pose parsePoseSpec(const std::string& spec, const std::string& where, const std::string& field) {
  const auto colon = spec.find(':');
  const std::string nums = spec.substr(0, colon);
  std::vector<double> v;
  std::stringstream ss(nums);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (tok.empty() || end == tok.c_str() || *end != '\0')
      throw InputError(where, field, "'" + tok + "' is not a number in pose '" + spec + "'");
    v.push_back(x);
  }
  if (colon == std::string::npos && v.size() == 7) return sim::parsePose7(v, where, field);
  if (v.size() != 3)
    throw InputError(where, field, "pose '" + spec + "' must be x,y,z,qw,qx,qy,qz or x,y,z[:rotations]");
  for (double x : v)
    if (!std::isfinite(x)) throw InputError(where, field, "pose has a NaN or infinite number");
  sim::Pose p;
  p.p = Eigen::Vector3d(v[0], v[1], v[2]);
  if (colon != std::string::npos) {
    const std::string rot = spec.substr(colon + 1);
    size_t i = 0;
    if (rot.empty()) throw InputError(where, field, "empty rotation after ':' in '" + spec + "'");
    while (i < rot.size()) {
      const char axis = rot[i];
      if (axis != 'x' && axis != 'y' && axis != 'z')
        throw InputError(where, field, std::string("rotation axis '") + axis + "' in '" + spec +
                                           "' (expected x, y or z followed by degrees)");
      const char* begin = rot.c_str() + i + 1;
      char* end = nullptr;
      const double deg = std::strtod(begin, &end);
      if (end == begin || !std::isfinite(deg * M_PI / 180.0))  // 1e308 degrees overflows to inf rad
        throw InputError(where, field, "rotation about " + std::string(1, axis) + " needs degrees in '" + spec + "'");
      const Eigen::Vector3d ax = axis == 'x' ? Eigen::Vector3d::UnitX() : axis == 'y' ? Eigen::Vector3d::UnitY()
                                                                                       : Eigen::Vector3d::UnitZ();
      p.q = (p.q * sim::axisAngle(ax, deg * M_PI / 180.0)).normalized();
      i = static_cast<size_t>(end - rot.c_str());
    }
  }
  return p;
}

namespace {

struct Reader {
  std::string path;

  YAML::Node need(const YAML::Node& n, const std::string& key, const std::string& field) const {
    if (!n.IsMap() || !n[key]) throw InputError(path, field, "missing");
    return n[key];
  }
  std::string str(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) throw InputError(path, field, "must be a string");
    return n.as<std::string>();
  }
  double number(const YAML::Node& n, const std::string& field) const {
    double x = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, x) || !std::isfinite(x))
      throw InputError(path, field, "must be a finite number");
    return x;
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence()) throw InputError(path, field, "must be a list of numbers");
    std::vector<double> v;
    for (size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], field + "[" + std::to_string(i) + "]"));
    return v;
  }
  sim::Pose pose(const YAML::Node& n, const std::string& field) const {
    if (n.IsScalar()) return parsePoseSpec(n.as<std::string>(), path, field);
    return sim::parsePose7(numbers(n, field), path, field);
  }
  std::string file(const YAML::Node& n, const std::string& field, bool mustExist = true) const {
    const fs::path p = fs::path(path).parent_path() / str(n, field);
    // Non-throwing overloads: a name that is too long or loops is bad input, not filesystem_error.
    std::error_code ec;
    if (mustExist && !fs::is_regular_file(p, ec)) throw InputError(path, field, "file '" + p.string() + "' does not exist");
    const fs::path canonical = fs::weakly_canonical(p, ec);
    if (ec) throw InputError(path, field, "file '" + p.string() + "': " + ec.message());
    return canonical.string();
  }
  Support support(const YAML::Node& n, const std::string& field) const { return parseSupport(str(n, field), path, field); }
};

}  // namespace

namespace {

Scenario readScenario(const std::string& path, const YAML::Node& root) {
  if (!root.IsMap()) throw InputError(path, "", "must be a YAML map");
  Reader r{path};
  Scenario s;
  s.path = path;
  static const char* known[] = {"name", "problem", "description", "scene_model", "object_model", "roadmap",
                                "card_pose", "ring", "planning", "obstacles", "camera"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      throw InputError(path, key, "unknown field");
  }
  s.name = r.str(r.need(root, "name", "name"), "name");
  const std::string problem = r.str(r.need(root, "problem", "problem"), "problem");
  if (problem == "TakeOut") s.problem = Problem::TakeOut;
  else if (problem == "FlipReinsert") s.problem = Problem::FlipReinsert;
  else if (problem == "ChangeHole") s.problem = Problem::ChangeHole;
  else if (problem == "CenterHook") s.problem = Problem::CenterHook;
  else throw InputError(path, "problem", "unknown problem '" + problem + "' (TakeOut, FlipReinsert, ChangeHole, CenterHook)");
  if (root["description"]) s.description = r.str(root["description"], "description");
  if (root["camera"]) s.camera = r.str(root["camera"], "camera");
  s.sceneModel = r.file(r.need(root, "scene_model", "scene_model"), "scene_model");
  s.objectModel = r.file(r.need(root, "object_model", "object_model"), "object_model");
  s.roadmap = r.file(r.need(root, "roadmap", "roadmap"), "roadmap");
  if (root["card_pose"]) {
    s.cardPose = r.pose(root["card_pose"], "card_pose");
    s.hasCardPose = true;
  }
  const YAML::Node ring = r.need(root, "ring", "ring");
  if (!ring.IsMap()) throw InputError(path, "ring", "must be a map with start and goal");
  s.ringStart = r.pose(r.need(ring, "start", "ring.start"), "ring.start");
  s.ringGoal = r.pose(r.need(ring, "goal", "ring.goal"), "ring.goal");
  if (ring["support"]) s.startSupport = s.goalSupport = r.support(ring["support"], "ring.support");
  if (ring["start_support"]) s.startSupport = r.support(ring["start_support"], "ring.start_support");
  if (ring["goal_support"]) s.goalSupport = r.support(ring["goal_support"], "ring.goal_support");
  if (const YAML::Node pl = root["planning"]) {
    if (!pl.IsMap()) throw InputError(path, "planning", "must be a map (resolution, time_limit, grasps)");
    if (pl["resolution"]) s.resolution = r.number(pl["resolution"], "planning.resolution");
    if (pl["time_limit"]) s.timeLimit = r.number(pl["time_limit"], "planning.time_limit");
    if (pl["grasps"]) s.graspSet = plan::parseName<GraspSet>(r.str(pl["grasps"], "planning.grasps"), path, "planning.grasps");
  }
  if (!(s.resolution > 0 && s.resolution <= 0.01))
    throw InputError(path, "planning.resolution", "must be in (0, 0.01] m");
  if (!(s.timeLimit > 0)) throw InputError(path, "planning.time_limit", "must be positive");
  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) throw InputError(path, "obstacles", "must be a list");
    for (size_t i = 0; i < obs.size(); ++i) {
      const std::string f = "obstacles[" + std::to_string(i) + "]";
      if (!obs[i].IsMap()) throw InputError(path, f, "must be a map (name, type, frame, pose, size)");
      Obstacle o;
      o.name = r.str(r.need(obs[i], "name", f + ".name"), f + ".name");
      // The name goes into generated MJCF (obstacle_<name>): keep it to identifier characters.
      const bool plain = !o.name.empty() && std::all_of(o.name.begin(), o.name.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_' || c == '-' || c == '.';
      });
      if (!plain) throw InputError(path, f + ".name", "'" + o.name + "' must be letters, digits, '_', '-' or '.'");
      const std::string kind = r.str(r.need(obs[i], "type", f + ".type"), f + ".type");
      if (kind == "box") o.kind = Obstacle::Kind::Box;
      else if (kind == "capsule") o.kind = Obstacle::Kind::Capsule;
      else throw InputError(path, f + ".type", "unknown obstacle type '" + kind + "' (box or capsule)");
      o.pose = r.pose(r.need(obs[i], "pose", f + ".pose"), f + ".pose");
      if (obs[i]["frame"]) {
        const std::string fr = r.str(obs[i]["frame"], f + ".frame");
        if (fr != "world" && fr != "card") throw InputError(path, f + ".frame", "must be world or card");
        o.inCardFrame = fr == "card";
      }
      o.size = r.numbers(r.need(obs[i], "size", f + ".size"), f + ".size");
      const size_t want = o.kind == Obstacle::Kind::Box ? 3 : 2;
      if (o.size.size() != want)
        throw InputError(path, f + ".size", kind + " needs " + std::to_string(want) + " sizes");
      for (double x : o.size)
        if (!(x > 0)) throw InputError(path, f + ".size", "sizes must be positive");
      for (const auto& other : s.obstacles)
        if (other.name == o.name) throw InputError(path, f + ".name", "duplicate obstacle name '" + o.name + "'");
      s.obstacles.push_back(std::move(o));
    }
  }
  return s;
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", "YAML error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  try {
    return readScenario(path, root);
  } catch (const YAML::Exception& e) {  // a shape the field checks did not foresee (e.g. a map as a key)
    throw InputError(path, "", "unexpected YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::string obstacleXml(const Scenario& s, const sim::Pose& cardWorld) {
  std::ostringstream out;
  out.precision(17);
  for (const auto& o : s.obstacles) {
    const sim::Pose w = o.inCardFrame ? cardWorld * o.pose : o.pose;
    out << "    <body name=\"obstacle_" << o.name << "\" pos=\"" << w.p.x() << " " << w.p.y() << " " << w.p.z()
        << "\" quat=\"" << w.q.w() << " " << w.q.x() << " " << w.q.y() << " " << w.q.z() << "\">\n"
        << "      <geom name=\"obstacle_" << o.name << "\" type=\"" << (o.kind == Obstacle::Kind::Box ? "box" : "capsule")
        << "\" size=\"";
    for (size_t i = 0; i < o.size.size(); ++i) out << (i ? " " : "") << o.size[i];
    out << "\" contype=\"1\" conaffinity=\"1\" rgba=\"0.3 0.5 0.9 0.6\"/>\n    </body>\n";
  }
  return out.str();
}

}  // namespace tangle::planner
