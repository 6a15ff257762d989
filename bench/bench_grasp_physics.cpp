// bench_grasp_physics: friction grasps and real supports in MuJoCo physics, measured on the real
// scene (docs/physics.md). It chooses the finger-pad / tube contact model; it does not play plans
// for the verdict (sim/executor does).
//
//   bench_grasp_physics grasp [--arm right|left|both] [--grasps LIST] [--model-set SPEC]...
//       Each grasp of the 24-grasp set (planner/grasp/grasp_set.hpp) on a ring held in free space
//       by its fixture weld: inverse kinematics to the grasp, fingers closed by their position
//       actuator against its force limit, the fixture released, then a joint-space motion at a
//       plan's speeds (0.6 rad/s, legs that turn the ring through every direction of gravity) and
//       1 s still. Per grasp: slip of the ring in the tool frame (mm / rad) from the moment the
//       fixture let go, pad penetration into the tube, squeeze force. --open-at S opens the
//       fingers S s into the motion (the ring must fall).
//   bench_grasp_physics plan --plan DIR/plan.json [--model-set SPEC]...
//       Plays a real plan (tangle solve's output) with friction grasps instead of welds: at a
//       grasp event the fingers are commanded shut, the plan waits until the grip stands, the
//       fixture lets go; a release opens the fingers as planned. Per hold: slip, penetration.
//   bench_grasp_physics hang [--start SPEC] [--model-set SPEC]
//       A hooked start (card frame, e.g. TakeOut's) released under gravity: where it comes to
//       rest, how far it dropped, when it was still (< 1 mm/s), which card geoms hold it.
//   bench_grasp_physics drop [--height M] [--at SPEC] [--model-set SPEC]
//       The ring dropped flat a few mm above the table: when it rests, how deep, how far it slid.
//
// --model-set takes "key=value,..." (unset keys keep the model's own value):
//   condim, mu (sliding), torsion, roll, solref=T:D, solimp=D0:D1:W, priority (pads over the
//   tube, 1) -- all on the four fingertip pad geoms; cone=pyramidal|elliptic, impratio, noslip
//   (iterations), dt (timestep); kp, kv, force (N m limit of the gripper actuators), hold (finger
//   command while holding, rad); ring_condim, ring_mu, ring_torsion, ring_roll, ring_solref,
//   ring_solimp on the ring's capsules (its contacts with the card, table and floor); weld=1 holds
//   by the grasp weld instead, for comparison. Several --model-set give several rows of one table.
// Output: one table row per (model set, case), and --json FILE with everything.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "exec/servos.hpp"
#include "planner/robot/robot.hpp"
#include "planner/grasp/grasp_set.hpp"
#include "planner/robot/ik.hpp"
#include "planner/scenario.hpp"
#include "sim/collision.hpp"
#include "sim/error.hpp"
#include "plan/plan.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

using namespace tangle;
using nlohmann::json;
using Side = plan::Arm;
using sim::Pose;

namespace {

// ------------------------------------------------------------------ the contact model

struct ModelSet {
  std::string text = "model";  // as given
  std::optional<int> condim, priority, noslip;
  std::optional<double> mu, torsion, roll, impratio, dt, kp, kv, force, hold;
  std::optional<std::array<double, 2>> solref;
  std::optional<std::array<double, 3>> solimp;
  std::optional<mjtCone> cone;
  bool weld = false;  // weld=1: hold by the grasp weld (the fingers still close), for comparison
  // The ring's own geoms (its contacts with the card, the table, the floor; pads win by priority).
  std::optional<int> ringCondim;
  std::optional<double> ringMu, ringTorsion, ringRoll;
  std::optional<std::array<double, 2>> ringSolref;
  std::optional<std::array<double, 3>> ringSolimp;
};

std::vector<double> splitNumbers(const std::string& s, char sep, const std::string& key) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--model-set", key, "'" + s + "' is not a number list");
    }
  }
  return out;
}

ModelSet parseModelSet(const std::string& text) {
  ModelSet s;
  s.text = text.empty() ? "model" : text;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--model-set", item, "expected key=value");
    const std::string k = item.substr(0, eq), v = item.substr(eq + 1);
    auto one = [&] {
      const auto n = splitNumbers(v, ':', k);
      if (n.size() != 1) throw InputError("--model-set", k, "expects one number");
      return n[0];
    };
    if (k == "condim") s.condim = static_cast<int>(one());
    else if (k == "priority") s.priority = static_cast<int>(one());
    else if (k == "noslip") s.noslip = static_cast<int>(one());
    else if (k == "mu") s.mu = one();
    else if (k == "torsion") s.torsion = one();
    else if (k == "roll") s.roll = one();
    else if (k == "impratio") s.impratio = one();
    else if (k == "dt") s.dt = one();
    else if (k == "kp") s.kp = one();
    else if (k == "kv") s.kv = one();
    else if (k == "force") s.force = one();
    else if (k == "hold") s.hold = one();
    else if (k == "weld") s.weld = one() != 0;
    else if (k == "ring_condim") s.ringCondim = static_cast<int>(one());
    else if (k == "ring_mu") s.ringMu = one();
    else if (k == "ring_torsion") s.ringTorsion = one();
    else if (k == "ring_roll") s.ringRoll = one();
    else if (k == "ring_solref") {
      const auto n = splitNumbers(v, ':', k);
      if (n.size() != 2) throw InputError("--model-set", k, "expects T:D");
      s.ringSolref = std::array<double, 2>{n[0], n[1]};
    } else if (k == "ring_solimp") {
      const auto n = splitNumbers(v, ':', k);
      if (n.size() != 3) throw InputError("--model-set", k, "expects D0:D1:W");
      s.ringSolimp = std::array<double, 3>{n[0], n[1], n[2]};
    } else if (k == "solref") {
      const auto n = splitNumbers(v, ':', k);
      if (n.size() != 2) throw InputError("--model-set", k, "expects T:D");
      s.solref = std::array<double, 2>{n[0], n[1]};
    } else if (k == "solimp") {
      const auto n = splitNumbers(v, ':', k);
      if (n.size() != 3) throw InputError("--model-set", k, "expects D0:D1:W");
      s.solimp = std::array<double, 3>{n[0], n[1], n[2]};
    } else if (k == "cone") {
      if (v == "pyramidal") s.cone = mjCONE_PYRAMIDAL;
      else if (v == "elliptic") s.cone = mjCONE_ELLIPTIC;
      else throw InputError("--model-set", k, "must be pyramidal or elliptic");
    } else {
      throw InputError("--model-set", k, "unknown key");
    }
  }
  return s;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Applies the set to a compiled model (pad geoms, options, gripper actuators).
void applyModelSet(mjModel* m, const ModelSet& s) {
  const int ringBody = mj_name2id(m, mjOBJ_BODY, "ring");
  for (int g = 0; g < m->ngeom; ++g) {
    if (ringBody >= 0 && m->geom_bodyid[g] == ringBody) {
      if (s.ringCondim) m->geom_condim[g] = *s.ringCondim;
      if (s.ringMu) m->geom_friction[3 * g] = *s.ringMu;
      if (s.ringTorsion) m->geom_friction[3 * g + 1] = *s.ringTorsion;
      if (s.ringRoll) m->geom_friction[3 * g + 2] = *s.ringRoll;
      if (s.ringSolref)
        for (int i = 0; i < 2; ++i) m->geom_solref[mjNREF * g + i] = (*s.ringSolref)[static_cast<size_t>(i)];
      if (s.ringSolimp)
        for (int i = 0; i < 3; ++i) m->geom_solimp[mjNIMP * g + i] = (*s.ringSolimp)[static_cast<size_t>(i)];
      continue;
    }
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    if (!n || !endsWith(n, "_finger_tip_pad")) continue;
    if (s.condim) m->geom_condim[g] = *s.condim;
    if (s.priority) m->geom_priority[g] = *s.priority;
    if (s.mu) m->geom_friction[3 * g] = *s.mu;
    if (s.torsion) m->geom_friction[3 * g + 1] = *s.torsion;
    if (s.roll) m->geom_friction[3 * g + 2] = *s.roll;
    if (s.solref)
      for (int i = 0; i < 2; ++i) m->geom_solref[mjNREF * g + i] = (*s.solref)[static_cast<size_t>(i)];
    if (s.solimp)
      for (int i = 0; i < 3; ++i) m->geom_solimp[mjNIMP * g + i] = (*s.solimp)[static_cast<size_t>(i)];
  }
  if (s.cone) m->opt.cone = *s.cone;
  if (s.impratio) m->opt.impratio = *s.impratio;
  if (s.noslip) m->opt.noslip_iterations = *s.noslip;
  if (s.dt) m->opt.timestep = *s.dt;
  for (const char* name : {"r_gripper", "l_gripper"}) {
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name);
    if (a < 0) continue;
    if (s.kp) {
      m->actuator_gainprm[mjNGAIN * a] = *s.kp;
      m->actuator_biasprm[mjNBIAS * a + 1] = -*s.kp;
    }
    if (s.kv) m->actuator_biasprm[mjNBIAS * a + 2] = -*s.kv;
    if (s.force) {
      m->actuator_forcelimited[a] = 1;
      m->actuator_forcerange[2 * a] = -*s.force;
      m->actuator_forcerange[2 * a + 1] = *s.force;
    }
  }
}

