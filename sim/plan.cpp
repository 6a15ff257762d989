#include "sim/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/error.hpp"

namespace tangle::sim {
namespace {

using nlohmann::json;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string typeName(const json& v) { return v.type_name(); }

const json& member(const json& obj, const std::string& key, const std::string& where,
                   const std::string& path) {
  const auto it = obj.find(key);
  if (it == obj.end()) throw InputError(where, path, "missing");
  return *it;
}

std::string indexed(const std::string& name, size_t i) { return name + "[" + std::to_string(i) + "]"; }

double number(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_number()) throw InputError(where, path, "expected a number, got " + typeName(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(where, path, "not a finite number");
  return x;
}

std::string string(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_string()) throw InputError(where, path, "expected a string, got " + typeName(v));
  return v.get<std::string>();
}

std::int64_t integer(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_number_integer())
    throw InputError(where, path, "expected an integer, got " + typeName(v));
  return v.get<std::int64_t>();
}

std::vector<double> numbers(const json& v, const std::string& where, const std::string& path) {
  if (!v.is_array()) throw InputError(where, path, "expected an array of numbers, got " + typeName(v));
  std::vector<double> out;
  out.reserve(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const json& x = v[i];
    if (!x.is_number())
      throw InputError(where, path, "value " + std::to_string(i) + " is " + typeName(x) +
                                        ", not a number");
    const double d = x.get<double>();
    if (!std::isfinite(d))
      throw InputError(where, path, "value " + std::to_string(i) + " is not a finite number");
    out.push_back(d);
  }
  return out;
}

Pose pose7(const json& v, const std::string& where, const std::string& path) {
  const std::vector<double> a = numbers(v, where, path);
  if (a.size() != 7)
    throw InputError(where, path, "expected 7 numbers x,y,z,qw,qx,qy,qz, got " +
                                      std::to_string(a.size()));
  return parsePose7(a, where, path);
}

Holder parseHolder(const std::string& s, const std::string& where, const std::string& path) {
  if (s == "none") return Holder::None;
  if (s == "right") return Holder::Right;
  if (s == "left") return Holder::Left;
  if (s == "both") return Holder::Both;
  throw InputError(where, path, "unknown holder '" + s + "' (none, right, left, both)");
}

Arm parseArm(const std::string& s, const std::string& where, const std::string& path) {
  if (s == "right") return Arm::Right;
  if (s == "left") return Arm::Left;
  throw InputError(where, path, "unknown arm '" + s + "' (right, left)");
}

EventType parseEventType(const std::string& s, const std::string& where, const std::string& path) {
  if (s == "grasp") return EventType::Grasp;
  if (s == "release") return EventType::Release;
  throw InputError(where, path, "unknown event type '" + s + "' (grasp, release)");
}

RingSupport parseSupport(const std::string& s, const std::string& where, const std::string& path) {
  if (s == "fixture") return RingSupport::Fixture;
  if (s == "resting") return RingSupport::Resting;
  throw InputError(where, path, "unknown support '" + s + "' (fixture, resting)");
}

Holder withArm(Holder h, Arm a, bool holding) {
  bool r = holds(h, Arm::Right), l = holds(h, Arm::Left);
  (a == Arm::Right ? r : l) = holding;
  if (r && l) return Holder::Both;
  if (r) return Holder::Right;
  if (l) return Holder::Left;
  return Holder::None;
}

}  // namespace

std::string holderName(Holder h) {
  switch (h) {
    case Holder::None: return "none";
    case Holder::Right: return "right";
    case Holder::Left: return "left";
    case Holder::Both: return "both";
  }
  return "?";
}
std::string armName(Arm a) { return a == Arm::Right ? "right" : "left"; }
std::string eventTypeName(EventType e) { return e == EventType::Grasp ? "grasp" : "release"; }
std::string supportName(RingSupport s) { return s == RingSupport::Fixture ? "fixture" : "resting"; }
bool holds(Holder h, Arm a) {
  return h == Holder::Both || (a == Arm::Right ? h == Holder::Right : h == Holder::Left);
}

const std::vector<std::string>& planPhases() {
  static const std::vector<std::string> p = {"approach", "grasp",   "ring", "handoff",
                                             "release",  "retreat", "rest"};
  return p;
}

const std::vector<std::string>& planJointNames() {
  static const std::vector<std::string> names = [] {
    const char* arm[] = {"shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex",
                         "forearm_roll", "wrist_flex",    "wrist_roll"};
    const char* finger[] = {"l_finger", "l_finger_tip", "r_finger", "r_finger_tip"};
    std::vector<std::string> n;
    for (const char* s : {"r", "l"})
      for (const char* j : arm) n.push_back(std::string(s) + "_" + j + "_joint");
    for (const char* s : {"r", "l"})
      for (const char* j : finger) n.push_back(std::string(s) + "_gripper_" + j + "_joint");
    return n;
  }();
  return names;
}

