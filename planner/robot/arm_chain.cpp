#include "planner/robot/arm_chain.hpp"

#include <algorithm>

#include "sim/error.hpp"

namespace tangle::planner {

namespace {
Eigen::Vector3d vec3(const mjtNum* v) { return {v[0], v[1], v[2]}; }
Eigen::Quaterniond quat(const mjtNum* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }
}  // namespace

ArmChain::ArmChain(const mjModel* m, int site, const std::array<int, 7>& dofQposAdr, const std::string& where) {
  std::vector<int> bodies;
  for (int b = m->site_bodyid[site]; b != 0; b = m->body_parentid[b]) bodies.push_back(b);
  std::reverse(bodies.begin(), bodies.end());
  std::array<bool, 7> found{};
  for (int b : bodies) {
    Link l{vec3(m->body_pos + 3 * b), quat(m->body_quat + 4 * b), {}};
    for (int j = m->body_jntadr[b]; j >= 0 && j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      const int type = m->jnt_type[j];
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
        throw InputError(where, mj_id2name(m, mjOBJ_JOINT, j) ? mj_id2name(m, mjOBJ_JOINT, j) : "joint",
                         "a ball or free joint on the arm's chain is not supported by the IK");
      const int adr = m->jnt_qposadr[j];
      const auto it = std::find(dofQposAdr.begin(), dofQposAdr.end(), adr);
      const int armIndex = it == dofQposAdr.end() ? -1 : static_cast<int>(it - dofQposAdr.begin());
      if (armIndex >= 0) found[armIndex] = true;
      l.joints.push_back({type == mjJNT_HINGE, adr, m->qpos0[adr], vec3(m->jnt_pos + 3 * j),
                          vec3(m->jnt_axis + 3 * j), armIndex});
    }
    links_.push_back(std::move(l));
  }
  if (std::find(found.begin(), found.end(), false) != found.end())
    throw InputError(where, mj_id2name(m, mjOBJ_SITE, site), "an arm joint is not on the chain to this site");
  sitePos_ = vec3(m->site_pos + 3 * site);
  siteQuat_ = quat(m->site_quat + 4 * site);
}

ArmChain::Result ArmChain::evaluate(const mjtNum* qpos, bool withJacobian) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::array<Eigen::Vector3d, 7> anchor, axis;
  for (const Link& l : links_) {
    p += q * l.pos;
    q = q * l.quat;
    for (const Joint& j : l.joints) {
      const Eigen::Vector3d xaxis = q * j.axis;
      const Eigen::Vector3d xanchor = q * j.pos + p;
      const double angle = qpos[j.qposAdr] - j.qpos0;
      if (j.hinge) {
        q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, j.axis));
        p = xanchor - q * j.pos;
      } else {
        p += xaxis * angle;
      }
      if (j.armIndex >= 0) {
        anchor[j.armIndex] = xanchor;
        axis[j.armIndex] = xaxis;
      }
    }
    q.normalize();
  }
  Result r;
  r.tool.p = p + q * sitePos_;
  r.tool.q = (q * siteQuat_).normalized();
  if (withJacobian)
    for (int i = 0; i < 7; ++i) {
      r.jacobian.block<3, 1>(0, i) = axis[i].cross(r.tool.p - anchor[i]);
      r.jacobian.block<3, 1>(3, i) = axis[i];
    }
  return r;
}

}  // namespace tangle::planner
