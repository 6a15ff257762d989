#include "sim/collision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/broadphase.hpp"
#include "sim/error.hpp"
#include "sim/partial_kinematics.hpp"

namespace tangle::sim {

namespace {

// The allowance of the check running on this thread. Its pairs would be discarded after the
// narrow phase anyway, so they are skipped before it: a moving arm's check then computes only the
// contacts that arm can make, not those of the held ring with the card beside it.
thread_local const ContactAllowance* checkAllowance = nullptr;

struct AllowanceScope {
  explicit AllowanceScope(const ContactAllowance* a) : previous(checkAllowance) { checkAllowance = a; }
  ~AllowanceScope() { checkAllowance = previous; }
  const ContactAllowance* previous;
};

// A contact filter replaces MuJoCo's whole geom-pair filter, so its rules must all hold: same
// rigid body (incl. static-static), parent-child unless disabled, contype/conaffinity here, and
// <exclude>, tested last because its linear scan was a quarter of all planning time.
int obbPrefilter(const mjModel* m, mjData* d, int g1, int g2) {
  if (checkAllowance && checkAllowance->allowed(m->geom_bodyid[g1], m->geom_bodyid[g2])) return 1;
  if (contactFilterRejects(m, g1, g2)) return 1;
  const double margin = pairMargin(m, g1, g2);
  const mjtNum* c1 = d->geom_xpos + 3 * g1;
  const mjtNum* c2 = d->geom_xpos + 3 * g2;
  // Bounding spheres first (planes have rbound 0 and skip it): the cheapest rejection.
  if (m->geom_rbound[g1] > 0 && m->geom_rbound[g2] > 0) {
    const double r = m->geom_rbound[g1] + m->geom_rbound[g2] + margin;
    const double dx = c2[0] - c1[0], dy = c2[1] - c1[1], dz = c2[2] - c1[2];
    if (dx * dx + dy * dy + dz * dz > r * r) return 1;
  }
  double e1[3], e2[3];
  if (geomLocalExtents(m, g1, e1) && geomLocalExtents(m, g2, e2)) {
    for (double& x : e1) x += margin;
    const double t[3] = {c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2]};
    const mjtNum* R1 = d->geom_xmat + 9 * g1;
    const mjtNum* R2 = d->geom_xmat + 9 * g2;
    if (separatedOnAxesOf(R1, e1, R2, e2, t) || separatedOnAxesOf(R2, e2, R1, e1, t)) return 1;
  }
  return m->nexclude && bodiesExcluded(m, m->geom_bodyid[g1], m->geom_bodyid[g2]) ? 1 : 0;
}

void requireFullQpos(const mjModel* m, std::span<const double> qpos, const char* what) {
  if (static_cast<int>(qpos.size()) != m->nq)
    throw std::invalid_argument(std::string("CollisionChecker::") + what + ": qpos has " + std::to_string(qpos.size()) +
                                " values, the model has nq = " + std::to_string(m->nq));
}

// Box growth beyond the margin: covers the round-off of the box corners (a few ulp of 1 m).
constexpr double kBoxRoundingGuard = 1e-9;

// Models the driver covers: dynamic pairs only, contacts on, no height fields (mj_collision's
// broad phase treats them like planes, and their bounding radius is not a bound of the field).
bool driverCovers(const mjModel* m) {
  if (m->npair > 0 || m->opt.collision == mjCOL_PAIR) return false;
  if (m->opt.disableflags & (mjDSBL_CONSTRAINT | mjDSBL_CONTACT)) return false;
  if (m->nconmax <= 0 || m->nbody < 2) return false;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_type[g] == mjGEOM_HFIELD) return false;
  return true;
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

// Offending contacts, in the order they are offered, as CheckResult reports them.
struct CollisionChecker::Tally {
  explicit Tally(const CheckerOptions& o) : clearance(o.clearance), limit(o.clearance - o.tolerance) {}
  // With a clearance the margin reports contacts up to `clearance` apart; anything closer than
  // clearance - tolerance offends. Without one, any overlap deeper than tolerance offends.
  bool add(double dist, int g1, int g2) {
    if (!offends(dist)) return false;
    ++r.offending;
    const double depth = clearance - dist;
    if (r.valid || depth > r.depth) {
      r.depth = depth;
      r.geom1 = g1;
      r.geom2 = g2;
    }
    r.valid = false;
    return true;
  }
  // NaN distances offend (as in the check before the driver: only dist >= limit passes).
  bool offends(double dist) const { return !(dist >= limit); }
  double clearance, limit;
  CheckResult r;
};

struct CollisionChecker::Scratch {
  struct Contact {
    double dist;
    int geom1, geom2;
  };
  struct BodyPairContacts {
    std::vector<Contact> contacts;
    bool dirty = false;   // a body moved since they were computed (or they were cut short)
    bool listed = false;  // in withContacts
  };
  DataPtr data;
  PartialKinematics::State kinematics;
  std::vector<Aabb> geomBox, bodyBox;   // world boxes, grown by the margins
  std::vector<BodyPairContacts> pairs;  // per CandidatePairs::bodyPairs entry
  std::vector<int> dirty;               // the dirty pairs
  std::vector<int> withContacts;        // pairs with contacts, sorted (MuJoCo's order)
  std::vector<mjContact> narrow;        // one narrow-phase call's output