int Plan::jointIndex(const std::string& name) const {
  const auto it = std::find(joints.begin(), joints.end(), name);
  return it == joints.end() ? -1 : static_cast<int>(it - joints.begin());
}

void validatePlan(const Plan& p, const std::string& where, const PlanCheckOptions& o) {
  if (p.version != 1)
    throw InputError(where, "version", "unsupported version " + std::to_string(p.version) + " (expected 1)");
  if (p.model.empty()) throw InputError(where, "model", "empty");
  if (p.graspSwitches < 0) throw InputError(where, "grasp_switches", "negative");

  // Joints: known names, no duplicates, everything the executor drives present.
  const auto& known = planJointNames();
  std::set<std::string> seen;
  for (size_t i = 0; i < p.joints.size(); ++i) {
    const std::string& n = p.joints[i];
    if (std::find(known.begin(), known.end(), n) == known.end())
      throw InputError(where, indexed("joints", i),
                       "unknown joint name '" + n + "' (a plan lists PR2 arm and finger joints)");
    if (!seen.insert(n).second) throw InputError(where, indexed("joints", i), "duplicate joint '" + n + "'");
  }
  for (size_t k = 0; k < 14; ++k)
    if (!seen.count(known[k])) throw InputError(where, "joints", "arm joint '" + known[k] + "' missing");
  for (const char* g : {"r_gripper_l_finger_joint", "l_gripper_l_finger_joint"})
    if (!seen.count(g)) throw InputError(where, "joints", std::string("gripper joint '") + g + "' missing");

  auto checkPose = [&](const Pose& x, const std::string& path) {
    if (!x.p.allFinite() || !x.q.coeffs().allFinite())
      throw InputError(where, path, "not finite");
    if (std::abs(x.q.norm() - 1.0) > 1e-6) throw InputError(where, path, "quaternion not normalised");
  };
  checkPose(p.startRing, "start_ring");
  checkPose(p.goalRing, "goal_ring");

  // Samples.
  if (p.samples.empty()) throw InputError(where, "samples", "no samples");
  const auto& phases = planPhases();
  const size_t nj = p.joints.size();
  for (size_t i = 0; i < p.samples.size(); ++i) {
    const PlanSample& s = p.samples[i];
    const std::string at = indexed("samples", i);
    if (!std::isfinite(s.t)) throw InputError(where, at + ".t", "not a finite number");
    if (s.t < 0) throw InputError(where, at + ".t", "negative time " + fmt(s.t));
    if (i > 0 && s.t < p.samples[i - 1].t)
      throw InputError(where, at + ".t", "time goes backwards: " + fmt(s.t) + " after " +
                                             fmt(p.samples[i - 1].t));
    if (s.q.size() != nj)
      throw InputError(where, at + ".q", "has " + std::to_string(s.q.size()) + " values, joints lists " +
                                             std::to_string(nj));
    for (size_t k = 0; k < nj; ++k)
      if (!std::isfinite(s.q[k]))
        throw InputError(where, at + ".q", "value " + std::to_string(k) + " (" + p.joints[k] +
                                               ") is not a finite number");
    checkPose(s.ring, at + ".ring");
    if (std::find(phases.begin(), phases.end(), s.phase) == phases.end())
      throw InputError(where, at + ".phase", "unknown phase '" + s.phase + "'");
    if (o.checkSteps && i > 0) {
      const PlanSample& prev = p.samples[i - 1];
      const double slack = 1.0 + o.stepSlack;
      for (size_t k = 0; k < nj; ++k) {
        const double step = std::abs(s.q[k] - prev.q[k]);
        if (step > o.maxJointStep * slack)
          throw InputError(where, at + ".q", "joint " + p.joints[k] + " moves " + fmt(step) +
                                                 " rad from the previous sample (limit " +
                                                 fmt(o.maxJointStep) + ")");
      }
      const double dp = (s.ring.p - prev.ring.p).norm();
      const double da = angleBetween(s.ring.q, prev.ring.q);
      if (dp > o.maxRingStep * slack)
        throw InputError(where, at + ".ring", "the ring moves " + fmt(dp * 1e3) +
                                                  " mm from the previous sample (limit " +
                                                  fmt(o.maxRingStep * 1e3) + " mm)");
      if (da > o.maxRingAngleStep * slack)
        throw InputError(where, at + ".ring", "the ring turns " + fmt(da) +
                                                  " rad from the previous sample (limit " +
                                                  fmt(o.maxRingAngleStep) + ")");
    }
  }
  const auto endpoint = [&](const PlanSample& s, const Pose& ref, const std::string& at,
                            const std::string& name) {
    const double dp = (s.ring.p - ref.p).norm(), da = angleBetween(s.ring.q, ref.q);
    if (dp > o.endpointPosTol || da > o.endpointAngleTol)
      throw InputError(where, at + ".ring", "differs from " + name + " by " + fmt(dp * 1e3) +
                                                " mm / " + fmt(da) + " rad");
  };
  endpoint(p.samples.front(), p.startRing, "samples[0]", "start_ring");
  endpoint(p.samples.back(), p.goalRing, indexed("samples", p.samples.size() - 1), "goal_ring");

  // Events: time order, inside the motion, a consistent holding sequence.
  const double t0 = p.samples.front().t, t1 = p.samples.back().t;
  Holder state = Holder::None;
  int handoffs = 0;
  std::vector<Holder> after(p.events.size());
  for (size_t i = 0; i < p.events.size(); ++i) {
    const PlanEvent& e = p.events[i];
    const std::string at = indexed("events", i);
    if (!std::isfinite(e.t)) throw InputError(where, at + ".t", "not a finite number");
    if (i > 0 && e.t < p.events[i - 1].t)
      throw InputError(where, at + ".t", "events out of order: " + fmt(e.t) + " after " +
                                             fmt(p.events[i - 1].t));
    if (e.t < t0 || e.t > t1)
      throw InputError(where, at + ".t", "at " + fmt(e.t) + " s, outside the samples' time span [" +
                                             fmt(t0) + ", " + fmt(t1) + "]");
    if (e.grasp < 0 || e.grasp > 23)
      throw InputError(where, at + ".grasp", "grasp id " + std::to_string(e.grasp) + " outside 0..23");
    const bool had = holds(state, e.arm);
    if (e.type == EventType::Grasp && had)
      throw InputError(where, at, "grasp by the " + armName(e.arm) + " arm, which already holds the ring");
    if (e.type == EventType::Release && !had)
      throw InputError(where, at, "release by the " + armName(e.arm) + " arm, which does not hold the ring");
    if (e.type == EventType::Release && state == Holder::Both) ++handoffs;
    state = withArm(state, e.arm, e.type == EventType::Grasp);
    if (state == Holder::None && i + 1 < p.events.size())
      throw InputError(where, at, "leaves the ring unheld before the last event (a fixture or resting "
                                  "support exists only at the start and the goal)");
    after[i] = state;
  }
  if (state != Holder::None) throw InputError(where, "events", "the ring is still held at the end of the plan");
  if (handoffs != p.graspSwitches)
    throw InputError(where, "grasp_switches", std::to_string(p.graspSwitches) + " but the events contain " +
                                                  std::to_string(handoffs) + " hand-offs");

  // Holder of every sample against the events. At an event's own time either side is accepted.
  constexpr double eps = 1e-9;
  size_t before = 0;  // events with t < sample.t - eps
  for (size_t i = 0; i < p.samples.size(); ++i) {
    const PlanSample& s = p.samples[i];
    while (before < p.events.size() && p.events[before].t < s.t - eps) ++before;
    size_t upto = before;  // events with t <= sample.t + eps
    while (upto < p.events.size() && p.events[upto].t <= s.t + eps) ++upto;
    const Holder hb = before == 0 ? Holder::None : after[before - 1];
    const Holder ha = upto == 0 ? Holder::None : after[upto - 1];
    if (s.holder != hb && s.holder != ha)
      throw InputError(where, indexed("samples", i) + ".holder",
                       "is '" + holderName(s.holder) + "' but the events say '" + holderName(ha) +
                           "' at t = " + fmt(s.t));
  }
}

