#include "sim/collision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/error.hpp"

namespace tangle::sim {

namespace {

// Half-extents of a geom's bounding box in its own frame; false for unbounded geoms (planes).
bool localExtents(const mjModel* m, int g, double e[3]) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      e[0] = s[0], e[1] = s[1], e[2] = s[2];
      return true;
    case mjGEOM_SPHERE:
      e[0] = e[1] = e[2] = s[0];
      return true;
    case mjGEOM_CAPSULE:
      e[0] = e[1] = s[0], e[2] = s[1] + s[0];
      return true;
    case mjGEOM_CYLINDER:
      e[0] = e[1] = s[0], e[2] = s[1];
      return true;
    default:
      if (m->geom_rbound[g] <= 0) return false;
      e[0] = e[1] = e[2] = m->geom_rbound[g];  // meshes: bounding sphere (centred on the geom frame)
      return true;
  }
}

// Are the boxes separated along the axes of box A (columns of Ra)?
bool separatedOnAxesOf(const mjtNum* Ra, const double ea[3], const mjtNum* Rb, const double eb[3],
                       const double t[3]) {
  for (int i = 0; i < 3; ++i) {
    // axis i of A = column i of the row-major xmat
    const double ax[3] = {Ra[i], Ra[3 + i], Ra[6 + i]};
    double proj = 0;
    for (int j = 0; j < 3; ++j) proj += eb[j] * std::abs(ax[0] * Rb[j] + ax[1] * Rb[3 + j] + ax[2] * Rb[6 + j]);
    if (std::abs(ax[0] * t[0] + ax[1] * t[1] + ax[2] * t[2]) > ea[i] + proj) return true;
  }
  return false;
}

bool excluded(const mjModel* m, int b1, int b2) {
  const int s1 = ((b1 + 1) << 16) + b2 + 1, s2 = ((b2 + 1) << 16) + b1 + 1;
  for (int i = 0; i < m->nexclude; ++i)
    if (m->exclude_signature[i] == s1 || m->exclude_signature[i] == s2) return true;
  return false;
}

// A contact filter replaces MuJoCo's whole geom-pair filter, so its rules must all hold: same
// rigid body (incl. static-static), parent-child unless disabled, contype/conaffinity here, and
// <exclude>, which obbPrefilter tests last because its linear scan was a quarter of all planning time.
bool mujocoFilterRejects(const mjModel* m, int g1, int g2) {
  const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
  const int w1 = m->body_weldid[b1], w2 = m->body_weldid[b2];
  if (w1 == w2) return true;
  if (!(m->opt.disableflags & mjDSBL_FILTERPARENT) && w1 && w2) {
    const int p1 = m->body_weldid[m->body_parentid[w1]], p2 = m->body_weldid[m->body_parentid[w2]];
    if (w1 == p2 || w2 == p1) return true;
  }
  return !((m->geom_contype[g1] & m->geom_conaffinity[g2]) || (m->geom_contype[g2] & m->geom_conaffinity[g1]));
}

// The allowance of the check running on this thread. Its pairs would be discarded after the
// narrow phase anyway, so they are skipped before it: a moving arm's check then computes only the
// contacts that arm can make, not those of the held ring with the card beside it.
thread_local const ContactAllowance* checkAllowance = nullptr;

struct AllowanceScope {
  explicit AllowanceScope(const ContactAllowance* a) : previous(checkAllowance) { checkAllowance = a; }
  ~AllowanceScope() { checkAllowance = previous; }
  const ContactAllowance* previous;
};

int obbPrefilter(const mjModel* m, mjData* d, int g1, int g2) {
  if (checkAllowance && checkAllowance->allowed(m->geom_bodyid[g1], m->geom_bodyid[g2])) return 1;
  if (mujocoFilterRejects(m, g1, g2)) return 1;
  const double margin = std::max(m->geom_margin[g1], m->geom_margin[g2]);
  const mjtNum* c1 = d->geom_xpos + 3 * g1;
  const mjtNum* c2 = d->geom_xpos + 3 * g2;
  // Bounding spheres first (planes have rbound 0 and skip it): the cheapest rejection.
  if (m->geom_rbound[g1] > 0 && m->geom_rbound[g2] > 0) {
    const double r = m->geom_rbound[g1] + m->geom_rbound[g2] + margin;
    const double dx = c2[0] - c1[0], dy = c2[1] - c1[1], dz = c2[2] - c1[2];
    if (dx * dx + dy * dy + dz * dz > r * r) return 1;
  }
  double e1[3], e2[3];
  if (localExtents(m, g1, e1) && localExtents(m, g2, e2)) {
    for (double& x : e1) x += margin;
    const double t[3] = {c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2]};
    const mjtNum* R1 = d->geom_xmat + 9 * g1;
    const mjtNum* R2 = d->geom_xmat + 9 * g2;
    if (separatedOnAxesOf(R1, e1, R2, e2, t) || separatedOnAxesOf(R2, e2, R1, e1, t)) return 1;
  }
  return m->nexclude && excluded(m, m->geom_bodyid[g1], m->geom_bodyid[g2]) ? 1 : 0;
}

}  // namespace