  // Keeps withContacts in step with pairs[i].contacts.
  void relist(int i) {
    BodyPairContacts& p = pairs[i];
    if (p.listed == !p.contacts.empty()) return;
    p.listed = !p.contacts.empty();
    const auto at = std::lower_bound(withContacts.begin(), withContacts.end(), i);
    if (p.listed)
      withContacts.insert(at, i);
    else
      withContacts.erase(at);
  }
};

void CollisionChecker::ScratchDeleter::operator()(Scratch* s) const { delete s; }

CollisionChecker::CollisionChecker(const mjModel* m, CheckerOptions options)
    : model_(m), options_(options) {
  installMujocoHandlers();
  // Always a private copy: its geom margins carry the clearance, and its mjData need no
  // dynamics stack and no constraint rows. The scene's automatic nstack is 44 MB, which
  // mj_makeData zeroes for every pooled mjData (~25 ms each, a tenth of a CenterHook solve);
  // kinematics and collision need a few kB of it.
  ownedCopy_.reset(mj_copyModel(nullptr, m));
  for (int g = 0; g < ownedCopy_->ngeom; ++g) ownedCopy_->geom_margin[g] += options_.clearance;
  ownedCopy_->nstack = std::min(ownedCopy_->nstack, kCheckerStack);
  ownedCopy_->njmax = std::min(ownedCopy_->njmax, kCheckerConstraintRows);
  model_ = ownedCopy_.get();
  if (!driverCovers(model_)) return;

  const mjModel* c = model_;
  pairs_ = std::make_unique<const CandidatePairs>(c);
  kinematics_ = std::make_unique<const PartialKinematics>(c);
  geomBounded_.assign(static_cast<size_t>(c->ngeom), 0);
  geomExtents_.assign(static_cast<size_t>(c->ngeom), {0, 0, 0});
  geomGrow_.assign(static_cast<size_t>(c->ngeom), 0);
  bodyBounded_.assign(static_cast<size_t>(c->nbody), 0);
  for (int g = 0; g < c->ngeom; ++g) {
    geomBounded_[g] = geomLocalExtents(c, g, geomExtents_[g].data());
    const double margin = (c->opt.enableflags & mjENBL_OVERRIDE) ? c->opt.o_margin : c->geom_margin[g];
    geomGrow_[g] = std::max(0.0, margin) + kBoxRoundingGuard;
  }
  bodyPairsOf_.resize(static_cast<size_t>(c->nbody));
  for (size_t i = 0; i < pairs_->bodyPairs.size(); ++i) {
    const BodyPair& bp = pairs_->bodyPairs[i];
    bodyPairsOf_[bp.b1].emplace_back(static_cast<int>(i), bp.b2);
    bodyPairsOf_[bp.b2].emplace_back(static_cast<int>(i), bp.b1);
  }
  for (int b = 0; b < c->nbody; ++b) {
    const std::vector<int>& geoms = kinematics_->collidableGeoms(b);
    bodyBounded_[b] = !geoms.empty() && std::all_of(geoms.begin(), geoms.end(), [&](int g) { return geomBounded_[g] != 0; });
  }
}

CollisionChecker::~CollisionChecker() = default;

CollisionChecker::ScratchPtr CollisionChecker::acquire() const {
  {
    std::lock_guard<std::mutex> lock(poolMutex_);
    if (!pool_.empty()) {
      ScratchPtr s = std::move(pool_.back());
      pool_.pop_back();
      return s;
    }
  }
  ScratchPtr s(new Scratch);
  s->data = makeData(model_);
  if (pairs_) {
    s->geomBox.resize(static_cast<size_t>(model_->ngeom));
    s->bodyBox.resize(static_cast<size_t>(model_->nbody));
    s->pairs.resize(pairs_->bodyPairs.size());  // clean and empty: the first update dirties all
    s->narrow.resize(mjMAXCONPAIR);
  }
  return s;
}

void CollisionChecker::release(ScratchPtr s) const {
  std::lock_guard<std::mutex> lock(poolMutex_);
  pool_.push_back(std::move(s));
}

template <class SetState>
CheckResult CollisionChecker::run(const SetState& setState, const ContactAllowance* allowance, bool firstOnly) const {
  ScratchPtr s = acquire();
  try {
    setState(s->data.get());
    const CheckResult r = pairs_ ? runDriver(*s, allowance, firstOnly) : runMujoco(*s, allowance);
    release(std::move(s));
    return r;
  } catch (const ContactBufferFull&) {
    release(std::move(s));  // the driver finished its state: the scratch stays consistent
    throw;
  } catch (...) {
    s->kinematics.reset();  // whatever was half done, the next check recomputes everything
    release(std::move(s));
    throw;
  }
}

CheckResult CollisionChecker::check(std::span<const double> qpos, const ContactAllowance* allowance) const {
  requireFullQpos(model_, qpos, "check");
  return run([&](mjData* d) { mju_copy(d->qpos, qpos.data(), model_->nq); }, allowance, false);
}

bool CollisionChecker::isValid(std::span<const double> qpos, const ContactAllowance* allowance) const {
  requireFullQpos(model_, qpos, "isValid");
  return run([&](mjData* d) { mju_copy(d->qpos, qpos.data(), model_->nq); }, allowance, true).valid;
}

CheckResult CollisionChecker::check(const std::function<void(mjData*)>& setState,
                                    const ContactAllowance* allowance) const {
  return run(setState, allowance, false);
}

bool CollisionChecker::isValid(const std::function<void(mjData*)>& setState, const ContactAllowance* allowance) const {
  return run(setState, allowance, true).valid;
}

CheckResult CollisionChecker::checkWithMujoco(std::span<const double> qpos, const ContactAllowance* allowance) const {
  requireFullQpos(model_, qpos, "checkWithMujoco");
  return checkWithMujoco([&](mjData* d) { mju_copy(d->qpos, qpos.data(), model_->nq); }, allowance);
}

CheckResult CollisionChecker::checkWithMujoco(const std::function<void(mjData*)>& setState,
                                              const ContactAllowance* allowance) const {
  ScratchPtr s = acquire();
  try {
    setState(s->data.get());
    const CheckResult r = runMujoco(*s, allowance);
    release(std::move(s));
    return r;
  } catch (...) {
    s->kinematics.reset();
    release(std::move(s));
    throw;
  }
}

CheckResult CollisionChecker::runMujoco(Scratch& s, const ContactAllowance* allowance) const {
  mjData* d = s.data.get();
  s.kinematics.reset();  // mj_kinematics rewrites every pose the driver's state describes
  d->warning[mjWARN_CONTACTFULL].number = 0;
  mj_kinematics(model_, d);
  {
    AllowanceScope scope(allowance);
    mj_collision(model_, d);
  }
  // Dropped contacts would make a colliding state look free: never answer in that case.
  if (d->warning[mjWARN_CONTACTFULL].number > 0) throw ContactBufferFull(model_->nconmax);
  Tally tally(options_);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (allowance && allowance->allowed(model_->geom_bodyid[c.geom1], model_->geom_bodyid[c.geom2])) continue;
    tally.add(c.dist, c.geom1, c.geom2);
  }
  return tally.r;
}