// The effective pad/tube contact parameters after MuJoCo's mixing rules (for the report).
json padTubeContact(const mjModel* m) {
  const int pad = mj_name2id(m, mjOBJ_GEOM, "r_gripper_l_finger_tip_pad");
  const int tube = mj_name2id(m, mjOBJ_GEOM, "ring_seg05");
  if (pad < 0 || tube < 0) return {};
  const int p1 = m->geom_priority[pad], p2 = m->geom_priority[tube];
  int condim;
  double fr[3], ref[2], imp[3];
  if (p1 != p2) {
    const int w = p1 > p2 ? pad : tube;
    condim = m->geom_condim[w];
    for (int i = 0; i < 3; ++i) fr[i] = m->geom_friction[3 * w + i];
    for (int i = 0; i < 2; ++i) ref[i] = m->geom_solref[mjNREF * w + i];
    for (int i = 0; i < 3; ++i) imp[i] = m->geom_solimp[mjNIMP * w + i];
  } else {
    condim = std::max(m->geom_condim[pad], m->geom_condim[tube]);
    const double s1 = m->geom_solmix[pad], s2 = m->geom_solmix[tube];
    const double mix = (s1 < mjMINVAL && s2 < mjMINVAL) ? 0.5 : s1 < mjMINVAL ? 0.0 : s2 < mjMINVAL ? 1.0 : s1 / (s1 + s2);
    for (int i = 0; i < 3; ++i) fr[i] = std::max(m->geom_friction[3 * pad + i], m->geom_friction[3 * tube + i]);
    for (int i = 0; i < 2; ++i) ref[i] = mix * m->geom_solref[mjNREF * pad + i] + (1 - mix) * m->geom_solref[mjNREF * tube + i];
    for (int i = 0; i < 3; ++i) imp[i] = mix * m->geom_solimp[mjNIMP * pad + i] + (1 - mix) * m->geom_solimp[mjNIMP * tube + i];
  }
  const int a = mj_name2id(m, mjOBJ_ACTUATOR, "r_gripper");
  return {{"condim", condim},
          {"friction", {fr[0], fr[1], fr[2]}},
          {"solref", {ref[0], ref[1]}},
          {"solimp", {imp[0], imp[1], imp[2]}},
          {"cone", m->opt.cone == mjCONE_ELLIPTIC ? "elliptic" : "pyramidal"},
          {"impratio", m->opt.impratio},
          {"noslip_iterations", m->opt.noslip_iterations},
          {"timestep", m->opt.timestep},
          {"gripper_kp", a >= 0 ? m->actuator_gainprm[mjNGAIN * a] : 0.0},
          {"gripper_kv", a >= 0 ? -m->actuator_biasprm[mjNBIAS * a + 2] : 0.0},
          {"gripper_force_limit", a >= 0 ? m->actuator_forcerange[2 * a + 1] : 0.0}};
}

// ------------------------------------------------------------------ the robot's hands

struct Hand {
  Side side = Side::Right;
  int actuator = -1;           // gripper position servo
  int fingerQpos = -1, fingerDof = -1;
  int pad[2] = {-1, -1};       // l, r fingertip pads
  std::vector<char> body;      // palm subtree membership
  int toolSite = -1, palm = -1;
};

struct Scene {
  sim::ModelPtr model;
  std::unique_ptr<planner::Robot> robot;
  sim::Puzzle puzzle;
  Hand hand[2];
  std::vector<int> armDofs;
  std::vector<planner::Grasp> grasps;
  int fixture = -1, graspWeld[2] = {-1, -1};
  int ringDof = -1;
};

Scene loadScene(const std::string& path, const ModelSet& set) {
  Scene s;
  s.model = sim::loadModel(path);
  mjModel* m = s.model.get();
  applyModelSet(m, set);
  s.robot = std::make_unique<planner::Robot>(m, path);
  s.puzzle = sim::Puzzle::find(m, path);
  s.ringDof = m->jnt_dofadr[s.puzzle.ringJoint];
  s.grasps = planner::makeGraspSet(s.puzzle.ring);
  for (Side side : {Side::Right, Side::Left}) {
    Hand& h = s.hand[static_cast<int>(side)];
    const planner::ArmInfo& arm = s.robot->arm(side);
    const std::string p = side == Side::Right ? "r_" : "l_";
    h.side = side;
    h.actuator = sim::requireId(m, mjOBJ_ACTUATOR, p + "gripper", path);
    const int fj = sim::requireId(m, mjOBJ_JOINT, p + "gripper_l_finger_joint", path);
    h.fingerQpos = m->jnt_qposadr[fj];
    h.fingerDof = m->jnt_dofadr[fj];
    h.pad[0] = sim::requireId(m, mjOBJ_GEOM, p + "gripper_l_finger_tip_pad", path);
    h.pad[1] = sim::requireId(m, mjOBJ_GEOM, p + "gripper_r_finger_tip_pad", path);
    h.body.assign(static_cast<size_t>(m->nbody), 0);
    for (int b : arm.gripperBodies) h.body[static_cast<size_t>(b)] = 1;
    h.toolSite = arm.toolSite;
    h.palm = arm.palmBody;
    for (int dof : arm.dofAdr) s.armDofs.push_back(dof);
  }
  s.fixture = sim::requireId(m, mjOBJ_EQUALITY, "ring_fixture", path);
  s.graspWeld[0] = sim::requireId(m, mjOBJ_EQUALITY, "grasp_right", path);
  s.graspWeld[1] = sim::requireId(m, mjOBJ_EQUALITY, "grasp_left", path);
  for (int eq = 0; eq < m->neq; ++eq)
    if (m->eq_type[eq] == mjEQ_WELD) m->eq_active[eq] = 0;
  return s;
}

Pose bodyPose(const mjData* d, int b) { return Pose::fromMujoco(d->xpos + 3 * b, d->xquat + 4 * b); }

void weldAtCurrentPose(mjModel* m, const mjData* d, int eq) {
  // Same layout as sim::weldAtCurrentPose: anchor at the ring's origin (body1 = ring, body2 = world).
  const int b1 = m->eq_obj1id[eq], b2 = m->eq_obj2id[eq];
  const Pose p1 = bodyPose(d, b1), p2 = b2 > 0 ? bodyPose(d, b2) : Pose{};
  const Pose anchor = b2 == 0 ? p1 : p2;
  const Eigen::Vector3d in2 = p2.inverse() * anchor.p, in1 = p1.inverse() * anchor.p;
  const Eigen::Quaterniond rel = (p1.q.conjugate() * p2.q).normalized();
  mjtNum* e = m->eq_data + mjNEQDATA * eq;
  for (int i = 0; i < 3; ++i) e[i] = in2[i];
  for (int i = 0; i < 3; ++i) e[3 + i] = in1[i];
  e[6] = rel.w();
  e[7] = rel.x();
  e[8] = rel.y();
  e[9] = rel.z();
  m->eq_active[eq] = 1;
}

