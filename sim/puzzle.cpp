#include "sim/puzzle.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::sim {

Puzzle Puzzle::find(const mjModel* m, const std::string& where) {
  Puzzle p;
  p.cardBody = requireId(m, mjOBJ_BODY, "card", where);
  p.standBody = requireId(m, mjOBJ_BODY, "stand", where);
  p.ringBody = requireId(m, mjOBJ_BODY, "ring", where);
  p.holeSite[0] = requireId(m, mjOBJ_SITE, "hole_a", where);
  p.holeSite[1] = requireId(m, mjOBJ_SITE, "hole_b", where);
  if (m->body_jntnum[p.ringBody] != 1 || m->jnt_type[m->body_jntadr[p.ringBody]] != mjJNT_FREE)
    throw InputError(where, "body 'ring'", "must have exactly one free joint");
  p.ringJoint = m->body_jntadr[p.ringBody];
  p.ringQposAdr = m->jnt_qposadr[p.ringJoint];
  for (int s : p.holeSite)
    if (m->site_type[s] != mjGEOM_BOX || m->site_bodyid[s] != p.cardBody)
      throw InputError(where, std::string("site '") + mj_id2name(m, mjOBJ_SITE, s) + "'",
                       "must be a box site on body 'card'");
  p.ring = ringGeometry(m, p.ringBody, where);
  return p;
}

Pose Puzzle::cardPose(const mjModel* m) const {
  Pose world;
  for (int b = cardBody; b != 0; b = m->body_parentid[b])
    world = Pose::fromMujoco(m->body_pos + 3 * b, m->body_quat + 4 * b) * world;
  return world;
}

Pose Puzzle::ringPose(std::span<const double> qpos) const {
  return Pose::fromMujoco(&qpos[ringQposAdr], &qpos[ringQposAdr + 3]);
}

void Puzzle::setRingPose(std::span<double> qpos, const Pose& world) const {
  world.toMujoco(&qpos[ringQposAdr], &qpos[ringQposAdr + 3]);
}

namespace {
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(std::int64_t x) {
    for (int i = 0; i < 8; ++i) {
      h ^= static_cast<std::uint64_t>(x >> (8 * i)) & 0xff;
      h *= 1099511628211ull;
    }
  }
  void add(double x) { add(static_cast<std::int64_t>(std::llround(x * 1e9))); }
};
}  // namespace

std::string Puzzle::geometryFingerprint(const mjModel* m) const {
  Fnv f;
  const Pose cardInv = cardPose(m).inverse();
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b != cardBody && b != standBody && b != ringBody) continue;
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;  // visual only
    // Card and stand geoms in the card frame; ring geoms in the ring frame.
    Pose body;
    if (b == standBody) body = cardInv * [&] {
      Pose w;
      for (int a = standBody; a != 0; a = m->body_parentid[a]) w = Pose::fromMujoco(m->body_pos + 3 * a, m->body_quat + 4 * a) * w;
      return w;
    }();
    const Pose local = body * Pose::fromMujoco(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
    f.add(static_cast<std::int64_t>(b == ringBody ? 2 : b == standBody ? 1 : 0));
    f.add(static_cast<std::int64_t>(m->geom_type[g]));
    for (int i = 0; i < 3; ++i) f.add(m->geom_size[3 * g + i]);
    for (int i = 0; i < 3; ++i) f.add(local.p[i]);
    const Eigen::Quaterniond q = local.q.w() < 0 ? Eigen::Quaterniond(-local.q.coeffs()) : local.q;
    for (int i = 0; i < 4; ++i) f.add(q.coeffs()[i]);
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

bool Puzzle::hasOtherGeoms(const mjModel* m) const {
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == cardBody || b == standBody || b == ringBody) continue;
    if (m->geom_contype[g] || m->geom_conaffinity[g]) return true;
  }
  return false;
}

std::array<int, 2> Puzzle::linking(const mjModel* m, const Pose& ringWorld) const {
  const Pose card = cardPose(m);
  std::array<int, 2> out{};
  for (int i = 0; i < 2; ++i) {
    const int s = holeSite[i];
    HoleRect h;
    h.pose = card * Pose::fromMujoco(m->site_pos + 3 * s, m->site_quat + 4 * s);
    h.halfX = m->site_size[3 * s];
    h.halfY = m->site_size[3 * s + 1];
    out[i] = linkingNumber(ringWorld, ring.centreRadius, h);
  }
  return out;
}

}  // namespace tangle::sim