void CollisionChecker::refreshBounds(Scratch& s) const {
  const mjData* d = s.data.get();
  for (int b : s.kinematics.moved) {
    Aabb body{{mjMAXVAL, mjMAXVAL, mjMAXVAL}, {-mjMAXVAL, -mjMAXVAL, -mjMAXVAL}};
    for (int g : kinematics_->collidableGeoms(b)) {
      if (!geomBounded_[g]) continue;
      const mjtNum* c = d->geom_xpos + 3 * g;
      const mjtNum* R = d->geom_xmat + 9 * g;
      const std::array<double, 3>& e = geomExtents_[g];
      Aabb& box = s.geomBox[g];
      for (int i = 0; i < 3; ++i) {
        const double r = std::abs(R[3 * i]) * e[0] + std::abs(R[3 * i + 1]) * e[1] + std::abs(R[3 * i + 2]) * e[2] +
                         geomGrow_[g];
        box.lo[i] = c[i] - r;
        box.hi[i] = c[i] + r;
        body.lo[i] = std::min(body.lo[i], box.lo[i]);
        body.hi[i] = std::max(body.hi[i], box.hi[i]);
      }
    }
    s.bodyBox[b] = body;
  }
}

namespace {

// MuJoCo's own geom-center-to-plane distance test of mj_collideGeoms (g1 the plane).
double planeDistance(const mjData* d, int plane, int g) {
  const mjtNum* R = d->geom_xmat + 9 * plane;
  const mjtNum normal[3] = {R[2], R[5], R[8]};
  mjtNum dif[3];
  mju_sub3(dif, d->geom_xpos + 3 * g, d->geom_xpos + 3 * plane);
  return mju_dot3(dif, normal);
}

}  // namespace

