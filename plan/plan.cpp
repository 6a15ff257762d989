#include "plan/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "plan/json_io.hpp"
#include "sim/error.hpp"

namespace tangle::plan {
namespace {

using nlohmann::json;
using json_io::indexed;
using json_io::integer;
using json_io::member;
using json_io::number;
using json_io::pose7;
using json_io::string;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string typeName(const json& v) { return v.type_name(); }

// Joints: known names, no duplicates, everything the executor drives present.
void checkJoints(const Plan& p, const std::string& where) {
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
}

void checkPose(const sim::Pose& x, const std::string& where, const std::string& path) {
  if (!x.p.allFinite() || !x.q.coeffs().allFinite()) throw InputError(where, path, "not finite");
  if (std::abs(x.q.norm() - 1.0) > 1e-6) throw InputError(where, path, "quaternion not normalised");
}

// Sample i against the one before it: the contract's step bounds.
void checkStep(const Plan& p, size_t i, const std::string& where, const CheckOptions& o) {
  const Sample& s = p.samples[i];
  const Sample& prev = p.samples[i - 1];
  const std::string at = indexed("samples", i);
  const double slack = 1.0 + o.stepSlack;
  for (size_t k = 0; k < p.joints.size(); ++k) {
    const double step = std::abs(s.q[k] - prev.q[k]);
    if (step > o.maxJointStep * slack)
      throw InputError(where, at + ".q", "joint " + p.joints[k] + " moves " + fmt(step) +
                                             " rad from the previous sample (limit " + fmt(o.maxJointStep) + ")");
  }
  const double dp = (s.ring.p - prev.ring.p).norm();
  const double da = sim::angleBetween(s.ring.q, prev.ring.q);
  if (dp > o.maxRingStep * slack)
    throw InputError(where, at + ".ring", "the ring moves " + fmt(dp * 1e3) + " mm from the previous sample (limit " +
                                              fmt(o.maxRingStep * 1e3) + " mm)");
  if (da > o.maxRingAngleStep * slack)
    throw InputError(where, at + ".ring", "the ring turns " + fmt(da) + " rad from the previous sample (limit " +
                                              fmt(o.maxRingAngleStep) + ")");
}

void checkSamples(const Plan& p, const std::string& where, const CheckOptions& o) {
  if (p.samples.empty()) throw InputError(where, "samples", "no samples");
  const size_t nj = p.joints.size();
  for (size_t i = 0; i < p.samples.size(); ++i) {
    const Sample& s = p.samples[i];
    const std::string at = indexed("samples", i);
    if (!std::isfinite(s.t)) throw InputError(where, at + ".t", "not a finite number");
    if (s.t < 0) throw InputError(where, at + ".t", "negative time " + fmt(s.t));
    if (i > 0 && s.t < p.samples[i - 1].t)
      throw InputError(where, at + ".t", "time goes backwards: " + fmt(s.t) + " after " + fmt(p.samples[i - 1].t));
    if (s.q.size() != nj)
      throw InputError(where, at + ".q",
                       "has " + std::to_string(s.q.size()) + " values, joints lists " + std::to_string(nj));
    for (size_t k = 0; k < nj; ++k)
      if (!std::isfinite(s.q[k]))
        throw InputError(where, at + ".q",
                         "value " + std::to_string(k) + " (" + p.joints[k] + ") is not a finite number");
    checkPose(s.ring, where, at + ".ring");
    if (!fromName<Phase>(name(s.phase))) throw InputError(where, at + ".phase", "not a phase");
    if (o.checkSteps && i > 0) checkStep(p, i, where, o);
  }
  const auto endpoint = [&](const Sample& s, const sim::Pose& ref, const std::string& at, const std::string& what) {
    const double dp = (s.ring.p - ref.p).norm(), da = sim::angleBetween(s.ring.q, ref.q);
    if (dp > o.endpointPosTol || da > o.endpointAngleTol)
      throw InputError(where, at + ".ring",
                       "differs from " + what + " by " + fmt(dp * 1e3) + " mm / " + fmt(da) + " rad");
  };
  endpoint(p.samples.front(), p.startRing, "samples[0]", "start_ring");
  endpoint(p.samples.back(), p.goalRing, indexed("samples", p.samples.size() - 1), "goal_ring");
}

// Events: time order, inside the motion, a consistent holding sequence from o.initial to unheld.
// Returns the holder after each event.
std::vector<Holder> checkEvents(const Plan& p, const std::string& where, const CheckOptions& o) {
  const double t0 = p.samples.front().t, t1 = p.samples.back().t;
  Hold state = o.initial;
  int handoffs = 0;  // grasps while the other arm holds: each starts one hand-off
  std::vector<Holder> after(p.events.size());
  for (size_t i = 0; i < p.events.size(); ++i) {
    const Event& e = p.events[i];
    const std::string at = indexed("events", i);
    if (!std::isfinite(e.t)) throw InputError(where, at + ".t", "not a finite number");
    if (i > 0 && e.t < p.events[i - 1].t)
      throw InputError(where, at + ".t", "events out of order: " + fmt(e.t) + " after " + fmt(p.events[i - 1].t));
    if (e.t < t0 || e.t > t1)
      throw InputError(where, at + ".t", "at " + fmt(e.t) + " s, outside the samples' time span [" + fmt(t0) +
                                             ", " + fmt(t1) + "]");
    if (e.grasp < 0 || e.grasp > 23)
      throw InputError(where, at + ".grasp", "grasp id " + std::to_string(e.grasp) + " outside 0..23");
    const bool had = state.holds(e.arm);
    const std::string arm(name(e.arm));
    if (e.type == EventType::Grasp && had)
      throw InputError(where, at, "grasp by the " + arm + " arm, which already holds the ring");
    if (e.type == EventType::Release && !had)
      throw InputError(where, at, "release by the " + arm + " arm, which does not hold the ring");
    if (e.type == EventType::Grasp && state.holds(other(e.arm))) ++handoffs;
    state.apply(e.type, e.arm, e.grasp);
    if (state.holder == Holder::None && i + 1 < p.events.size())
      throw InputError(where, at, "leaves the ring unheld before the last event (a fixture or resting "
                                  "support exists only at the start and the goal)");
    after[i] = state.holder;
  }
  if (state.holder != Holder::None) throw InputError(where, "events", "the ring is still held at the end of the plan");
  if (handoffs != p.graspSwitches)
    throw InputError(where, "grasp_switches", std::to_string(p.graspSwitches) + " but the events contain " +
                                                  std::to_string(handoffs) + " hand-offs");
  return after;
}

// Holder of every sample against the events. At an event's own time either side is accepted.
void checkSampleHolders(const Plan& p, const std::vector<Holder>& after, const std::string& where,
                        const CheckOptions& o) {
  constexpr double eps = 1e-9;
  size_t before = 0;  // events with t < sample.t - eps
  for (size_t i = 0; i < p.samples.size(); ++i) {
    const Sample& s = p.samples[i];
    while (before < p.events.size() && p.events[before].t < s.t - eps) ++before;
    size_t upto = before;  // events with t <= sample.t + eps
    while (upto < p.events.size() && p.events[upto].t <= s.t + eps) ++upto;
    const Holder hb = before == 0 ? o.initial.holder : after[before - 1];
    const Holder ha = upto == 0 ? o.initial.holder : after[upto - 1];
    if (s.holder != hb && s.holder != ha)
      throw InputError(where, indexed("samples", i) + ".holder",
                       "is '" + nameString(s.holder) + "' but the events say '" + nameString(ha) + "' at t = " + fmt(s.t));
  }
}

}  // namespace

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

const sim::Pose& Plan::restingGoal() const {
  for (const SupportContact& c : supportContacts)
    if (c.segment == "drop") return c.settled;
  return goalRing;
}

int Plan::jointIndex(const std::string& name) const {
  const auto it = std::find(joints.begin(), joints.end(), name);
  return it == joints.end() ? -1 : static_cast<int>(it - joints.begin());
}

void validatePlan(const Plan& p, const std::string& where, const CheckOptions& o) {
  if (p.version != 1)
    throw InputError(where, "version", "unsupported version " + std::to_string(p.version) + " (expected 1)");
  if (p.model.empty()) throw InputError(where, "model", "empty");
  if (p.graspSwitches < 0) throw InputError(where, "grasp_switches", "negative");
  checkJoints(p, where);
  checkPose(p.startRing, where, "start_ring");
  checkPose(p.goalRing, where, "goal_ring");
  checkSamples(p, where, o);
  checkSampleHolders(p, checkEvents(p, where, o), where, o);
  for (size_t i = 0; i < p.supportContacts.size(); ++i) {
    const SupportContact& c = p.supportContacts[i];
    const std::string at = indexed("support_contacts", i);
    const bool lift = c.segment == "lift";
    if (!lift && c.segment != "drop") throw InputError(where, at + ".segment", "is '" + c.segment + "', expected lift or drop");
    if ((lift ? p.startSupport : p.goalSupport) != Support::Resting)
      throw InputError(where, at + ".segment", "a " + c.segment + " needs a resting support at that end");
    const int last = static_cast<int>(p.samples.size()) - 1;
    if (c.from < 0 || c.to < c.from || c.to > last || (lift && c.from != 0) || (!lift && (c.from != last || c.to != last)))
      throw InputError(where, at, "samples [" + std::to_string(c.from) + ", " + std::to_string(c.to) +
                                      "] are not a stretch at the " + (lift ? "start" : "end") + " of the plan");
    if (!(c.maxDepth >= 0 && c.maxDepth <= kMaxSupportDepth))
      throw InputError(where, at + ".max_depth_m", "must be in [0, " + fmt(kMaxSupportDepth) + "] m");
    checkPose(c.settled, where, at + ".settled");
    checkPose(c.free, where, at + ".free");
  }
}

namespace {

Sample parseSample(const json& s, const std::string& where, const std::string& at) {
  if (!s.is_object()) throw InputError(where, at, "expected an object, got " + typeName(s));
  Sample x;
  x.t = number(member(s, "t", where, at + ".t"), where, at + ".t");
  x.q = json_io::numbers(member(s, "q", where, at + ".q"), where, at + ".q");
  x.ring = pose7(member(s, "ring", where, at + ".ring"), where, at + ".ring");
  x.holder = parseName<Holder>(string(member(s, "holder", where, at + ".holder"), where, at + ".holder"), where,
                               at + ".holder");
  x.phase = parseName<Phase>(string(member(s, "phase", where, at + ".phase"), where, at + ".phase"), where,
                             at + ".phase");
  return x;
}

Event parseEvent(const json& e, const std::string& where, const std::string& at) {
  if (!e.is_object()) throw InputError(where, at, "expected an object, got " + typeName(e));
  Event x;
  x.t = number(member(e, "t", where, at + ".t"), where, at + ".t");
  x.type = parseName<EventType>(string(member(e, "type", where, at + ".type"), where, at + ".type"), where,
                                at + ".type");
  x.arm = parseName<Arm>(string(member(e, "arm", where, at + ".arm"), where, at + ".arm"), where, at + ".arm");
  const std::int64_t g = integer(member(e, "grasp", where, at + ".grasp"), where, at + ".grasp");
  if (g < 0 || g > 23) throw InputError(where, at + ".grasp", "grasp id " + std::to_string(g) + " outside 0..23");
  x.grasp = static_cast<int>(g);
  if (e.contains("grasp_name")) x.graspName = string(e["grasp_name"], where, at + ".grasp_name");
  return x;
}

template <class T, class F>
std::vector<T> parseArray(const json& j, const std::string& key, const std::string& where, F parseOne) {
  const json& a = member(j, key, where, key);
  if (!a.is_array()) throw InputError(where, key, "expected an array, got " + typeName(a));
  std::vector<T> out;
  out.reserve(a.size());
  for (size_t i = 0; i < a.size(); ++i) out.push_back(parseOne(a[i], where, indexed(key, i)));
  return out;
}

}  // namespace

Plan parsePlan(const json& j, const std::string& where, const CheckOptions& o) {
  if (!j.is_object()) throw InputError(where, "", "expected a JSON object, got " + typeName(j));
  Plan p;
  p.path = where;
  const auto field = [&](const std::string& key) -> const json& { return member(j, key, where, key); };
  const std::string format = string(field("format"), where, "format");
  if (format != "tangle-plan") throw InputError(where, "format", "is '" + format + "', expected 'tangle-plan'");
  p.version = static_cast<int>(integer(field("version"), where, "version"));
  p.model = string(field("model"), where, "model");
  p.problem = string(field("problem"), where, "problem");
  if (j.contains("scenario")) p.scenario = string(j["scenario"], where, "scenario");
  if (j.contains("strategy")) p.strategy = string(j["strategy"], where, "strategy");
  if (j.contains("seed")) p.seed = integer(j["seed"], where, "seed");
  const json& joints = field("joints");
  if (!joints.is_array()) throw InputError(where, "joints", "expected an array of names, got " + typeName(joints));
  for (size_t i = 0; i < joints.size(); ++i) p.joints.push_back(string(joints[i], where, indexed("joints", i)));
  p.startRing = pose7(field("start_ring"), where, "start_ring");
  p.goalRing = pose7(field("goal_ring"), where, "goal_ring");
  p.startSupport = parseName<Support>(string(field("start_support"), where, "start_support"), where, "start_support");
  p.goalSupport = parseName<Support>(string(field("goal_support"), where, "goal_support"), where, "goal_support");
  const std::int64_t switches = integer(field("grasp_switches"), where, "grasp_switches");
  if (switches < 0 || switches > 1000000) throw InputError(where, "grasp_switches", "out of range");
  p.graspSwitches = static_cast<int>(switches);
  p.samples = parseArray<Sample>(j, "samples", where, parseSample);
  p.events = parseArray<Event>(j, "events", where, parseEvent);
  if (j.contains("support_contacts"))
    p.supportContacts = parseArray<SupportContact>(j, "support_contacts", where, [](const json& c, const std::string& w, const std::string& at) {
      if (!c.is_object()) throw InputError(w, at, "expected an object, got " + typeName(c));
      SupportContact x;
      x.segment = string(member(c, "segment", w, at + ".segment"), w, at + ".segment");
      x.support = string(member(c, "support", w, at + ".support"), w, at + ".support");
      const std::int64_t from = integer(member(c, "from", w, at + ".from"), w, at + ".from");
      const std::int64_t to = integer(member(c, "to", w, at + ".to"), w, at + ".to");
      if (from < 0 || to < 0 || from > 100000000 || to > 100000000) throw InputError(w, at, "sample index out of range");
      x.from = static_cast<int>(from);
      x.to = static_cast<int>(to);
      x.maxDepth = number(member(c, "max_depth_m", w, at + ".max_depth_m"), w, at + ".max_depth_m");
      x.settled = pose7(member(c, "settled", w, at + ".settled"), w, at + ".settled");
      x.free = pose7(member(c, "free", w, at + ".free"), w, at + ".free");
      return x;
    });
  validatePlan(p, where, o);
  return p;
}

Plan readPlan(const std::string& path, const CheckOptions& o) {
  return parsePlan(json_io::readFile(path, "the plan"), path, o);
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
  j["start_support"] = name(p.startSupport);
  j["goal_support"] = name(p.goalSupport);
  json samples = json::array();
  for (const Sample& s : p.samples)
    samples.push_back(
        {{"t", s.t}, {"q", s.q}, {"ring", s.ring.toArray7()}, {"holder", name(s.holder)}, {"phase", name(s.phase)}});
  j["samples"] = std::move(samples);
  json events = json::array();
  for (const Event& e : p.events)
    events.push_back({{"t", e.t},
                      {"type", name(e.type)},
                      {"arm", name(e.arm)},
                      {"grasp", e.grasp},
                      {"grasp_name", e.graspName}});
  j["events"] = std::move(events);
  j["grasp_switches"] = p.graspSwitches;
  if (!p.supportContacts.empty()) {
    json c = json::array();
    for (const SupportContact& x : p.supportContacts)
      c.push_back({{"segment", x.segment}, {"support", x.support}, {"from", x.from}, {"to", x.to},
                   {"max_depth_m", x.maxDepth}, {"settled", x.settled.toArray7()}, {"free", x.free.toArray7()}});
    j["support_contacts"] = std::move(c);
  }
  return j;
}

void writePlan(const std::string& path, const Plan& p) { json_io::writeFile(path, planToJson(p)); }

}  // namespace tangle::plan
