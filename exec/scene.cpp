#include "exec/scene.hpp"

#include <cstdio>

#include "sim/collision.hpp"
#include "sim/world.hpp"

namespace tangle::exec {

const char* categoryName(int c) {
  switch (c) {
    case kRobot: return "robot";
    case kRing: return "ring";
    case kCard: return "card";  // card and stand
    case kObstacle: return "obstacle";
    default: return "world";
  }
}

ExecScene::ExecScene(const mjModel* m, const std::string& where) : puzzle(sim::Puzzle::find(m, where)) {
  palm = {sim::requireId(m, mjOBJ_BODY, "r_gripper_palm_link", where),
          sim::requireId(m, mjOBJ_BODY, "l_gripper_palm_link", where)};
  toolSite = {sim::requireId(m, mjOBJ_SITE, "r_gripper_tool_frame", where),
              sim::requireId(m, mjOBJ_SITE, "l_gripper_tool_frame", where)};
  category.assign(static_cast<std::size_t>(m->nbody), kOther);
  const int robotRoot = mj_name2id(m, mjOBJ_BODY, "base_footprint");
  if (robotRoot >= 0)
    for (int b : sim::subtreeBodies(m, robotRoot)) category[static_cast<std::size_t>(b)] = kRobot;
  for (int b : sim::subtreeBodies(m, puzzle.cardBody)) category[static_cast<std::size_t>(b)] = kCard;
  category[static_cast<std::size_t>(puzzle.ringBody)] = kRing;
  for (int b = 1; b < m->nbody; ++b) {
    const char* n = mj_id2name(m, mjOBJ_BODY, b);
    if (n && std::string(n).rfind("obstacle_", 0) == 0) category[static_cast<std::size_t>(b)] = kObstacle;
  }
  for (std::size_t a = 0; a < 2; ++a) {
    hand[a].assign(static_cast<std::size_t>(m->nbody), 0);
    for (int b : sim::subtreeBodies(m, palm[a])) hand[a][static_cast<std::size_t>(b)] = 1;
  }
  ringDof = m->jnt_dofadr[puzzle.ringJoint];
  for (std::size_t a = 0; a < 2; ++a) {
    const std::string side = a == 0 ? "r" : "l";
    pads[a] = {mj_name2id(m, mjOBJ_GEOM, (side + "_gripper_l_finger_tip_pad").c_str()),
               mj_name2id(m, mjOBJ_GEOM, (side + "_gripper_r_finger_tip_pad").c_str())};
    const int joint = mj_name2id(m, mjOBJ_JOINT, (side + "_gripper_l_finger_joint").c_str());
    if (joint < 0) continue;
    gripperDof[a] = m->jnt_dofadr[joint];
    for (int u = 0; u < m->nu; ++u)
      if (m->actuator_trntype[u] == mjTRN_JOINT && m->actuator_trnid[2 * u] == joint) gripperActuator[a] = u;
  }
}

sim::Pose bodyPose(const mjData* d, int b) { return sim::Pose::fromMujoco(d->xpos + 3 * b, d->xquat + 4 * b); }

sim::Pose sitePose(const mjData* d, int s) {
  mjtNum q[4];
  mju_mat2Quat(q, d->site_xmat + 9 * s);
  return sim::Pose::fromMujoco(d->site_xpos + 3 * s, q);
}

std::string geomLabel(const mjModel* m, int g) {
  const char* gn = mj_id2name(m, mjOBJ_GEOM, g);
  const char* bn = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
  std::string s = gn ? gn : "geom " + std::to_string(g);
  s += " (";
  s += bn ? bn : "body " + std::to_string(m->geom_bodyid[g]);
  return s + ")";
}

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace tangle::exec
