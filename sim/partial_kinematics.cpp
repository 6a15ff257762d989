#include "sim/partial_kinematics.hpp"

#include <cstring>

namespace tangle::sim {

namespace {

bool sameBits(const mjtNum* a, const mjtNum* b, int n) { return std::memcmp(a, b, sizeof(mjtNum) * n) == 0; }

}  // namespace

PartialKinematics::PartialKinematics(const mjModel* m)
    : geoms_(static_cast<size_t>(m->nbody)),
      needsInertialFrame_(static_cast<size_t>(m->nbody), 0),
      qposBody_(static_cast<size_t>(m->nq), 0) {
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    const int size = type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1;
    for (int k = 0; k < size; ++k) qposBody_[m->jnt_qposadr[j] + k] = m->jnt_bodyid[j];
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (!m->geom_contype[g] && !m->geom_conaffinity[g]) continue;
    geoms_[m->geom_bodyid[g]].push_back(g);
    if (m->geom_sameframe[g] == 2) needsInertialFrame_[m->geom_bodyid[g]] = 1;
  }
}

// Body b from its parent, its own joints and qpos: mj_kinematics' body step, call for call.
void PartialKinematics::computeBody(const mjModel* m, mjData* d, int b) const {
  mjtNum pos[3], quat[4];
  if (m->body_jntnum[b] == 1 && m->jnt_type[m->body_jntadr[b]] == mjJNT_FREE) {
    const int qadr = m->jnt_qposadr[m->body_jntadr[b]];
    mju_copy3(pos, d->qpos + qadr);
    mju_copy4(quat, d->qpos + qadr + 3);
  } else {
    const int parent = m->body_parentid[b];
    const bool mocap = m->body_mocapid[b] >= 0;
    const mjtNum* bodyPos = mocap ? d->mocap_pos + 3 * m->body_mocapid[b] : m->body_pos + 3 * b;
    const mjtNum* bodyQuat = mocap ? d->mocap_quat + 4 * m->body_mocapid[b] : m->body_quat + 4 * b;
    mjtNum vec[3];
    mju_rotVecMat(vec, bodyPos, d->xmat + 9 * parent);
    mju_add3(pos, d->xpos + 3 * parent, vec);
    mju_mulQuat(quat, d->xquat + 4 * parent, bodyQuat);
    for (int j = 0; j < m->body_jntnum[b]; ++j) {
      const int jid = m->body_jntadr[b] + j, qadr = m->jnt_qposadr[jid];
      mjtNum axis[3], anchor[3];
      mju_rotVecQuat(axis, m->jnt_axis + 3 * jid, quat);
      mju_rotVecQuat(anchor, m->jnt_pos + 3 * jid, quat);
      mju_addTo3(anchor, pos);
      if (m->jnt_type[jid] == mjJNT_SLIDE) {
        mju_addToScl3(pos, axis, d->qpos[qadr] - m->qpos0[qadr]);
        continue;
      }
      // hinge or ball (a free joint is always its body's only joint)
      mjtNum local[4], rotated[4], off[3], arm[3];
      if (m->jnt_type[jid] == mjJNT_BALL)
        mju_copy4(local, d->qpos + qadr);
      else
        mju_axisAngle2Quat(local, m->jnt_axis + 3 * jid, d->qpos[qadr] - m->qpos0[qadr]);
      mju_mulQuat(rotated, quat, local);
      mju_copy4(quat, rotated);
      // keep the joint anchor fixed under the rotation
      mju_sub3(off, anchor, pos);
      mju_rotVecQuat(arm, m->jnt_pos + 3 * jid, quat);
      for (int k = 0; k < 3; ++k) pos[k] += off[k] - arm[k];
    }
  }
  mju_normalize4(quat);
  mju_copy4(d->xquat + 4 * b, quat);
  mju_copy3(d->xpos + 3 * b, pos);
  mju_quat2Mat(d->xmat + 9 * b, quat);
}

void PartialKinematics::update(const mjModel* m, mjData* d, State& s) const {
  mj_normalizeQuat(m, d->qpos);
  for (int i = 0; i < m->nmocap; ++i) mju_normalize4(d->mocap_quat + 4 * i);
  s.moved.clear();
  std::vector<char>& dirty = s.dirty;
  if (!s.initialised) {
    s.qpos.assign(d->qpos, d->qpos + m->nq);
    s.mocapPos.assign(d->mocap_pos, d->mocap_pos + 3 * m->nmocap);
    s.mocapQuat.assign(d->mocap_quat, d->mocap_quat + 4 * m->nmocap);
    dirty.assign(static_cast<size_t>(m->nbody), 1);
    // the world frame, as mj_kinematics sets it
    mju_zero3(d->xpos);
    mju_unit4(d->xquat);
    mju_zero3(d->xipos);
    mju_zero(d->xmat, 9);
    mju_zero(d->ximat, 9);
    d->xmat[0] = d->xmat[4] = d->xmat[8] = 1;
    d->ximat[0] = d->ximat[4] = d->ximat[8] = 1;
  } else {
    dirty.assign(static_cast<size_t>(m->nbody), 0);
    for (int k = 0; k < m->nq; ++k)
      if (!sameBits(d->qpos + k, s.qpos.data() + k, 1)) {
        dirty[qposBody_[k]] = 1;
        s.qpos[k] = d->qpos[k];
      }
    for (int b = 1; b < m->nbody; ++b) {
      const int id = m->body_mocapid[b];
      if (id < 0 || (sameBits(d->mocap_pos + 3 * id, s.mocapPos.data() + 3 * id, 3) &&
                     sameBits(d->mocap_quat + 4 * id, s.mocapQuat.data() + 4 * id, 4)))
        continue;
      dirty[b] = 1;
      mju_copy3(s.mocapPos.data() + 3 * id, d->mocap_pos + 3 * id);
      mju_copy4(s.mocapQuat.data() + 4 * id, d->mocap_quat + 4 * id);
    }
  }
  if (dirty[0]) s.moved.push_back(0);
  // parents come before their children in MuJoCo's body order
  for (int b = 1; b < m->nbody; ++b) {
    if (!dirty[b] && !dirty[m->body_parentid[b]]) continue;
    dirty[b] = 1;
    computeBody(m, d, b);
    s.moved.push_back(b);
  }
  for (int b : s.moved) {
    if (needsInertialFrame_[b])
      mj_local2Global(d, d->xipos + 3 * b, d->ximat + 9 * b, m->body_ipos + 3 * b, m->body_iquat + 4 * b, b,
                      m->body_sameframe[b]);
    for (int g : geoms_[b])
      mj_local2Global(d, d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m->geom_pos + 3 * g, m->geom_quat + 4 * g, b,
                      m->geom_sameframe[g]);
  }
  s.initialised = true;
}

}  // namespace tangle::sim