Plan parsePlan(const json& j, const std::string& where, const PlanCheckOptions& o) {
  if (!j.is_object()) throw InputError(where, "", "expected a JSON object, got " + typeName(j));
  Plan p;
  p.path = where;
  const std::string format = string(member(j, "format", where, "format"), where, "format");
  if (format != "tangle-plan") throw InputError(where, "format", "is '" + format + "', expected 'tangle-plan'");
  p.version = static_cast<int>(integer(member(j, "version", where, "version"), where, "version"));
  p.model = string(member(j, "model", where, "model"), where, "model");
  p.problem = string(member(j, "problem", where, "problem"), where, "problem");
  if (j.contains("scenario")) p.scenario = string(j["scenario"], where, "scenario");
  if (j.contains("strategy")) p.strategy = string(j["strategy"], where, "strategy");
  if (j.contains("seed")) p.seed = integer(j["seed"], where, "seed");
  const json& joints = member(j, "joints", where, "joints");
  if (!joints.is_array()) throw InputError(where, "joints", "expected an array of names, got " + typeName(joints));
  for (size_t i = 0; i < joints.size(); ++i) p.joints.push_back(string(joints[i], where, indexed("joints", i)));
  p.startRing = pose7(member(j, "start_ring", where, "start_ring"), where, "start_ring");
  p.goalRing = pose7(member(j, "goal_ring", where, "goal_ring"), where, "goal_ring");
  p.startSupport = parseSupport(string(member(j, "start_support", where, "start_support"), where, "start_support"),
                                where, "start_support");
  p.goalSupport = parseSupport(string(member(j, "goal_support", where, "goal_support"), where, "goal_support"),
                               where, "goal_support");
  const std::int64_t switches = integer(member(j, "grasp_switches", where, "grasp_switches"), where, "grasp_switches");
  if (switches < 0 || switches > 1000000) throw InputError(where, "grasp_switches", "out of range");
  p.graspSwitches = static_cast<int>(switches);

  const json& samples = member(j, "samples", where, "samples");
  if (!samples.is_array()) throw InputError(where, "samples", "expected an array, got " + typeName(samples));
  p.samples.reserve(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    const json& s = samples[i];
    const std::string at = indexed("samples", i);
    if (!s.is_object()) throw InputError(where, at, "expected an object, got " + typeName(s));
    PlanSample x;
    x.t = number(member(s, "t", where, at + ".t"), where, at + ".t");
    x.q = numbers(member(s, "q", where, at + ".q"), where, at + ".q");
    x.ring = pose7(member(s, "ring", where, at + ".ring"), where, at + ".ring");
    x.holder = parseHolder(string(member(s, "holder", where, at + ".holder"), where, at + ".holder"), where,
                           at + ".holder");
    x.phase = string(member(s, "phase", where, at + ".phase"), where, at + ".phase");
    p.samples.push_back(std::move(x));
  }
  const json& events = member(j, "events", where, "events");
  if (!events.is_array()) throw InputError(where, "events", "expected an array, got " + typeName(events));
  for (size_t i = 0; i < events.size(); ++i) {
    const json& e = events[i];
    const std::string at = indexed("events", i);
    if (!e.is_object()) throw InputError(where, at, "expected an object, got " + typeName(e));
    PlanEvent x;
    x.t = number(member(e, "t", where, at + ".t"), where, at + ".t");
    x.type = parseEventType(string(member(e, "type", where, at + ".type"), where, at + ".type"), where, at + ".type");
    x.arm = parseArm(string(member(e, "arm", where, at + ".arm"), where, at + ".arm"), where, at + ".arm");
    const std::int64_t g = integer(member(e, "grasp", where, at + ".grasp"), where, at + ".grasp");
    if (g < 0 || g > 23) throw InputError(where, at + ".grasp", "grasp id " + std::to_string(g) + " outside 0..23");
    x.grasp = static_cast<int>(g);
    if (e.contains("grasp_name")) x.graspName = string(e["grasp_name"], where, at + ".grasp_name");
    p.events.push_back(std::move(x));
  }
  validatePlan(p, where, o);
  return p;
}