// What the hand and the ring do to each other now (after mj_step1 / mj_forward).
struct GripProbe {
  bool padTouch[2] = {false, false};
  double padForce = 0;       // N, sum of normal forces on both pads from the tube
  double padDepth = 0;       // m, deepest pad/tube overlap
  double otherHandDepth = 0; // m, deepest overlap of the rest of the hand with the tube
  int contacts = 0;
};
GripProbe probeGrip(const mjModel* m, const mjData* d, const Scene& s, const Hand& h) {
  GripProbe g;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    const int ring = s.puzzle.ringBody;
    int handGeom = -1;
    if (b1 == ring && h.body[static_cast<size_t>(b2)]) handGeom = con.geom2;
    else if (b2 == ring && h.body[static_cast<size_t>(b1)]) handGeom = con.geom1;
    if (handGeom < 0) continue;
    ++g.contacts;
    const double depth = std::max(0.0, -con.dist);
    const int which = handGeom == h.pad[0] ? 0 : handGeom == h.pad[1] ? 1 : -1;
    if (which < 0) {
      g.otherHandDepth = std::max(g.otherHandDepth, depth);
      continue;
    }
    if (con.dist < 0) g.padTouch[which] = true;
    g.padDepth = std::max(g.padDepth, depth);
    if (con.efc_address >= 0) {
      mjtNum f[6];
      mj_contactForce(m, d, c, f);
      g.padForce += f[0];
    }
  }
  return g;
}

// Deepest contact of the ring with anything but the hands in `allowed` (robot body, card, ...).
struct OtherContact {
  double depth = 0;
  std::string pair;
};
OtherContact ringOtherContact(const mjModel* m, const mjData* d, const Scene& s, const bool holding[2]) {
  OtherContact o;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist >= 0) continue;
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    const int ring = s.puzzle.ringBody;
    if (b1 != ring && b2 != ring) continue;
    const int other = b1 == ring ? b2 : b1;
    bool hand = false;
    for (int a = 0; a < 2; ++a)
      if (holding[a] && s.hand[a].body[static_cast<size_t>(other)]) hand = true;
    if (hand) continue;
    if (-con.dist > o.depth) {
      o.depth = -con.dist;
      const int g = b1 == ring ? con.geom2 : con.geom1;
      const char* n = mj_id2name(m, mjOBJ_GEOM, g);
      o.pair = n ? n : "geom " + std::to_string(g);
    }
  }
  return o;
}

Pose ringInTool(const mjData* d, const Scene& s, const Hand& h) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->site_xmat[9 * h.toolSite + 3 * r + c];
  const Pose tool{Eigen::Vector3d(d->site_xpos + 3 * h.toolSite), Eigen::Quaterniond(R).normalized()};
  return tool.inverse() * bodyPose(d, s.puzzle.ringBody);
}

struct Slip {
  double position = 0;  // m, ring centre in the tool frame
  double angle = 0;     // rad
  double atGrasp = 0;   // m, the ring point that was at the tool origin
};
Slip slipBetween(const Pose& ref, const Pose& now) {
  Slip s;
  s.position = (now.p - ref.p).norm();
  s.angle = sim::angleBetween(ref.q, now.q);
  // The ring point at the tool origin at grasp time, ring frame: ref^-1 * 0.
  const Eigen::Vector3d pt = ref.inverse() * Eigen::Vector3d::Zero();
  s.atGrasp = (now * pt).norm();
  return s;
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One physics step the executor's way: arm servos with velocity feed-forward, gravity
// compensation on the arm dofs, whatever ctrl the caller set for the fingers.
void step(const mjModel* m, mjData* d, const Scene& s) {
  mj_step1(m, d);
  for (int dof : s.armDofs) d->qfrc_applied[dof] = d->qfrc_bias[dof];
  mj_step2(m, d);
}

double ffGain(const mjModel* m, int a) {
  const double kp = m->actuator_gainprm[a * mjNGAIN];
  const double kv = -m->actuator_biasprm[a * mjNBIAS + 2];
  return kp > 0 && kv > 0 ? kv / kp : 0;
}

void setArmCtrl(const mjModel* m, mjData* d, const Scene& s, Side side, const std::array<double, 7>& q,
                const std::array<double, 7>& v) {
  const planner::ArmInfo& arm = s.robot->arm(side);
  for (int i = 0; i < 7; ++i) {
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trnid[2 * a] == arm.joint[static_cast<size_t>(i)]) d->ctrl[a] = q[static_cast<size_t>(i)] + ffGain(m, a) * v[static_cast<size_t>(i)];
  }
}

// Finger command while holding: --model-set hold=..., else the grasp's closed angle.
double holdCommand(const ModelSet& set, const planner::Grasp& g) { return set.hold ? *set.hold : g.closedFinger; }

// Closes hand h (its ctrl set to `command`) and steps until the grip stands: both pads on the
// tube, the finger joint slower than 0.01 rad/s for 20 ms. Returns the seconds it took (< 0:
// not within `limit`). The caller keeps other ctrl as it wants them.
double closeUntilGrip(const mjModel* m, mjData* d, const Scene& s, const Hand& h, double command, double limit,
                      const std::function<void()>& perStep = {}) {
  d->ctrl[h.actuator] = command;
  const double t0 = d->time;
  double stillSince = -1;
  while (d->time - t0 < limit) {
    if (perStep) perStep();
    step(m, d, s);
    const GripProbe g = probeGrip(m, d, s, h);
    const bool still = std::abs(d->qvel[h.fingerDof]) < 0.01 && g.padTouch[0] && g.padTouch[1];
    if (!still) stillSince = -1;
    else if (stillSince < 0) stillSince = d->time;
    else if (d->time - stillSince >= 0.02) return d->time - t0;
  }
  return -1;
}

// ------------------------------------------------------------------ grasp: the 24-grasp sweep

struct GraspRun {
  int grasp = 0;
  std::string name, arm;
  bool reachable = false;
  std::string skipped;         // why it was not run
  std::string ringSpec;        // where the ring was (card frame)
  double gripSeconds = -1;     // close to grip standing
  double squeeze = 0;          // N, mean pad normal force while still at the end
  Slip maxSlip, endSlip;       // from the fixture's release
  double padDepth = 0, otherHandDepth = 0;
  OtherContact ringOther;
  double toolSpin = 0;         // rad/s, fastest turn of the tool frame (a shaking arm shows here)
  int legsShrunk = 0;          // motion legs halved (or dropped) to stay collision-free
  double simSeconds = 0, wallSeconds = 0, cpuSeconds = 0;
  // --open-at
  bool opened = false;
  double dropAfterOpen = 0;    // m the ring fell in the second after the fingers opened
  double slipAfterOpen = 0;    // m
};

struct GraspOptions {
  std::string ringSpec;        // card frame, "" = per arm default
  double speed = 0.6;          // rad/s, the plans' largest joint speed
  double accel = 0;            // rad/s^2 of the fastest joint; 0: velocity steps, as in plans
  double openAt = -1;          // s into the motion
  double hold = 1.0;           // s still at the end
  bool motion = true;          // false: only the still hold
};

// The legs of the test motion (offsets from the grasp configuration, rad), chosen to turn the
// ring through the directions of gravity a plan does: lift and elbow, a full wrist roll each way,
// wrist flex with forearm roll, shoulder pan, back.
const std::vector<std::array<double, 7>> kLegs = {
    {0, -0.25, 0, 0.3, 0, 0, 0},       {0, -0.25, 0, 0.3, 0, 0, 1.6},  {0, -0.25, 0, 0.3, 0, 0, -1.6},
    {0, -0.1, 0, 0.1, 0.8, -0.4, -1.6}, {0.3, -0.1, 0.3, 0.1, 0.8, -0.4, 0}, {0, 0, 0, 0, 0, 0, 0},
};

