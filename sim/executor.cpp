#include "sim/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include <Eigen/Geometry>

#include "sim/collision.hpp"
#include "sim/error.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

namespace tangle::sim {
namespace {

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Body categories for the penetration report.
enum Category { kOther = 0, kRobot, kRing, kCard, kObstacle };
const char* categoryName(int c) {
  switch (c) {
    case kRobot: return "robot";
    case kRing: return "ring";
    case kCard: return "card";  // card and stand
    case kObstacle: return "obstacle";
    default: return "world";
  }
}

struct Servo {
  int planIndex = -1;  // index into Plan::joints
  int qposAdr = -1, dofAdr = -1;
  int actuator = -1;   // -1: joint not driven (finger followers)
  double ffGain = 0;   // kv / kp for the velocity feed-forward
  int group = 0;       // 0 right arm, 1 left arm, 2 right gripper, 3 left gripper
};

int actuatorOnJoint(const mjModel* m, int joint) {
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == joint) return a;
  return -1;
}

double feedForwardGain(const mjModel* m, int a) {
  // <general biastype="affine" gainprm="kp" biasprm="0 -kp -kv">: force = kp·ctrl − kp·q − kv·q̇.
  if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_AFFINE) return 0;
  const double kp = m->actuator_gainprm[a * mjNGAIN];
  const double kv = -m->actuator_biasprm[a * mjNBIAS + 2];
  return kp > 0 && kv > 0 ? kv / kp : 0;
}

std::string geomLabel(const mjModel* m, int g) {
  const char* gn = mj_id2name(m, mjOBJ_GEOM, g);
  const char* bn = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
  std::string s = gn ? gn : "geom " + std::to_string(g);
  s += " (";
  s += bn ? bn : "body " + std::to_string(m->geom_bodyid[g]);
  return s + ")";
}

// Weld `eq` set to hold body1 at p1 and body2 at p2 (world poses), and activated.
void weldAt(mjModel* m, int eq, const Pose& p1, const Pose& p2) {
  const int b2 = m->eq_obj2id[eq];
  // The anchor (where the position part acts) is the origin of the moving body: body2, unless
  // body2 is the world. For a soft weld this matters: an anchor at the world origin, 1 m away,
  // turns the weld's small angular compliance into millimetres of ring sag.
  const Pose anchor = b2 == 0 ? p1 : p2;
  const Eigen::Vector3d in2 = p2.inverse() * anchor.p, in1 = p1.inverse() * anchor.p;
  const Eigen::Quaterniond rel = (p1.q.conjugate() * p2.q).normalized();  // body2 in body1's frame
  mjtNum* data = m->eq_data + mjNEQDATA * eq;
  for (int i = 0; i < 3; ++i) data[i] = in2[i];
  for (int i = 0; i < 3; ++i) data[3 + i] = in1[i];
  data[6] = rel.w();
  data[7] = rel.x();
  data[8] = rel.y();
  data[9] = rel.z();
  m->eq_active[eq] = 1;
}

Pose bodyPose(const mjData* d, int b) { return Pose::fromMujoco(d->xpos + 3 * b, d->xquat + 4 * b); }

// A contact allowance under which only contacts touching a body with counts(body) count.
ContactAllowance onlyContactsOf(const mjModel* m, const std::function<bool(int)>& counts) {
  ContactAllowance a(m);
  std::vector<int> others;
  for (int b = 0; b < m->nbody; ++b)
    if (!counts(b)) others.push_back(b);
  a.allow(others, others);
  return a;
}

// How far a straight push of `length` m goes: it moves in steps of at most 0.5 mm and stops
// one step before the first fraction f at which `check(f)` (the state at f, and its
// description) finds a contact deeper than at the start; stoppedBy names that contact.
struct PushStop {
  double fraction = 1;
  std::string stoppedBy;
};
PushStop pushUntilContact(double length, const std::function<std::pair<CheckResult, std::string>(double)>& check) {
  constexpr double kStep = 0.0005;
  const double before = check(0).first.depth;
  const int n = std::max(1, static_cast<int>(std::ceil(length / kStep)));
  for (int i = 1; i <= n; ++i) {
    auto [c, desc] = check(static_cast<double>(i) / n);
    if (!c.valid && c.depth > before + 1e-5) return {static_cast<double>(i - 1) / n, std::move(desc)};
  }
  return {};
}

// "t=4.500 ring slip 10.0 of 10.0 mm (stopped: ...)"
std::string describeApplied(const AppliedDisturbance& a) {
  return "t=" + fmt("%.3f", a.t) + " " + a.target + " " + a.kind + " " + fmt("%.1f", a.applied * 1e3) + " of " +
         fmt("%.1f", a.asked * 1e3) + " mm" + (a.stoppedBy.empty() ? "" : " (stopped: " + a.stoppedBy + ")");
}

}  // namespace