Plan readPlan(const std::string& path, const PlanCheckOptions& o) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "", "cannot open the plan");
  json j;
  try {
    j = json::parse(f);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  return parsePlan(j, path, o);
}

json planToJson(const Plan& p) {
  json j;
  j["format"] = "tangle-plan";
  j["version"] = p.version;
  j["model"] = p.model;
  j["scenario"] = p.scenario;
  j["problem"] = p.problem;
  j["seed"] = p.seed;
  j["strategy"] = p.strategy;
  j["joints"] = p.joints;
  j["start_ring"] = p.startRing.toArray7();
  j["goal_ring"] = p.goalRing.toArray7();
  j["start_support"] = supportName(p.startSupport);
  j["goal_support"] = supportName(p.goalSupport);
  json samples = json::array();
  for (const PlanSample& s : p.samples)
    samples.push_back({{"t", s.t}, {"q", s.q}, {"ring", s.ring.toArray7()}, {"holder", holderName(s.holder)},
                       {"phase", s.phase}});
  j["samples"] = std::move(samples);
  json events = json::array();
  for (const PlanEvent& e : p.events)
    events.push_back({{"t", e.t}, {"type", eventTypeName(e.type)}, {"arm", armName(e.arm)}, {"grasp", e.grasp},
                      {"grasp_name", e.graspName}});
  j["events"] = std::move(events);
  j["grasp_switches"] = p.graspSwitches;
  return j;
}

void writePlan(const std::string& path, const Plan& p) {
  std::ofstream f(path);
  if (!f) throw InputError(path, "", "cannot write");
  f << planToJson(p).dump(1) << "\n";
  if (!f) throw InputError(path, "", "write failed");
}

}  // namespace tangle::sim