GraspRun runGrasp(const std::string& modelPath, const ModelSet& set, Side side, int gid, const GraspOptions& o) {
  Scene s = loadScene(modelPath, set);
  mjModel* m = s.model.get();
  sim::DataPtr dp = sim::makeData(m);
  mjData* d = dp.get();
  const planner::Grasp& g = s.grasps.at(static_cast<size_t>(gid));
  GraspRun r;
  r.grasp = gid;
  r.name = g.name;
  r.arm = plan::nameString(side);
  const Hand& h = s.hand[static_cast<int>(side)];
  const planner::ArmInfo& arm = s.robot->arm(side);

  // The ring in free space on the arm's side, in front of the robot (card frame): the first of
  // 18 orientations (flat, facing the robot, sideways; each turned about the ring's axis in
  // 60 degree steps) at which the grasp has a collision-free IK solution.
  std::vector<std::string> specs;
  if (!o.ringSpec.empty()) {
    specs.push_back(o.ringSpec);
  } else {
    const std::string at = side == Side::Right ? "-0.2,0.05,-0.25:" : "0.2,0.05,-0.25:";
    for (const char* base : {"x-90", "", "y90"})
      for (int yaw = 0; yaw < 360; yaw += 60) specs.push_back(at + base + "z" + std::to_string(yaw));
  }
  sim::CollisionChecker checker(m);
  std::mt19937_64 rng(static_cast<std::uint64_t>(gid) * 31u + (side == Side::Left ? 7u : 0u));
  const auto keyArm = s.robot->keyArm("side", side);
  for (const std::string& spec : specs) {
    const Pose ringWorld = s.puzzle.cardPose(m) * planner::parsePoseSpec(spec, "--ring", "ring");
    mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "home"));
    s.puzzle.setRingPose(std::span<double>(d->qpos, static_cast<size_t>(m->nq)), ringWorld);
    for (Side sd : {Side::Right, Side::Left})
      for (int adr : s.robot->arm(sd).fingerQposAdr) d->qpos[adr] = planner::Robot::kFingerOpen;
    const Pose target = ringWorld * g.ringToTool;
    for (int attempt = 0; attempt < 20 && !r.reachable; ++attempt) {
      for (int i = 0; i < 7; ++i) {
        const size_t k = static_cast<size_t>(i);
        double q = keyArm[k];
        if (attempt > 0) {
          std::uniform_real_distribution<double> u(arm.continuous[k] ? -M_PI : arm.lower[k],
                                                   arm.continuous[k] ? M_PI : arm.upper[k]);
          q = u(rng);
        }
        d->qpos[arm.qposAdr[k]] = q;
      }
      const planner::IkResult ik = planner::solveIk(d, arm, target, planner::IkOptions{.maxIterations = 200});
      if (!ik.converged) continue;
      if (!checker.check(std::span<const double>(d->qpos, static_cast<size_t>(m->nq))).valid) continue;
      r.reachable = true;
      r.ringSpec = spec;
    }
    if (r.reachable) break;
  }
  if (!r.reachable) {
    r.skipped = "no collision-free IK solution";
    return r;
  }
  mju_zero(d->qvel, m->nv);
  mj_forward(m, d);
  weldAtCurrentPose(m, d, s.fixture);
  const std::array<double, 7> q0 = s.robot->getArm(std::vector<double>(d->qpos, d->qpos + m->nq), side);
  const Side otherSide = side == Side::Right ? Side::Left : Side::Right;
  const std::array<double, 7> qOther = s.robot->getArm(std::vector<double>(d->qpos, d->qpos + m->nq), otherSide);
  const std::array<double, 7> zero{};
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 0;
  setArmCtrl(m, d, s, side, q0, zero);
  setArmCtrl(m, d, s, otherSide, qOther, zero);
  d->ctrl[h.actuator] = planner::Robot::kFingerOpen;
  d->ctrl[s.hand[static_cast<int>(otherSide)].actuator] = planner::Robot::kFingerOpen;

  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  // Close: a 0.3 s ramp from open to the hold command (the plans close in ~0.35 s), then wait
  // for the grip.
  const double cmd = holdCommand(set, g);
  const double ramp = 0.3;
  const double tr0 = d->time;
  while (d->time - tr0 < ramp) {
    const double u = (d->time - tr0) / ramp;
    d->ctrl[h.actuator] = planner::Robot::kFingerOpen + u * (cmd - planner::Robot::kFingerOpen);
    step(m, d, s);
  }
  r.gripSeconds = closeUntilGrip(m, d, s, h, cmd, 0.5);
  if (r.gripSeconds >= 0) r.gripSeconds += ramp;
  m->eq_active[s.fixture] = 0;
  mj_forward(m, d);
  if (set.weld) {
    // Same layout as the fixture: ring = body2 of grasp_<arm> (body1 = the palm).
    const int eq = s.graspWeld[static_cast<int>(side)];
    const Pose p1 = bodyPose(d, m->eq_obj1id[eq]), p2 = bodyPose(d, m->eq_obj2id[eq]);
    const Eigen::Vector3d in2 = Eigen::Vector3d::Zero(), in1 = p1.inverse() * p2.p;
    const Eigen::Quaterniond rel = (p1.q.conjugate() * p2.q).normalized();
    mjtNum* e = m->eq_data + mjNEQDATA * eq;
    for (int i = 0; i < 3; ++i) e[i] = in2[i], e[3 + i] = in1[i];
    e[6] = rel.w(), e[7] = rel.x(), e[8] = rel.y(), e[9] = rel.z();
    m->eq_active[eq] = 1;
  }
  const Pose ref = ringInTool(d, s, h);
  const bool holding[2] = {side == Side::Right, side == Side::Left};

  // Motion legs at `speed` (the largest joint moves at that speed), then still. Each leg is
  // checked first with the ring rigid in the hand (every 0.01 rad, as the planners would); one
  // that collides is halved, up to three times, else left out.
  std::vector<std::array<double, 7>> way;
  {
    const Pose ringInToolNow = ringInTool(d, s, h);
    sim::ContactAllowance allow(m);
    const std::vector<int> ringBody{s.puzzle.ringBody};
    allow.allow(arm.gripperBodies, ringBody);
    std::vector<double> qs(d->qpos, d->qpos + m->nq);
    auto clear = [&](const std::array<double, 7>& a, const std::array<double, 7>& b) {
      double span = 0;
      for (int i = 0; i < 7; ++i) span = std::max(span, std::abs(b[static_cast<size_t>(i)] - a[static_cast<size_t>(i)]));
      const int n = std::max(1, static_cast<int>(std::ceil(span / 0.01)));
      for (int j = 0; j <= n; ++j) {
        std::array<double, 7> q{};
        for (int i = 0; i < 7; ++i) {
          const size_t k = static_cast<size_t>(i);
          q[k] = a[k] + (b[k] - a[k]) * j / n;
        }
        s.robot->setArm(qs, side, q);
        const Pose ring = arm.chain.evaluate(qs.data(), false).tool * ringInToolNow;
        s.puzzle.setRingPose(qs, ring);
        if (!checker.check(qs, &allow).valid) return false;
      }
      return true;
    };
    std::array<double, 7> at = q0;
    for (const auto& leg : o.motion ? kLegs : std::vector<std::array<double, 7>>{}) {
      for (double scale : {1.0, 0.5, 0.25, 0.125}) {
        std::array<double, 7> q{};
        for (int i = 0; i < 7; ++i) {
          const size_t k = static_cast<size_t>(i);
          q[k] = q0[k] + scale * leg[k];
          if (!arm.continuous[k]) q[k] = std::clamp(q[k], arm.lower[k] + 0.02, arm.upper[k] - 0.02);
        }
        if (!clear(at, q)) {
          ++r.legsShrunk;
          continue;
        }
        way.push_back(q);
        at = q;
        break;
      }
    }
    if (o.motion && !clear(at, q0)) r.skipped = "the test motion cannot return to the grasp pose";
    else if (o.motion && at != q0) way.push_back(q0);
  }
  if (!r.skipped.empty()) {
    r.reachable = false;
    return r;
  }
  const double tm0 = d->time;
  double legStart = tm0;
  std::array<double, 7> from = q0;
  size_t leg = 0;
  double squeezeSum = 0;
  long squeezeN = 0;
  bool opened = false;
  double openT = -1, zAtOpen = 0;
  Pose relAtOpen;
  for (;;) {
    const double t = d->time;
    std::array<double, 7> qr = from, vr{};
    bool still = leg >= way.size();
    if (!still) {
      // Fraction u of the leg done and its rate: constant speed (velocity steps at the ends, as
      // plan.json's piecewise-linear samples give), or a trapezoid with --accel.
      double dist = 0;
      for (int i = 0; i < 7; ++i) dist = std::max(dist, std::abs(way[leg][static_cast<size_t>(i)] - from[static_cast<size_t>(i)]));
      dist = std::max(dist, 1e-6);
      double u = 0, du = 0, total = 0;
      const double tl = t - legStart;
      if (o.accel <= 0) {
        total = dist / o.speed;
        u = tl / total;
        du = 1 / total;
      } else {
        const double tAcc = std::min(o.speed / o.accel, std::sqrt(dist / o.accel));
        const double vPeak = o.accel * tAcc, dAcc = 0.5 * o.accel * tAcc * tAcc;
        const double tCruise = (dist - 2 * dAcc) / vPeak;
        total = 2 * tAcc + tCruise;
        double x, xv;
        if (tl < tAcc) x = 0.5 * o.accel * tl * tl, xv = o.accel * tl;
        else if (tl < tAcc + tCruise) x = dAcc + vPeak * (tl - tAcc), xv = vPeak;
        else {
          const double td = std::max(0.0, total - tl);
          x = dist - 0.5 * o.accel * td * td, xv = o.accel * td;
        }
        u = x / dist;
        du = xv / dist;
      }
      if (tl >= total) {
        from = way[leg];
        ++leg;
        legStart = t;
        continue;
      }
      for (int i = 0; i < 7; ++i) {
        const size_t k = static_cast<size_t>(i);
        qr[k] = from[k] + u * (way[leg][k] - from[k]);
        vr[k] = du * (way[leg][k] - from[k]);
      }
    } else if (t - legStart > o.hold) {
      break;
    }
    if (o.openAt >= 0 && !opened && t - tm0 >= o.openAt) {
      opened = true;
      openT = t;
      d->ctrl[h.actuator] = planner::Robot::kFingerOpen;
      zAtOpen = d->xpos[3 * s.puzzle.ringBody + 2];
      relAtOpen = ringInTool(d, s, h);
    }
    if (opened && t - openT > 1.0) break;
    setArmCtrl(m, d, s, side, qr, vr);
    step(m, d, s);
    // After mj_step2 the kinematics, contacts and constraint forces in d are those of the state
    // the step started from (only qpos/qvel were integrated): one consistent snapshot.
    if (!opened) {
      mjtNum vel[6];
      mj_objectVelocity(m, d, mjOBJ_SITE, h.toolSite, vel, 0);
      r.toolSpin = std::max(r.toolSpin, Eigen::Vector3d(vel[0], vel[1], vel[2]).norm());
      const GripProbe gp = probeGrip(m, d, s, h);
      const Slip sl = slipBetween(ref, ringInTool(d, s, h));
      r.maxSlip.position = std::max(r.maxSlip.position, sl.position);
      r.maxSlip.angle = std::max(r.maxSlip.angle, sl.angle);
      r.maxSlip.atGrasp = std::max(r.maxSlip.atGrasp, sl.atGrasp);
      r.endSlip = sl;
      static const double traceStep = std::getenv("BENCH_TRACE") ? std::atof(std::getenv("BENCH_TRACE")) : 0;
      static const double traceFrom = std::getenv("BENCH_TRACE_FROM") ? std::atof(std::getenv("BENCH_TRACE_FROM")) : 0;
      if (traceStep > 0 && d->time - tm0 >= traceFrom && std::fmod(d->time - tm0, traceStep) < m->opt.timestep) {
        // Tool angular velocity (world) and its change: what the motion asks of the grip.
        mjtNum vel[6];
        mj_objectVelocity(m, d, mjOBJ_SITE, h.toolSite, vel, 0);
        std::printf("    tool w %.2f %.2f %.2f v %.3f %.3f %.3f |", vel[0], vel[1], vel[2], vel[3], vel[4], vel[5]);
        const Pose now = ringInTool(d, s, h);
        const Eigen::AngleAxisd aa(ref.q.conjugate() * now.q);
        std::printf("    t %.2f leg %zu slip %.2f mm %.4f rad axis(tool) %.2f %.2f %.2f  pads %d%d %.1f N\n", d->time - tm0,
                    leg, sl.position * 1e3, sl.angle, (ref.q * aa.axis()).x(), (ref.q * aa.axis()).y(),
                    (ref.q * aa.axis()).z(), gp.padTouch[0], gp.padTouch[1], gp.padForce);
      }
      r.padDepth = std::max(r.padDepth, gp.padDepth);
      r.otherHandDepth = std::max(r.otherHandDepth, gp.otherHandDepth);
      const OtherContact oc = ringOtherContact(m, d, s, holding);
      if (oc.depth > r.ringOther.depth) r.ringOther = oc;
      if (still) {
        squeezeSum += gp.padForce;
        ++squeezeN;
      }
    }
  }
  r.squeeze = squeezeN ? squeezeSum / static_cast<double>(squeezeN) : 0;
  r.simSeconds = d->time;
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpuSeconds = threadCpuSeconds() - cpu0;
  if (opened) {
    mj_forward(m, d);
    r.opened = true;
    r.dropAfterOpen = zAtOpen - d->xpos[3 * s.puzzle.ringBody + 2];
    r.slipAfterOpen = slipBetween(relAtOpen, ringInTool(d, s, h)).position;
  }
  return r;
}