// Every contact of one body pair into s.pairs[i].contacts (whose boxes overlap). A geom pair
// reaches MuJoCo's narrow phase unless one of these proves it free: geom boxes apart, bounding
// spheres apart (the
// prefilter's test and mj_collideGeoms' own), a plane's side, the oriented boxes apart.
// With `stopAt`, returns false as soon as a contact offends it (the pair's list is then partial).
bool CollisionChecker::collideGeoms(Scratch& s, int i, const Tally* stopAt) const {
  const BodyPair& bp = pairs_->bodyPairs[i];
  std::vector<Scratch::Contact>& out = s.pairs[i].contacts;
  out.clear();
  const mjModel* m = model_;
  mjData* d = s.data.get();
  for (int k = bp.begin; k < bp.end; ++k) {
    const GeomPair& p = pairs_->geomPairs[k];
    const int g1 = p.g1, g2 = p.g2;
    const bool boxes = geomBounded_[g1] && geomBounded_[g2];
    if (boxes && apart(s.geomBox[g1], s.geomBox[g2])) continue;
    const mjtNum* c1 = d->geom_xpos + 3 * g1;
    const mjtNum* c2 = d->geom_xpos + 3 * g2;
    const double rb1 = m->geom_rbound[g1], rb2 = m->geom_rbound[g2];
    if (rb1 > 0 && rb2 > 0) {
      const double r = rb1 + rb2 + p.margin;
      const double dx = c2[0] - c1[0], dy = c2[1] - c1[1], dz = c2[2] - c1[2];
      if (dx * dx + dy * dy + dz * dz > r * r) continue;
      if (mju_dist3(c1, c2) > rb1 + rb2 + p.margin) continue;
    }
    if (m->geom_type[g1] == mjGEOM_PLANE && rb2 > 0 && planeDistance(d, g1, g2) > p.margin + rb2) continue;
    if (m->geom_type[g2] == mjGEOM_PLANE && rb1 > 0 && planeDistance(d, g2, g1) > p.margin + rb1) continue;
    if (boxes) {
      const std::array<double, 3>& e2 = geomExtents_[g2];
      const double e1[3] = {geomExtents_[g1][0] + p.margin, geomExtents_[g1][1] + p.margin,
                            geomExtents_[g1][2] + p.margin};
      const double t[3] = {c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2]};
      const mjtNum* R1 = d->geom_xmat + 9 * g1;
      const mjtNum* R2 = d->geom_xmat + 9 * g2;
      if (separatedOnAxesOf(R1, e1, R2, e2.data(), t) || separatedOnAxesOf(R2, e2.data(), R1, e1, t)) continue;
    }
    mjContact* con = s.narrow.data();
    const int n = p.collide(m, d, con, g1, g2, p.margin);
    if (n > mjMAXCONPAIR) throw MujocoError("MuJoCo error: too many contacts returned by collision function");
    const bool boxBox = m->geom_type[g1] == mjGEOM_BOX && m->geom_type[g2] == mjGEOM_BOX;
    bool stop = false;
    for (int a = 0; a < n; ++a) {
      // mj_collideGeoms drops a box-box contact when a later one has the same position
      bool repeated = false;
      for (int b = a + 1; boxBox && b < n && !repeated; ++b)
        repeated = con[a].pos[0] == con[b].pos[0] && con[a].pos[1] == con[b].pos[1] && con[a].pos[2] == con[b].pos[2];
      if (repeated) continue;
      out.push_back({con[a].dist, g1, g2});
      stop = stop || (stopAt && stopAt->offends(con[a].dist));
    }
    if (stop) return false;
  }
  return true;
}