void setContactPrefilter(bool enabled) { mjcb_contactfilter = enabled ? obbPrefilter : nullptr; }
bool contactPrefilterEnabled() { return mjcb_contactfilter == obbPrefilter; }

ContactAllowance::ContactAllowance(const mjModel* m)
    : nbody_(m->nbody), allowed_(static_cast<size_t>(m->nbody) * m->nbody, 0) {}

void ContactAllowance::allow(std::span<const int> a, std::span<const int> b) {
  for (int i : a)
    for (int j : b) {
      allowed_[i * nbody_ + j] = 1;
      allowed_[j * nbody_ + i] = 1;
    }
}

std::vector<int> subtreeBodies(const mjModel* m, int root) {
  std::vector<int> out;
  for (int b = 0; b < m->nbody; ++b) {
    int a = b;
    while (a != root && a != 0) a = m->body_parentid[a];
    if (a == root) out.push_back(b);
  }
  return out;
}

CollisionChecker::CollisionChecker(const mjModel* m, CheckerOptions options)
    : model_(m), options_(options) {
  installMujocoHandlers();
  // Always a private copy: its geom margins carry the clearance, and its mjData need no
  // dynamics stack. The scene's automatic nstack is 44 MB, which mj_makeData zeroes for every
  // pooled mjData (~25 ms each, a tenth of a CenterHook solve); kinematics and collision need
  // a few kB of it.
  ownedCopy_.reset(mj_copyModel(nullptr, m));
  for (int g = 0; g < ownedCopy_->ngeom; ++g) ownedCopy_->geom_margin[g] += options_.clearance;
  ownedCopy_->nstack = std::min(ownedCopy_->nstack, kCheckerStack);
  model_ = ownedCopy_.get();
}

CollisionChecker::~CollisionChecker() = default;

DataPtr CollisionChecker::acquire() const {
  {
    std::lock_guard<std::mutex> lock(poolMutex_);
    if (!pool_.empty()) {
      DataPtr d = std::move(pool_.back());
      pool_.pop_back();
      return d;
    }
  }
  return makeData(model_);
}

void CollisionChecker::release(DataPtr d) const {
  std::lock_guard<std::mutex> lock(poolMutex_);
  pool_.push_back(std::move(d));
}

CheckResult CollisionChecker::check(std::span<const double> qpos,
                                    const ContactAllowance* allowance) const {
  if (static_cast<int>(qpos.size()) != model_->nq)
    throw std::invalid_argument("CollisionChecker::check: qpos has " + std::to_string(qpos.size()) +
                                " values, the model has nq = " + std::to_string(model_->nq));
  return check([&](mjData* d) { mju_copy(d->qpos, qpos.data(), model_->nq); }, allowance);
}

CheckResult CollisionChecker::check(const std::function<void(mjData*)>& setState,
                                    const ContactAllowance* allowance) const {
  DataPtr d = acquire();
  setState(d.get());
  d->warning[mjWARN_CONTACTFULL].number = 0;
  mj_kinematics(model_, d.get());
  {
    AllowanceScope scope(allowance);
    mj_collision(model_, d.get());
  }
  if (d->warning[mjWARN_CONTACTFULL].number > 0) {
    release(std::move(d));
    // Dropped contacts would make a colliding state look free: never answer in that case.
    throw ContactBufferFull(model_->nconmax);
  }
  const CheckResult r = evaluate(d.get(), allowance);
  release(std::move(d));
  return r;
}

CheckResult CollisionChecker::evaluate(mjData* d, const ContactAllowance* allowance) const {
  CheckResult r;
  // With a clearance the margin reports contacts up to `clearance` apart; anything closer than
  // clearance - tolerance offends. Without one, any overlap deeper than tolerance offends.
  const double limit = options_.clearance - options_.tolerance;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.dist >= limit) continue;
    const int b1 = model_->geom_bodyid[c.geom1], b2 = model_->geom_bodyid[c.geom2];
    if (allowance && allowance->allowed(b1, b2)) continue;
    ++r.offending;
    const double depth = options_.clearance - c.dist;
    if (r.valid || depth > r.depth) {
      r.depth = depth;
      r.geom1 = c.geom1;
      r.geom2 = c.geom2;
    }
    r.valid = false;
  }
  return r;
}

std::string CollisionChecker::describe(const CheckResult& r) const {
  if (r.valid) return "collision-free";
  auto name = [&](mjtObj t, int id) -> std::string {
    const char* n = mj_id2name(model_, t, id);
    return n ? std::string(n) : std::string("#") + std::to_string(id);
  };
  char depth[64];
  std::snprintf(depth, sizeof depth, "%.2f mm", r.depth * 1e3);
  return name(mjOBJ_BODY, model_->geom_bodyid[r.geom1]) + " (" + name(mjOBJ_GEOM, r.geom1) + ") vs " +
         name(mjOBJ_BODY, model_->geom_bodyid[r.geom2]) + " (" + name(mjOBJ_GEOM, r.geom2) + "): " +
         depth + (options_.clearance > 0 ? " inside the clearance" : " deep") +
         (r.offending > 1 ? " (+" + std::to_string(r.offending - 1) + " more)" : "");
}

}  // namespace tangle::sim