json toJson(const GraspRun& r) {
  return {{"grasp", r.grasp},
          {"name", r.name},
          {"arm", r.arm},
          {"reachable", r.reachable},
          {"skipped", r.skipped},
          {"ring", r.ringSpec},
          {"grip_s", r.gripSeconds},
          {"squeeze_n", r.squeeze},
          {"max_slip_mm", r.maxSlip.position * 1e3},
          {"max_slip_rad", r.maxSlip.angle},
          {"max_slip_at_grasp_mm", r.maxSlip.atGrasp * 1e3},
          {"end_slip_mm", r.endSlip.position * 1e3},
          {"end_slip_rad", r.endSlip.angle},
          {"pad_depth_mm", r.padDepth * 1e3},
          {"other_hand_depth_mm", r.otherHandDepth * 1e3},
          {"ring_other_depth_mm", r.ringOther.depth * 1e3},
          {"ring_other_geom", r.ringOther.pair},
          {"tool_spin_rad_s", r.toolSpin},
          {"legs_shrunk", r.legsShrunk},
          {"sim_s", r.simSeconds},
          {"wall_s", r.wallSeconds},
          {"cpu_s", r.cpuSeconds},
          {"opened", r.opened},
          {"drop_after_open_mm", r.dropAfterOpen * 1e3},
          {"slip_after_open_mm", r.slipAfterOpen * 1e3}};
}