DisturbanceSpec parseDisturbance(const std::string& text) {
  const std::string where = "--disturb";
  DisturbanceSpec d;
  bool haveTime = false, haveTarget = false, haveOffset = false;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) {
      if (comma >= text.size()) break;
      throw InputError(where, text, "empty item");
    }
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError(where, item, "expected key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "target") {
      if (value == "ring") d.target = DisturbanceSpec::Target::Ring;
      else if (value == "card") d.target = DisturbanceSpec::Target::Card;
      else throw InputError(where, "target", "must be ring or card, not '" + value + "'");
      haveTarget = true;
      continue;
    }
    double v = 0;
    try {
      size_t used = 0;
      v = std::stod(value, &used);
      if (used != value.size() || !std::isfinite(v)) throw std::invalid_argument(value);
    } catch (const std::exception&) {
      throw InputError(where, key, "'" + value + "' is not a number");
    }
    if (key == "t") {
      if (v < 0) throw InputError(where, "t", "must be >= 0");
      d.t = v;
      haveTime = true;
    } else if (key == "frac") {
      if (v < 0 || v > 1) throw InputError(where, "frac", "must be in [0, 1]");
      d.fraction = v;
      d.t = -1;
      haveTime = true;
    } else if (key == "dx" || key == "dy" || key == "dz") {
      if (std::abs(v) > 0.1) throw InputError(where, key, "must be at most 0.1 m");
      d.offset[key[1] - 'x'] = v;
      haveOffset = true;
    } else if (key == "slip") {
      if (std::abs(v) > 0.1) throw InputError(where, key, "must be at most 0.1 m");
      d.slip = v;
      d.bySlip = true;
    } else {
      throw InputError(where, key, "unknown key (t, frac, target, dx, dy, dz, slip)");
    }
  }
  if (!haveTime) throw InputError(where, text, "needs t=SECONDS or frac=FRACTION");
  if (!haveTarget) throw InputError(where, text, "needs target=ring|card");
  if (d.bySlip && haveOffset) throw InputError(where, "slip", "give either slip or dx/dy/dz, not both");
  if (d.bySlip && d.target == DisturbanceSpec::Target::Card) throw InputError(where, "slip", "is for target=ring");
  return d;
}

void weldAtCurrentPose(mjModel* m, const mjData* d, int eq) {
  weldAt(m, eq, bodyPose(d, m->eq_obj1id[eq]), bodyPose(d, m->eq_obj2id[eq]));
}

nlohmann::json ExecutionResult::toJson() const {
  using nlohmann::json;
  json j;
  j["format"] = "tangle-execution";
  j["version"] = 1;
  j["plan"] = plan;
  j["model"] = model;
  j["problem"] = problem;
  j["passed"] = passed;
  j["reasons"] = reasons;
  j["final_ring"] = {{"pose", finalRing.toArray7()},
                     {"goal", goalRing.toArray7()},
                     {"position_error_m", finalPositionError},
                     {"angle_error_rad", finalAngleError},
                     {"max_position_error_m", options.maxFinalPosition},
                     {"max_angle_error_rad", options.maxFinalAngle}};
  json byCat = json::object();
  for (const auto& [k, v] : penetrationByCategory) byCat[k] = v;
  j["penetration"] = {{"max_depth_m", maxPenetration},
                      {"max_allowed_m", options.maxPenetration},
                      {"time_s", penetrationTime},
                      {"pair", penetrationPair},
                      {"by_category_m", byCat}};
  json tr = json::object();
  for (const GroupTracking& g : tracking)
    tr[g.group] = {{"max_rad", g.maxError}, {"rms_rad", g.rmsError}, {"worst_joint", g.worstJoint},
                   {"time_s", g.worstTime}};
  j["tracking"] = tr;
  json pj = json::object();
  for (const auto& [k, v] : jointMaxError) pj[k] = v;
  j["tracking_per_joint_max_rad"] = pj;
  j["ring_deviation"] = {{"max_position_m", ringDeviation},
                         {"position_sample", ringDeviationSample},
                         {"max_angle_rad", ringDeviationAngle},
                         {"angle_sample", ringDeviationAngleSample},
                         {"max_allowed_position_m", options.maxRingDeviation},
                         {"max_allowed_angle_rad", options.maxRingDeviationAngle}};
  j["samples"] = samples;
  j["events"] = events;
  j["grasps"] = grasps;
  j["releases"] = releases;
  j["frames"] = frames;
  j["steps"] = steps;
  j["timestep_s"] = timestep;
  j["sim_time_s"] = simTime;
  j["wall_time_s"] = wallTime;
  j["realtime_factor"] = wallTime > 0 ? simTime / wallTime : 0.0;
  json rp = json::array();
  for (const ReplanRecord& x : replans)
    rp.push_back({{"t", x.t}, {"reason", x.reason}, {"seconds", x.seconds}, {"success", x.success}, {"failure", x.failure}});
  j["replans"] = rp;
  j["replan_count"] = replans.size();
  json dj = json::array();
  for (const AppliedDisturbance& x : disturbancesApplied)
    dj.push_back({{"t", x.t}, {"target", x.target}, {"kind", x.kind}, {"asked_m", x.asked}, {"applied_m", x.applied},
                  {"stopped_by", x.stoppedBy}, {"text", x.text}});
  j["disturbances"] = dj;
  j["options"] = {{"gravity_compensation", options.gravityCompensation},
                  {"velocity_feedforward", options.velocityFeedforward},
                  {"settle_time_s", options.settleTime},
                  {"frame_rate", options.frameRate}};
  return j;
}