// Only the body pairs a moved body is part of are collided again; the others keep their
// contacts. Offending contacts are then tallied in MuJoCo's order (same deepest pair on ties).
CheckResult CollisionChecker::runDriver(Scratch& s, const ContactAllowance* allowance, bool firstOnly) const {
  kinematics_->update(model_, s.data.get(), s.kinematics);
  refreshBounds(s);
  // A pair of a moved body: settled at once if the two bodies' boxes are apart (no contacts,
  // whatever the allowance), else dirty until collided.
  for (int b : s.kinematics.moved)
    for (const auto& [i, other] : bodyPairsOf_[b]) {
      Scratch::BodyPairContacts& p = s.pairs[i];
      if (p.dirty) continue;
      if (bodyBounded_[b] && bodyBounded_[other] && apart(s.bodyBox[b], s.bodyBox[other])) {
        if (p.listed) {
          p.contacts.clear();
          s.relist(i);
        }
        continue;
      }
      p.dirty = true;
      s.dirty.push_back(i);
    }
  auto allowed = [&](int i) {
    return allowance && allowance->allowed(pairs_->bodyPairs[i].b1, pairs_->bodyPairs[i].b2);
  };
  Tally tally(options_);
  if (firstOnly)  // a contact still known may settle it at once
    for (int i : s.withContacts) {
      if (s.pairs[i].dirty || allowed(i)) continue;
      for (const Scratch::Contact& c : s.pairs[i].contacts)
        if (tally.add(c.dist, c.geom1, c.geom2)) return tally.r;
    }
  size_t keep = 0;
  for (size_t k = 0; k < s.dirty.size(); ++k) {
    const int i = s.dirty[k];
    const BodyPair& bp = pairs_->bodyPairs[i];
    if (allowance && allowance->allowed(bp.b1, bp.b2)) {  // not needed now: stays dirty
      s.dirty[keep++] = i;
      continue;
    }
    Scratch::BodyPairContacts& cached = s.pairs[i];
    if (bodyBounded_[bp.b1] && bodyBounded_[bp.b2] && apart(s.bodyBox[bp.b1], s.bodyBox[bp.b2])) {
      cached.contacts.clear();  // the two bodies' boxes are apart
      s.relist(i);
      cached.dirty = false;
      continue;
    }
    const bool complete = collideGeoms(s, i, firstOnly ? &tally : nullptr);
    s.relist(i);
    if (complete) {
      cached.dirty = false;
      continue;
    }
    // stopped at an offending contact: this pair and the ones not reached stay dirty
    for (; k < s.dirty.size(); ++k) s.dirty[keep++] = s.dirty[k];
    s.dirty.resize(keep);
    for (const Scratch::Contact& c : s.pairs[i].contacts) tally.add(c.dist, c.geom1, c.geom2);
    return tally.r;
  }
  s.dirty.resize(keep);
  long total = 0;
  for (int i : s.withContacts) {
    if (allowed(i)) continue;
    for (const Scratch::Contact& c : s.pairs[i].contacts) {
      ++total;
      if (!firstOnly) tally.add(c.dist, c.geom1, c.geom2);
    }
  }
  // MuJoCo would have dropped contacts past nconmax (check() has always refused to answer then).
  if (total > model_->nconmax) throw ContactBufferFull(model_->nconmax);
  return tally.r;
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