std::vector<int> parseGraspList(const std::string& text) {
  std::vector<int> out;
  if (text == "all") {
    for (int i = 0; i < 24; ++i) out.push_back(i);
    return out;
  }
  for (double v : splitNumbers(text, ',', "--grasps")) {
    const int g = static_cast<int>(v);
    if (g < 0 || g > 23 || g != v) throw InputError("--grasps", text, "grasp ids are 0..23");
    out.push_back(g);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}


// ------------------------------------------------------------------ plan: real plans, friction holds

struct HoldRecord {
  std::string arm;
  int grasp = -1;
  double tGrasp = 0, tRelease = -1;  // plan time
  double gripSeconds = -1;           // sim seconds the plan waited for the grip (< 0: gave up)
  Slip maxSlip;
  double padDepth = 0, otherHandDepth = 0;
  double squeezeMin = 1e9;           // N, smallest pad force while held
};

struct PlanRun {
  std::string plan;
  std::vector<HoldRecord> holds;
  OtherContact ringOther;            // ring vs anything but a holding hand
  double ringOtherTime = 0;
  double deviation = 0, deviationAngle = 0;  // ring vs the plan's ring at samples
  double finalPosition = 0, finalAngle = 0;
  double paused = 0;                 // s the plan clock stood still for grips
  double simSeconds = 0, wallSeconds = 0, cpuSeconds = 0;
  bool diverged = false;
};

struct PlanOptions {
  double gripWait = 0.5;  // s at most per grasp
  double settle = 0.5;    // s after the last sample
};

PlanRun runPlan(const std::string& planPath, const std::string& modelOverride, const ModelSet& set,
                const PlanOptions& o) {
  const plan::Plan plan = plan::readPlan(planPath, [] { plan::CheckOptions c; c.checkSteps = false; return c; }());
  const std::string modelPath =
      !modelOverride.empty() ? modelOverride : (std::filesystem::path(planPath).parent_path() / plan.model).string();
  Scene s = loadScene(modelPath, set);
  mjModel* m = s.model.get();
  sim::DataPtr dp = sim::makeData(m);
  mjData* d = dp.get();
  PlanRun r;
  r.plan = planPath;

  struct Joint {
    int planIndex, qposAdr, actuator;
    double ff;
    int hand;  // -1 arm joint, 0/1 the gripper's driven joint of the right/left hand
  };
  std::vector<Joint> joints;
  for (size_t k = 0; k < plan.joints.size(); ++k) {
    const std::string& n = plan.joints[k];
    const int j = sim::requireId(m, mjOBJ_JOINT, n, modelPath);
    int act = -1;
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) act = a;
    const bool finger = n.find("_gripper_") != std::string::npos;
    if (finger && act < 0) continue;  // followers of the driven finger joint
    joints.push_back({static_cast<int>(k), m->jnt_qposadr[j], act, act >= 0 ? ffGain(m, act) : 0.0,
                      finger ? (n[0] == 'r' ? 0 : 1) : -1});
  }
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "home"));
  for (size_t k = 0; k < plan.joints.size(); ++k)
    d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, plan.joints[k].c_str())]] = plan.samples.front().q[k];
  s.puzzle.setRingPose(std::span<double>(d->qpos, static_cast<size_t>(m->nq)), plan.startRing);
  mju_zero(d->qvel, m->nv);
  mj_forward(m, d);
  if (plan.startSupport == plan::Support::Fixture) weldAtCurrentPose(m, d, s.fixture);

  bool holding[2] = {false, false};
  double holdCmd[2] = {0, 0};
  Pose ref[2];
  int holdIndex[2] = {-1, -1};
  size_t seg = 0, nextEvent = 0, nextSample = 0;
  double tp = 0;  // plan time
  const double dt = m->opt.timestep;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();

  auto reference = [&](double t, std::vector<double>& q, std::vector<double>& v) {
    const exec::PlanPoint at = exec::planPointAt(plan, t, seg);
    for (size_t k = 0; k < plan.joints.size(); ++k) {
      q[k] = at.q(k);
      v[k] = at.v(k);
    }
  };
  std::vector<double> q(plan.joints.size()), v(plan.joints.size());
  auto setCtrl = [&](bool moving) {
    for (const Joint& j : joints) {
      if (j.hand >= 0 && holding[j.hand]) {
        d->ctrl[j.actuator] = holdCmd[j.hand];
        continue;
      }
      const size_t k = static_cast<size_t>(j.planIndex);
      d->ctrl[j.actuator] = q[k] + (moving ? j.ff * v[k] : 0.0);
    }
  };
  auto measure = [&] {
    for (int a = 0; a < 2; ++a) {
      if (!holding[a] || holdIndex[a] < 0) continue;
      HoldRecord& h = r.holds[static_cast<size_t>(holdIndex[a])];
      const GripProbe gp = probeGrip(m, d, s, s.hand[a]);
      const Slip sl = slipBetween(ref[a], ringInTool(d, s, s.hand[a]));
      h.maxSlip.position = std::max(h.maxSlip.position, sl.position);
      h.maxSlip.angle = std::max(h.maxSlip.angle, sl.angle);
      h.maxSlip.atGrasp = std::max(h.maxSlip.atGrasp, sl.atGrasp);
      h.padDepth = std::max(h.padDepth, gp.padDepth);
      h.otherHandDepth = std::max(h.otherHandDepth, gp.otherHandDepth);
      h.squeezeMin = std::min(h.squeezeMin, gp.padForce);
    }
    const OtherContact oc = ringOtherContact(m, d, s, holding);
    if (oc.depth > r.ringOther.depth) {
      r.ringOther = oc;
      r.ringOtherTime = tp;
    }
  };

  const double tEnd = plan.duration() + o.settle;
  while (tp < tEnd) {
    // Events due now.
    while (nextEvent < plan.events.size() && plan.events[nextEvent].t <= tp + 1e-9) {
      const plan::Event& e = plan.events[nextEvent++];
      const int a = e.arm == plan::Arm::Right ? 0 : 1;
      if (e.type == plan::EventType::Grasp) {
        HoldRecord h;
        h.arm = plan::nameString(e.arm);
        h.grasp = e.grasp;
        h.tGrasp = tp;
        holdCmd[a] = holdCommand(set, s.grasps.at(static_cast<size_t>(e.grasp)));
        reference(tp, q, v);
        setCtrl(false);
        // The plan waits (arms still at the reference) until the grip stands. From now on the
        // hand's contacts with the ring are its own, not a collision.
        holding[a] = true;
        const double t0 = d->time;
        h.gripSeconds = closeUntilGrip(m, d, s, s.hand[a], holdCmd[a], o.gripWait, [&] { measure(); });
        r.paused += d->time - t0;
        m->eq_active[s.fixture] = 0;
        mj_forward(m, d);
        ref[a] = ringInTool(d, s, s.hand[a]);
        holdIndex[a] = static_cast<int>(r.holds.size());
        r.holds.push_back(h);
      } else {
        holding[a] = false;
        if (holdIndex[a] >= 0) r.holds[static_cast<size_t>(holdIndex[a])].tRelease = tp;
        holdIndex[a] = -1;
        if (!holding[0] && !holding[1] && nextEvent == plan.events.size() &&
            plan.goalSupport == plan::Support::Fixture) {
          mj_forward(m, d);
          weldAtCurrentPose(m, d, s.fixture);
        }
      }
    }
    reference(tp, q, v);
    setCtrl(true);
    step(m, d, s);
    measure();
    while (nextSample < plan.samples.size() && plan.samples[nextSample].t <= tp + 1e-9) {
      const Pose ring = bodyPose(d, s.puzzle.ringBody);
      const plan::Sample& ps = plan.samples[nextSample++];
      r.deviation = std::max(r.deviation, (ring.p - ps.ring.p).norm());
      r.deviationAngle = std::max(r.deviationAngle, sim::angleBetween(ring.q, ps.ring.q));
    }
    tp += dt;
  }
  mj_forward(m, d);
  for (int k = 0; k < m->nq; ++k)
    if (!std::isfinite(d->qpos[k])) r.diverged = true;
  const Pose fin = bodyPose(d, s.puzzle.ringBody);
  r.finalPosition = (fin.p - plan.goalRing.p).norm();
  r.finalAngle = sim::angleBetween(fin.q, plan.goalRing.q);
  r.simSeconds = d->time;
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpuSeconds = threadCpuSeconds() - cpu0;
  return r;
}

json toJson(const PlanRun& r) {
  json holds = json::array();
  for (const HoldRecord& h : r.holds)
    holds.push_back({{"arm", h.arm},
                     {"grasp", h.grasp},
                     {"t_grasp", h.tGrasp},
                     {"t_release", h.tRelease},
                     {"grip_s", h.gripSeconds},
                     {"max_slip_mm", h.maxSlip.position * 1e3},
                     {"max_slip_rad", h.maxSlip.angle},
                     {"max_slip_at_grasp_mm", h.maxSlip.atGrasp * 1e3},
                     {"pad_depth_mm", h.padDepth * 1e3},
                     {"other_hand_depth_mm", h.otherHandDepth * 1e3},
                     {"min_squeeze_n", h.squeezeMin}});
  return {{"plan", r.plan},
          {"holds", holds},
          {"ring_other_depth_mm", r.ringOther.depth * 1e3},
          {"ring_other_geom", r.ringOther.pair},
          {"ring_other_t", r.ringOtherTime},
          {"deviation_mm", r.deviation * 1e3},
          {"deviation_rad", r.deviationAngle},
          {"final_position_mm", r.finalPosition * 1e3},
          {"final_angle_rad", r.finalAngle},
          {"paused_s", r.paused},
          {"sim_s", r.simSeconds},
          {"wall_s", r.wallSeconds},
          {"cpu_s", r.cpuSeconds},
          {"diverged", r.diverged}};
}

// ------------------------------------------------------------------ hang / drop: supports

struct RestRun {
  Pose start, rest;
  double drop = 0;              // m, start z - rest z (world)
  double moved = 0, turned = 0; // m / rad from the start
  double restTime = -1;         // s when it became and stayed slower than 1 mm/s and 0.01 rad/s
  double finalSpeed = 0, finalSpin = 0;
  std::array<int, 2> linkStart{}, linkRest{};
  struct Touch {
    std::string geom;
    double depth = 0, force = 0;
    int count = 0;
  };
  std::vector<Touch> touches;   // ring contacts at the end, by the other geom
  double maxDepth = 0;          // m, over the whole run after 0.5 s
  double simSeconds = 0, wallSeconds = 0, cpuSeconds = 0;
};