ExecutionResult execute(const Plan& original, const std::string& sceneXml, const ExecOptions& o, FrameSink* sink) {
  const std::string planWhere = original.path.empty() ? std::string("plan") : original.path;
  validatePlan(original, planWhere, PlanCheckOptions{.checkSteps = false});
  Plan plan = original;  // replanning splices new plans into this copy
  if (!(o.frameRate > 0) || !std::isfinite(o.frameRate))
    throw InputError("execute", "frame rate", "must be a positive number");
  if (!(o.settleTime >= 0) || !std::isfinite(o.settleTime))
    throw InputError("execute", "settle time", "must be a non-negative number");

  ModelPtr model = loadModel(sceneXml);
  mjModel* m = model.get();
  DataPtr data = makeData(m);
  mjData* d = data.get();
  const Puzzle puzzle = Puzzle::find(m, sceneXml);

  // Joints and servos.
  std::vector<Servo> servos;
  std::vector<int> armDofs;
  for (size_t k = 0; k < plan.joints.size(); ++k) {
    const std::string& name = plan.joints[k];
    const int jid = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (jid < 0) throw InputError(sceneXml, "joint '" + name + "'", "listed in the plan but not in the model");
    Servo s;
    s.planIndex = static_cast<int>(k);
    s.qposAdr = m->jnt_qposadr[jid];
    s.dofAdr = m->jnt_dofadr[jid];
    const bool right = name[0] == 'r';
    const bool arm = name.find("_gripper_") == std::string::npos;
    s.group = arm ? (right ? 0 : 1) : (right ? 2 : 3);
    const bool driven = arm || name.ends_with("_gripper_l_finger_joint");
    if (driven) {
      s.actuator = actuatorOnJoint(m, jid);
      if (s.actuator < 0) throw InputError(sceneXml, "joint '" + name + "'", "has no actuator");
      s.ffGain = o.velocityFeedforward ? feedForwardGain(m, s.actuator) : 0.0;
    }
    if (arm) armDofs.push_back(s.dofAdr);
    servos.push_back(s);
  }

  const int eqGrasp[2] = {requireId(m, mjOBJ_EQUALITY, "grasp_right", sceneXml),
                          requireId(m, mjOBJ_EQUALITY, "grasp_left", sceneXml)};
  const int eqFixture = requireId(m, mjOBJ_EQUALITY, "ring_fixture", sceneXml);
  for (int eq : {eqGrasp[0], eqGrasp[1], eqFixture}) {
    if (m->eq_type[eq] != mjEQ_WELD)
      throw InputError(sceneXml, std::string("equality '") + mj_id2name(m, mjOBJ_EQUALITY, eq) + "'",
                       "is not a weld");
    m->eq_active[eq] = 0;
  }
  const int palm[2] = {requireId(m, mjOBJ_BODY, "r_gripper_palm_link", sceneXml),
                       requireId(m, mjOBJ_BODY, "l_gripper_palm_link", sceneXml)};
  const int toolSite[2] = {requireId(m, mjOBJ_SITE, "r_gripper_tool_frame", sceneXml),
                           requireId(m, mjOBJ_SITE, "l_gripper_tool_frame", sceneXml)};

  // Body categories and the hand bodies allowed to touch the ring while holding it.
  std::vector<int> category(static_cast<size_t>(m->nbody), kOther);
  const int robotRoot = mj_name2id(m, mjOBJ_BODY, "base_footprint");
  if (robotRoot >= 0)
    for (int b : subtreeBodies(m, robotRoot)) category[static_cast<size_t>(b)] = kRobot;
  for (int b : subtreeBodies(m, puzzle.cardBody)) category[static_cast<size_t>(b)] = kCard;
  category[static_cast<size_t>(puzzle.ringBody)] = kRing;
  for (int b = 1; b < m->nbody; ++b) {
    const char* n = mj_id2name(m, mjOBJ_BODY, b);
    if (n && std::string(n).rfind("obstacle_", 0) == 0) category[static_cast<size_t>(b)] = kObstacle;
  }
  std::vector<char> hand[2];
  for (int a = 0; a < 2; ++a) {
    hand[a].assign(static_cast<size_t>(m->nbody), 0);
    for (int b : subtreeBodies(m, palm[a])) hand[a][static_cast<size_t>(b)] = 1;
  }

  // Initial state: the home keyframe for unlisted joints, the plan's first sample, the start ring.
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  if (home >= 0) mj_resetDataKeyframe(m, d, home);
  else mj_resetData(m, d);
  const PlanSample& first = plan.samples.front();
  for (const Servo& s : servos) d->qpos[s.qposAdr] = first.q[static_cast<size_t>(s.planIndex)];
  plan.startRing.toMujoco(d->qpos + puzzle.ringQposAdr, d->qpos + puzzle.ringQposAdr + 3);
  mju_zero(d->qvel, m->nv);
  for (const Servo& s : servos)
    if (s.actuator >= 0) d->ctrl[s.actuator] = first.q[static_cast<size_t>(s.planIndex)];
  mj_forward(m, d);
  if (plan.startSupport == RingSupport::Fixture) weldAtCurrentPose(m, d, eqFixture);

  ExecutionResult r;
  r.plan = plan.path;
  r.model = sceneXml;
  r.problem = plan.problem;
  r.options = o;
  r.options.disturbance = nullptr;
  r.options.replanner = nullptr;
  r.samples = static_cast<int>(plan.samples.size());
  r.events = static_cast<int>(plan.events.size());
  r.timestep = m->opt.timestep;

  const double dt = m->opt.timestep;
  double tEnd = plan.duration() + o.settleTime;
  long nSteps = static_cast<long>(std::ceil(tEnd / dt - 1e-9));
  int frameCount = static_cast<int>(std::floor(tEnd * o.frameRate + 1e-9)) + 1;

  // Disturbances (in time order) and replanning state.
  struct Pending {
    DisturbanceSpec spec;
    double t;
  };
  std::vector<Pending> pushes;
  for (const DisturbanceSpec& ds : o.disturbances)
    pushes.push_back({ds, ds.t >= 0 ? ds.t : ds.fraction * original.duration()});
  std::stable_sort(pushes.begin(), pushes.end(), [](const Pending& a, const Pending& b) { return a.t < b.t; });
  size_t nextPush = 0;
  int graspId[2] = {-1, -1};
  Arm lastGrasper = Arm::Right;
  bool replanPending = false;
  double replanAt = 0, replanLatest = 0;
  double holdT = 0;  // plan time at which the reference stopped (while a replan is pending)
  std::string replanReason;
  const int ringDof = m->jnt_dofadr[puzzle.ringJoint];
  // Stop following the plan: the servos hold the reference of now while the ring settles.
  auto stopForReplan = [&](double t, std::string reason) {
    replanPending = true;
    holdT = t;
    replanAt = t + o.replanSettle;
    replanLatest = t + o.replanSettleMax;
    replanReason = std::move(reason);
  };
  const bool canReplan = static_cast<bool>(o.replanner);

  std::vector<double> jointMax(servos.size(), 0.0), jointMaxTime(servos.size(), 0.0);
  double groupSq[4] = {0, 0, 0, 0};
  long groupN[4] = {0, 0, 0, 0};
  std::map<std::pair<int, int>, double> byCat;
  std::vector<double> qref(servos.size()), vref(servos.size());

  Holder holder = Holder::None;
  size_t nextEvent = 0, seg = 0, nextSample = 0;
  int nextFrame = 0;
  const auto wall0 = std::chrono::steady_clock::now();

  for (long step = 0; step <= nSteps; ++step) {
    const double t = step * dt;
    d->time = t;
    const double tRef = replanPending ? holdT : t;  // where in the plan the reference is

    // Events due now act from this step on (fresh kinematics for the weld anchors).
    if (nextEvent < plan.events.size() && plan.events[nextEvent].t <= tRef + 1e-9) {
      mj_kinematics(m, d);
      while (nextEvent < plan.events.size() && plan.events[nextEvent].t <= tRef + 1e-9) {
        const PlanEvent& e = plan.events[nextEvent++];
        const int a = e.arm == Arm::Right ? 0 : 1;
        if (e.type == EventType::Grasp) {
          weldAtCurrentPose(m, d, eqGrasp[a]);
          graspId[a] = e.grasp;
          lastGrasper = e.arm;
          m->eq_active[eqFixture] = 0;
          holder = holder == Holder::None ? (a == 0 ? Holder::Right : Holder::Left) : Holder::Both;
          ++r.grasps;
        } else {
          m->eq_active[eqGrasp[a]] = 0;
          graspId[a] = -1;
          holder = holder == Holder::Both ? (a == 0 ? Holder::Left : Holder::Right) : Holder::None;
          ++r.releases;
          if (holder == Holder::None && nextEvent == plan.events.size() &&
              plan.goalSupport == RingSupport::Fixture)
            weldAtCurrentPose(m, d, eqFixture);
        }
      }
    }

    // Disturbances due now (a ring push waits while both grippers hold).
    while (nextPush < pushes.size() && pushes[nextPush].t <= t + 1e-9 &&
           !(pushes[nextPush].spec.target == DisturbanceSpec::Target::Ring && holder == Holder::Both)) {
      const DisturbanceSpec& ds = pushes[nextPush++].spec;
      mj_kinematics(m, d);
      AppliedDisturbance ad;
      ad.t = t;
      std::vector<double> q(d->qpos, d->qpos + m->nq);
      if (ds.target == DisturbanceSpec::Target::Ring) {
        const Pose ring = bodyPose(d, puzzle.ringBody);
        const int a = holder == Holder::Left ? 1 : 0;
        // A move of the ring: a turn about its own axis (slip), or a translation (push).
        Eigen::Vector3d shift = ds.offset;
        double slip = ds.slip;
        const bool held = holder != Holder::None;
        if (held && !ds.bySlip) {
          // Only the tube's own direction at the grasp gets through the pads.
          const Eigen::Vector3d tool = ring.inverse() * Eigen::Vector3d(d->site_xpos + 3 * toolSite[a]);
          const Eigen::Vector3d tangentLocal = Eigen::Vector3d(-tool.y(), tool.x(), 0).normalized();
          slip = ds.offset.dot(ring.q * tangentLocal);
        }
        const bool turn = held || ds.bySlip;
        ad.target = "ring";
        ad.kind = held ? "slip" : "push";
        ad.asked = turn ? std::abs(slip) : shift.norm();
        auto movedBy = [&](double f) {
          Pose p = ring;
          if (turn) p.q = (ring.q * Eigen::Quaterniond(Eigen::AngleAxisd(f * slip / puzzle.ring.centreRadius,
                                                                          Eigen::Vector3d::UnitZ()))).normalized();
          else p.p += f * shift;
          return p;
        };
        // Only the ring's contacts count, and not those with the hand that holds it.
        ContactAllowance onlyRing = onlyContactsOf(m, [&](int b) { return b == puzzle.ringBody; });
        if (held) {
          const std::vector<int> handBodies = subtreeBodies(m, palm[a]), ringBody{puzzle.ringBody};
          onlyRing.allow(handBodies, ringBody);
        }
        const CollisionChecker checker(m, CheckerOptions{0.0, o.disturbanceClearance});
        const PushStop stop = pushUntilContact(ad.asked, [&](double fr) {
          puzzle.setRingPose(q, movedBy(fr));
          const CheckResult c = checker.check(q, &onlyRing);
          return std::make_pair(c, c.valid ? std::string() : checker.describe(c));
        });
        ad.applied = stop.fraction * ad.asked;
        ad.stoppedBy = stop.stoppedBy;
        const Pose moved = movedBy(stop.fraction);
        if (!held) weldAt(m, eqFixture, moved, Pose{});
        else weldAt(m, eqGrasp[a], bodyPose(d, palm[a]), moved);
        ad.text = describeApplied(ad);
        r.disturbancesApplied.push_back(ad);
        continue;  // noticed by the ring deviation check at the next samples
      }
      // The card (static, the stand is its child) moves in the model; the goal moves with it.
      // Only the card's (and stand's) contacts count: the rest was checked by the planner.
      const ContactAllowance notCard =
          onlyContactsOf(m, [&](int b) { return category[static_cast<size_t>(b)] == kCard; });
      const Pose cardBefore = puzzle.cardPose(m);
      const Eigen::Vector3d cardPos(m->body_pos + 3 * puzzle.cardBody);
      auto placeCard = [&](double f) {
        for (int i = 0; i < 3; ++i) m->body_pos[3 * puzzle.cardBody + i] = cardPos[i] + f * ds.offset[i];
      };
      ad.target = "card";
      ad.kind = "push";
      ad.asked = ds.offset.norm();
      // (The checker copies the model, so each trial placement gets a checker of its own.)
      const PushStop stop = pushUntilContact(ad.asked, [&](double fr) {
        placeCard(fr);
        const CollisionChecker trial(m, CheckerOptions{0.0, o.disturbanceClearance});
        const CheckResult c = trial.check(q, &notCard);
        return std::make_pair(c, c.valid ? std::string() : trial.describe(c));
      });
      placeCard(stop.fraction);
      ad.applied = stop.fraction * ad.asked;
      ad.stoppedBy = stop.stoppedBy;
      ad.text = describeApplied(ad);
      r.disturbancesApplied.push_back(ad);
      mj_kinematics(m, d);
      const Pose cardNow = puzzle.cardPose(m);
      plan.goalRing = cardNow * cardBefore.inverse() * plan.goalRing;
      // Are the plan's upcoming states still valid against the moved card?
      std::string why = "card moved " + fmt("%.1f", ad.applied * 1e3) + " mm";
      CollisionChecker checker(m);
      bool collides = false;
      for (size_t j = nextSample; j < plan.samples.size() && !collides; ++j) {
        const PlanSample& ps = plan.samples[j];
        for (const Servo& sv : servos) q[static_cast<size_t>(sv.qposAdr)] = ps.q[static_cast<size_t>(sv.planIndex)];
        ps.ring.toMujoco(q.data() + puzzle.ringQposAdr, q.data() + puzzle.ringQposAdr + 3);
        const CheckResult c = checker.check(q, &notCard);
        if (!c.valid) {
          collides = true;
          why += ": the plan's sample " + std::to_string(j) + " (t = " + fmt("%.2f", ps.t) + " s) collides: " +
                 checker.describe(c);
        }
      }
      if (!collides) why += ": the plan stays collision-free but the goal moved with the card";
      if (canReplan && !replanPending && static_cast<int>(r.replans.size()) < o.maxReplans) stopForReplan(t, why);
    }

    // Replanning: the state now, a new plan from it, spliced in at t. It waits until the ring
    // has come to rest in its new place (or replanSettleMax has passed).
    const double ringSpeed = Eigen::Vector3d(d->qvel + ringDof).norm();
    const double ringSpin = Eigen::Vector3d(d->qvel + ringDof + 3).norm();
    const bool ringStill = ringSpeed < o.settledSpeed && ringSpin < o.settledSpin;
    if (replanPending && t >= replanAt - 1e-9 && (ringStill || t >= replanLatest - 1e-9)) {
      replanPending = false;
      mj_kinematics(m, d);
      ExecState es;
      es.t = t;
      es.reason = replanReason;
      es.qpos.assign(d->qpos, d->qpos + m->nq);
      es.holder = holder;
      es.primary = lastGrasper;
      es.grasp[0] = graspId[0];
      es.grasp[1] = graspId[1];
      es.ring = bodyPose(d, puzzle.ringBody);
      es.card = puzzle.cardPose(m);
      es.goalRing = plan.goalRing;
      ReplanRecord rec;
      rec.t = t;
      rec.reason = replanReason;
      const auto w0 = std::chrono::steady_clock::now();
      std::optional<Plan> fresh;
      try {
        fresh = o.replanner(es, rec.failure);
      } catch (const std::exception& ex) {
        rec.failure = std::string("the replanner threw: ") + ex.what();
      }
      rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      rec.success = fresh.has_value() && !fresh->samples.empty();
      if (rec.success) {
        // Splice: keep what was played (samples up to seg, events before nextEvent), then the
        // new plan shifted to start now.
        plan.samples.resize(seg + 1);
        plan.events.resize(nextEvent);
        for (PlanSample ps : fresh->samples) {
          ps.t += t;
          plan.samples.push_back(std::move(ps));
        }
        for (PlanEvent pe : fresh->events) {
          pe.t += t;
          plan.events.push_back(pe);
        }
        plan.goalRing = fresh->goalRing;
        plan.goalSupport = fresh->goalSupport;
        plan.graspSwitches += fresh->graspSwitches;
      } else {
        if (rec.failure.empty()) rec.failure = "the replanner returned no plan";
        // The old plan carries on from where it stopped: its rest is delayed by the stop.
        const double delay = t - holdT;
        for (size_t j = seg + 1; j < plan.samples.size(); ++j) plan.samples[j].t += delay;
        for (size_t j = nextEvent; j < plan.events.size(); ++j) plan.events[j].t += delay;
      }
      // Either way the plan's end moved.
      tEnd = plan.duration() + o.settleTime;
      nSteps = static_cast<long>(std::ceil(tEnd / dt - 1e-9));
      frameCount = static_cast<int>(std::floor(tEnd * o.frameRate + 1e-9)) + 1;
      nextSample = seg + 1;
      r.replans.push_back(rec);
    }

    // Reference at t: linear between samples, held before the first and after the last, and
    // held still while a replan is pending.
    const double tr = replanPending ? holdT : t;
    while (seg + 1 < plan.samples.size() && plan.samples[seg + 1].t <= tr) ++seg;
    const PlanSample& s0 = plan.samples[seg];
    const bool inside = seg + 1 < plan.samples.size() && tr >= s0.t;
    for (size_t k = 0; k < servos.size(); ++k) {
      const size_t pi = static_cast<size_t>(servos[k].planIndex);
      if (!inside) {
        qref[k] = s0.q[pi];
        vref[k] = 0;
        continue;
      }
      const PlanSample& s1 = plan.samples[seg + 1];
      const double span = s1.t - s0.t;
      const double u = span > 0 ? (tr - s0.t) / span : 1.0;
      qref[k] = s0.q[pi] + u * (s1.q[pi] - s0.q[pi]);
      vref[k] = span > 0 && !replanPending ? (s1.q[pi] - s0.q[pi]) / span : 0.0;
    }
    for (size_t k = 0; k < servos.size(); ++k)
      if (servos[k].actuator >= 0) d->ctrl[servos[k].actuator] = qref[k] + servos[k].ffGain * vref[k];

    mj_step1(m, d);  // positions, velocities, contacts, qfrc_bias at time t

    // Measurements at t.
    for (size_t k = 0; k < servos.size(); ++k) {
      const double err = std::abs(d->qpos[servos[k].qposAdr] - qref[k]);
      if (err > jointMax[k]) {
        jointMax[k] = err;
        jointMaxTime[k] = t;
      }
      groupSq[servos[k].group] += err * err;
      ++groupN[servos[k].group];
    }
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.dist >= 0) continue;
      const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
      bool allowed = false;
      for (int a = 0; a < 2; ++a) {
        if (!holds(holder, a == 0 ? Arm::Right : Arm::Left)) continue;
        if ((hand[a][static_cast<size_t>(b1)] && b2 == puzzle.ringBody) ||
            (hand[a][static_cast<size_t>(b2)] && b1 == puzzle.ringBody))
          allowed = true;
      }
      if (allowed) continue;
      const double depth = -con.dist;
      int c1 = category[static_cast<size_t>(b1)], c2 = category[static_cast<size_t>(b2)];
      if (c1 > c2) std::swap(c1, c2);
      double& slot = byCat[{c1, c2}];
      slot = std::max(slot, depth);
      if (depth > r.maxPenetration) {
        r.maxPenetration = depth;
        r.penetrationTime = t;
        r.penetrationPair = geomLabel(m, con.geom1) + " vs " + geomLabel(m, con.geom2);
      }
    }
    while (nextSample < plan.samples.size() && plan.samples[nextSample].t <= t + 1e-9) {
      const Pose ring = Pose::fromMujoco(d->xpos + 3 * puzzle.ringBody, d->xquat + 4 * puzzle.ringBody);
      const PlanSample& ps = plan.samples[nextSample];
      const double dp = (ring.p - ps.ring.p).norm(), da = angleBetween(ring.q, ps.ring.q);
      // Off the plan (a disturbance): replan from here once the ring has settled. What the
      // disturbance did until then is not held against the tracking.
      if (canReplan && !replanPending && static_cast<int>(r.replans.size()) < o.maxReplans &&
          (dp > o.replanPosition || da > o.replanAngle)) {
        stopForReplan(t, "ring " + fmt("%.1f", dp * 1e3) + " mm / " + fmt("%.3f", da) + " rad off the plan at sample " +
                             std::to_string(nextSample));
      }
      if (replanPending) {
        ++nextSample;
        continue;
      }
      if (dp > r.ringDeviation) {
        r.ringDeviation = dp;
        r.ringDeviationSample = static_cast<int>(nextSample);
      }
      if (da > r.ringDeviationAngle) {
        r.ringDeviationAngle = da;
        r.ringDeviationAngleSample = static_cast<int>(nextSample);
      }
      ++nextSample;
    }
    if (sink && nextFrame < frameCount && t >= nextFrame / o.frameRate - 1e-9) {
      FrameInfo fi;
      fi.m = m;
      fi.d = d;
      fi.problem = plan.problem;
      fi.time = t;
      fi.duration = tEnd;
      fi.phase = s0.phase;
      fi.holder = holder;
      fi.graspCount = r.grasps;
      fi.frameIndex = nextFrame;
      fi.frameCount = frameCount;
      sink->frame(fi);
      ++nextFrame;
    }
    if (step == nSteps) break;  // the last state is measured, not advanced

    if (o.gravityCompensation)
      for (int dof : armDofs) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    if (o.disturbance) o.disturbance(m, d, t);
    mj_step2(m, d);
    ++r.steps;
  }
  if (sink) sink->finish();
  r.samples = static_cast<int>(plan.samples.size());
  r.events = static_cast<int>(plan.events.size());
  r.goalRing = plan.goalRing;
  r.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.simTime = static_cast<double>(r.steps) * dt;
  r.frames = nextFrame;

  // Verdict.
  mj_forward(m, d);
  r.finalRing = Pose::fromMujoco(d->xpos + 3 * puzzle.ringBody, d->xquat + 4 * puzzle.ringBody);
  r.finalPositionError = (r.finalRing.p - plan.goalRing.p).norm();
  r.finalAngleError = angleBetween(r.finalRing.q, plan.goalRing.q);
  for (const auto& [k, v] : byCat)
    r.penetrationByCategory.emplace_back(std::string(categoryName(k.first)) + "-" + categoryName(k.second), v);
  const char* groupNames[4] = {"right_arm", "left_arm", "right_gripper", "left_gripper"};
  for (int g = 0; g < 4; ++g) {
    GroupTracking gt;
    gt.group = groupNames[g];
    bool any = false;
    for (size_t k = 0; k < servos.size(); ++k) {
      if (servos[k].group != g) continue;
      any = true;
      if (gt.worstJoint.empty() || jointMax[k] > gt.maxError) {
        gt.maxError = jointMax[k];
        gt.worstJoint = plan.joints[static_cast<size_t>(servos[k].planIndex)];
        gt.worstTime = jointMaxTime[k];
      }
    }
    if (!any) continue;
    gt.rmsError = groupN[g] ? std::sqrt(groupSq[g] / static_cast<double>(groupN[g])) : 0.0;
    r.tracking.push_back(gt);
  }
  for (size_t k = 0; k < servos.size(); ++k)
    r.jointMaxError.emplace_back(plan.joints[static_cast<size_t>(servos[k].planIndex)], jointMax[k]);

  if (r.finalPositionError > o.maxFinalPosition)
    r.reasons.push_back("final ring position " + fmt("%.2f", r.finalPositionError * 1e3) + " mm from the goal (max " +
                        fmt("%.2f", o.maxFinalPosition * 1e3) + " mm)");
  if (r.finalAngleError > o.maxFinalAngle)
    r.reasons.push_back("final ring orientation " + fmt("%.4f", r.finalAngleError) + " rad from the goal (max " +
                        fmt("%.4f", o.maxFinalAngle) + " rad)");
  if (r.maxPenetration > o.maxPenetration)
    r.reasons.push_back("penetration " + fmt("%.2f", r.maxPenetration * 1e3) + " mm at t = " +
                        fmt("%.3f", r.penetrationTime) + " s: " + r.penetrationPair + " (max " +
                        fmt("%.2f", o.maxPenetration * 1e3) + " mm)");
  if (r.ringDeviation > o.maxRingDeviation)
    r.reasons.push_back("ring " + fmt("%.2f", r.ringDeviation * 1e3) + " mm off the plan's ring path at sample " +
                        std::to_string(r.ringDeviationSample) + " (max " + fmt("%.2f", o.maxRingDeviation * 1e3) +
                        " mm)");
  if (r.ringDeviationAngle > o.maxRingDeviationAngle)
    r.reasons.push_back("ring " + fmt("%.4f", r.ringDeviationAngle) + " rad off the plan's ring path at sample " +
                        std::to_string(r.ringDeviationAngleSample) + " (max " +
                        fmt("%.4f", o.maxRingDeviationAngle) + " rad)");
  for (int k = 0; k < m->nq; ++k)
    if (!std::isfinite(d->qpos[k])) {
      r.reasons.push_back("the simulation diverged (non-finite qpos)");
      break;
    }
  r.passed = r.reasons.empty();
  r.executed = std::move(plan);
  return r;
}

}  // namespace tangle::sim