RestRun runRest(const std::string& modelPath, const ModelSet& set, const Pose& ringWorld, double seconds) {
  Scene s = loadScene(modelPath, set);
  mjModel* m = s.model.get();
  sim::DataPtr dp = sim::makeData(m);
  mjData* d = dp.get();
  RestRun r;
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "home"));
  s.puzzle.setRingPose(std::span<double>(d->qpos, static_cast<size_t>(m->nq)), ringWorld);
  mju_zero(d->qvel, m->nv);
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT) d->ctrl[a] = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]];
  mj_forward(m, d);
  r.start = bodyPose(d, s.puzzle.ringBody);
  r.linkStart = s.puzzle.linking(m, r.start);
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  double slowSince = -1;
  while (d->time < seconds) {
    step(m, d, s);
    const double v = Eigen::Vector3d(d->qvel + s.ringDof).norm(), w = Eigen::Vector3d(d->qvel + s.ringDof + 3).norm();
    if (v < 0.001 && w < 0.01) {
      if (slowSince < 0) slowSince = d->time;
    } else {
      slowSince = -1;
    }
    if (d->time > 0.5)
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        if (m->geom_bodyid[con.geom1] == s.puzzle.ringBody || m->geom_bodyid[con.geom2] == s.puzzle.ringBody)
          r.maxDepth = std::max(r.maxDepth, -con.dist);
      }
  }
  r.restTime = slowSince;
  r.simSeconds = d->time;
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpuSeconds = threadCpuSeconds() - cpu0;
  r.finalSpeed = Eigen::Vector3d(d->qvel + s.ringDof).norm();
  r.finalSpin = Eigen::Vector3d(d->qvel + s.ringDof + 3).norm();
  mj_forward(m, d);
  r.rest = bodyPose(d, s.puzzle.ringBody);
  r.linkRest = s.puzzle.linking(m, r.rest);
  r.drop = r.start.p.z() - r.rest.p.z();
  r.moved = (r.rest.p - r.start.p).norm();
  r.turned = sim::angleBetween(r.start.q, r.rest.q);
  std::map<std::string, RestRun::Touch> byGeom;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    if (b1 != s.puzzle.ringBody && b2 != s.puzzle.ringBody) continue;
    const int other = b1 == s.puzzle.ringBody ? con.geom2 : con.geom1;
    const char* n = mj_id2name(m, mjOBJ_GEOM, other);
    RestRun::Touch& t = byGeom[n ? n : std::to_string(other)];
    t.geom = n ? n : std::to_string(other);
    t.depth = std::max(t.depth, -con.dist);
    mjtNum f[6];
    mj_contactForce(m, d, c, f);
    t.force += f[0];
    ++t.count;
  }
  for (auto& [k, t] : byGeom) r.touches.push_back(t);
  return r;
}

json toJson(const RestRun& r, const Pose& card) {
  json touches = json::array();
  for (const auto& t : r.touches)
    touches.push_back({{"geom", t.geom}, {"depth_mm", t.depth * 1e3}, {"normal_force_n", t.force}, {"contacts", t.count}});
  const Pose restCard = card.inverse() * r.rest;
  return {{"start_world", r.start.toArray7()},
          {"rest_world", r.rest.toArray7()},
          {"rest_card_frame", restCard.toArray7()},
          {"drop_mm", r.drop * 1e3},
          {"moved_mm", r.moved * 1e3},
          {"turned_rad", r.turned},
          {"rest_time_s", r.restTime},
          {"final_speed_mm_s", r.finalSpeed * 1e3},
          {"final_spin_rad_s", r.finalSpin},
          {"linking_start", r.linkStart},
          {"linking_rest", r.linkRest},
          {"touches", touches},
          {"max_depth_after_0_5s_mm", r.maxDepth * 1e3},
          {"sim_s", r.simSeconds},
          {"wall_s", r.wallSeconds},
          {"cpu_s", r.cpuSeconds}};
}

void printRest(const std::string& label, const RestRun& r, const Pose& card) {
  const Pose c = card.inverse() * r.rest;
  std::printf("%-50s drop %6.2f mm  moved %6.2f mm  turned %.4f rad  rest at %s  final %.3f mm/s %.4f rad/s  "
              "linking %d,%d -> %d,%d  max depth %.3f mm  sim/wall %.2f\n",
              label.c_str(), r.drop * 1e3, r.moved * 1e3, r.turned,
              r.restTime >= 0 ? (std::to_string(r.restTime).substr(0, 5) + " s").c_str() : "never",
              r.finalSpeed * 1e3, r.finalSpin, r.linkStart[0], r.linkStart[1], r.linkRest[0], r.linkRest[1],
              r.maxDepth * 1e3, r.wallSeconds > 0 ? r.simSeconds / r.wallSeconds : 0.0);
  std::printf("    rest pose in the card frame: %.4f %.4f %.4f  quat %.4f %.4f %.4f %.4f\n", c.p.x(), c.p.y(), c.p.z(),
              c.q.w(), c.q.x(), c.q.y(), c.q.z());
  for (const auto& t : r.touches)
    std::printf("    touches %-16s %2d contacts, depth %.3f mm, normal force %.3f N\n", t.geom.c_str(), t.count,
                t.depth * 1e3, t.force);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_grasp_physics: friction grasps and supports in MuJoCo physics (docs/physics.md)"};
  app.require_subcommand(1);
  app.fallthrough();
  std::string modelPath = sim::sourcePath("models/scene.xml");
  std::vector<std::string> sets;
  std::string jsonOut;
  app.add_option("--model", modelPath, "scene MJCF")->check(CLI::ExistingFile);
  app.add_option("--model-set", sets, "contact model overrides key=value,... (see the source header)");
  app.add_option("--json", jsonOut, "write every measurement here");

  CLI::App* grasp = app.add_subcommand("grasp", "the 24-grasp sweep in free space");
  std::string armText = "both", graspText = "all";
  GraspOptions go;
  grasp->add_option("--arm", armText, "right, left or both")->check(CLI::IsMember({"right", "left", "both"}));
  grasp->add_option("--grasps", graspText, "grasp ids, comma separated, or all");
  grasp->add_option("--ring", go.ringSpec, "ring pose in the card frame (scenario syntax)");
  grasp->add_option("--speed", go.speed, "rad/s of the fastest joint");
  grasp->add_option("--accel", go.accel, "rad/s^2 of the fastest joint (trapezoid legs); 0: velocity steps");
  grasp->add_option("--open-at", go.openAt, "open the fingers this many s into the motion");
  grasp->add_option("--hold", go.hold, "s still after the motion");
  grasp->add_flag("!--no-motion", go.motion, "no motion legs: only the still hold");

  CLI::App* planCmd = app.add_subcommand("plan", "a real plan played with friction holds");
  std::vector<std::string> planPaths;
  std::string planModel;
  PlanOptions po;
  planCmd->add_option("--plan", planPaths, "plan.json (tangle solve --out DIR)")->required()->check(CLI::ExistingFile);
  planCmd->add_option("--plan-model", planModel, "model to play it on (default: the plan's scene.xml)");
  planCmd->add_option("--grip-wait", po.gripWait, "s the plan waits at most for a grip");

  CLI::App* hang = app.add_subcommand("hang", "a hooked ring released on the card");
  std::vector<std::string> hangSpecs{"-0.08,0.08,0:x20y90z180"};
  double hangSeconds = 3;
  hang->add_option("--start", hangSpecs, "ring pose(s) in the card frame (scenario syntax)");
  hang->add_option("--seconds", hangSeconds, "simulated seconds");

  CLI::App* drop = app.add_subcommand("drop", "the ring dropped flat onto the table");
  double dropHeight = 0.005, dropSeconds = 3;
  std::string dropAt;
  drop->add_option("--height", dropHeight, "m between the tube and the table top at release");
  drop->add_option("--at", dropAt, "ring pose in the world (x,y,z[:rot]); default: on the table's centre");
  drop->add_option("--seconds", dropSeconds, "simulated seconds");

  CLI11_PARSE(app, argc, argv);
  try {
    sim::installMujocoHandlers();
    if (sets.empty()) sets.push_back("");
    json all = json::array();
    if (*grasp) {
      const std::vector<int> ids = parseGraspList(graspText);
      std::vector<Side> sides;
      if (armText != "left") sides.push_back(Side::Right);
      if (armText != "right") sides.push_back(Side::Left);
      std::printf("%-60s %5s %6s %6s %7s %7s %7s %7s %7s %6s %6s\n", "model set", "runs", "grip", "N/pad", "slip",
                  "slip", "pad", "maxslip", "maxang", "sim/", "sim/");
      std::printf("%-60s %5s %6s %6s %7s %7s %7s %7s %7s %6s %6s\n", "", "", "s", "med", "mm med", "rad med",
                  "mm max", "mm", "rad", "wall", "cpu");
      for (const std::string& text : sets) {
        const ModelSet set = parseModelSet(text);
        json rows = json::array();
        std::vector<double> grip, squeeze, slip, ang, pad, sim, wall, cpu;
        double maxSlip = 0, maxAng = 0, maxPad = 0;
        int runs = 0;
        for (Side side : sides)
          for (int gid : ids) {
            const GraspRun r = runGrasp(modelPath, set, side, gid, go);
            rows.push_back(toJson(r));
            if (!r.reachable) {
              if (std::getenv("BENCH_VERBOSE"))
                std::printf("  %-5s %2d %-22s %s\n", r.arm.c_str(), r.grasp, r.name.c_str(), r.skipped.c_str());
              continue;
            }
            ++runs;
            grip.push_back(r.gripSeconds);
            squeeze.push_back(r.squeeze / 2);
            cpu.push_back(r.cpuSeconds);
            slip.push_back(r.maxSlip.position * 1e3);
            ang.push_back(r.maxSlip.angle);
            pad.push_back(r.padDepth * 1e3);
            sim.push_back(r.simSeconds);
            wall.push_back(r.wallSeconds);
            maxSlip = std::max(maxSlip, r.maxSlip.position * 1e3);
            maxAng = std::max(maxAng, r.maxSlip.angle);
            maxPad = std::max(maxPad, r.padDepth * 1e3);
            if (std::getenv("BENCH_VERBOSE"))
              std::printf("  %-5s %2d %-22s grip %.3f s  %.1f N  slip %.2f mm %.4f rad (end %.2f)  pad %.2f mm  "
                          "hand %.2f  other %.2f %s  spin %.1f  %s  [%s]\n",
                          r.arm.c_str(), r.grasp, r.name.c_str(), r.gripSeconds, r.squeeze, r.maxSlip.position * 1e3,
                          r.maxSlip.angle, r.endSlip.position * 1e3, r.padDepth * 1e3, r.otherHandDepth * 1e3,
                          r.ringOther.depth * 1e3, r.ringOther.pair.c_str(), r.toolSpin,
                          r.opened ? ("opened: fell " + std::to_string(r.dropAfterOpen * 1e3) + " mm").c_str() : "",
                          r.ringSpec.c_str());
          }
        double simSum = 0, wallSum = 0, cpuSum = 0;
        for (size_t i = 0; i < sim.size(); ++i) simSum += sim[i], wallSum += wall[i], cpuSum += cpu[i];
        std::printf("%-60s %5d %6.3f %6.1f %7.2f %7.4f %7.2f %7.2f %7.4f %6.2f %6.2f\n", set.text.c_str(), runs,
                    median(grip), median(squeeze), median(slip), median(ang), maxPad, maxSlip, maxAng,
                    wallSum > 0 ? simSum / wallSum : 0.0, cpuSum > 0 ? simSum / cpuSum : 0.0);
        std::fflush(stdout);
        sim::ModelPtr probe = sim::loadModel(modelPath);
        applyModelSet(probe.get(), set);
        all.push_back({{"model_set", set.text}, {"pad_tube_contact", padTubeContact(probe.get())}, {"runs", rows}});
      }
    }
    if (*planCmd) {
      std::printf("%-44s %-44s %5s %7s %7s %7s %7s %7s %7s %6s %6s\n", "model set", "plan", "holds", "slip", "slip",
                  "pad", "ring-x", "dev", "final", "sim/", "sim/");
      std::printf("%-44s %-44s %5s %7s %7s %7s %7s %7s %7s %6s %6s\n", "", "", "", "mm max", "rad max", "mm max",
                  "mm max", "mm max", "mm", "wall", "cpu");
      for (const std::string& text : sets) {
        const ModelSet set = parseModelSet(text);
        json rows = json::array();
        for (const std::string& path : planPaths) {
          const PlanRun r = runPlan(path, planModel, set, po);
          rows.push_back(toJson(r));
          double slip = 0, ang = 0, pad = 0;
          for (const HoldRecord& h : r.holds) {
            slip = std::max(slip, h.maxSlip.position * 1e3);
            ang = std::max(ang, h.maxSlip.angle);
            pad = std::max(pad, h.padDepth * 1e3);
          }
          std::printf("%-44s %-44s %5zu %7.2f %7.4f %7.2f %7.2f %7.2f %7.2f %6.2f %6.2f%s\n",
                      set.text.substr(0, 44).c_str(), path.substr(path.size() > 44 ? path.size() - 44 : 0).c_str(),
                      r.holds.size(), slip, ang, pad, r.ringOther.depth * 1e3, r.deviation * 1e3,
                      r.finalPosition * 1e3, r.wallSeconds > 0 ? r.simSeconds / r.wallSeconds : 0.0,
                      r.cpuSeconds > 0 ? r.simSeconds / r.cpuSeconds : 0.0, r.diverged ? "  DIVERGED" : "");
          if (std::getenv("BENCH_VERBOSE")) {
            for (const HoldRecord& h : r.holds)
              std::printf("    %-5s grasp %2d  t %.2f-%.2f  grip %.3f s  slip %.2f mm %.4f rad (at grasp %.2f mm)  pad %.2f mm  "
                          "hand %.2f mm  min force %.1f N\n",
                          h.arm.c_str(), h.grasp, h.tGrasp, h.tRelease, h.gripSeconds, h.maxSlip.position * 1e3,
                          h.maxSlip.angle, h.maxSlip.atGrasp * 1e3, h.padDepth * 1e3, h.otherHandDepth * 1e3, h.squeezeMin);
            std::printf("    ring vs %s %.2f mm at t %.2f; paused %.2f s\n", r.ringOther.pair.c_str(), r.ringOther.depth * 1e3,
                        r.ringOtherTime, r.paused);
          }
          std::fflush(stdout);
        }
        all.push_back({{"model_set", set.text}, {"plans", rows}});
      }
    }
    if (*hang || *drop) {
      for (const std::string& text : sets) {
        const ModelSet set = parseModelSet(text);
        sim::ModelPtr probe = sim::loadModel(modelPath);
        const sim::Puzzle pz = sim::Puzzle::find(probe.get(), modelPath);
        const Pose card = pz.cardPose(probe.get());
        json rows = json::array();
        if (*hang)
          for (const std::string& spec : hangSpecs) {
            const Pose start = card * planner::parsePoseSpec(spec, "--start", "start");
            const RestRun r = runRest(modelPath, set, start, hangSeconds);
            printRest(set.text + " hang " + spec, r, card);
            rows.push_back(toJson(r, card));
            rows.back()["case"] = "hang " + spec;
          }
        if (*drop) {
          Pose at;
          if (!dropAt.empty()) {
            at = planner::parsePoseSpec(dropAt, "--at", "at");
          } else {
            const int top = sim::requireId(probe.get(), mjOBJ_GEOM, "table_top", modelPath);
            sim::DataPtr pd = sim::makeData(probe.get());
            mj_forward(probe.get(), pd.get());
            at.p = Eigen::Vector3d(pd->geom_xpos + 3 * top);
            at.p.z() += probe->geom_size[3 * top + 2] + pz.ring.tubeRadius + dropHeight;
          }
          const RestRun r = runRest(modelPath, set, at, dropSeconds);
          printRest(set.text + " drop", r, Pose{});
          rows.push_back(toJson(r, Pose{}));
          rows.back()["case"] = "drop";
        }
        all.push_back({{"model_set", set.text}, {"rest", rows}});
      }
    }
    if (!jsonOut.empty()) std::ofstream(jsonOut) << all.dump(1) << "\n";
  } catch (const InputError& e) {
    std::fprintf(stderr, "bench_grasp_physics: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_grasp_physics: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
