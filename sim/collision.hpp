#pragma once
// Collision checking on MuJoCo's own narrow phase, safe to call from many threads at once:
// one shared const mjModel, one mjData per concurrent caller (leased from a pool).
#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "sim/world.hpp"

namespace tangle::sim {

// MuJoCo 2.2 has no mid-phase: every geom pair of two nearby bodies goes to the narrow phase
// (e.g. 20 ring capsules x 5 card boxes). This installs an mjcb_contactfilter that keeps
// MuJoCo's contype/conaffinity rule and adds an exact-conservative test: two geoms whose
// oriented bounding boxes (grown by the contact margin) are separated along one of their six
// face axes cannot touch, so the pair is skipped. It never drops a real contact
// (tests/test_collision_filter.cpp compares against the unfiltered engine). Process-wide; it
// serves every mj_collision call (physics, CollisionChecker::checkWithMujoco). The checker's
// own driver applies the same test itself.
void setContactPrefilter(bool enabled);
bool contactPrefilterEnabled();

// Symmetric set of body pairs whose contacts are allowed (e.g. the holding gripper and the ring).
class ContactAllowance {
 public:
  explicit ContactAllowance(const mjModel* m);
  void allow(std::span<const int> bodiesA, std::span<const int> bodiesB);
  bool allowed(int body1, int body2) const { return allowed_[body1 * nbody_ + body2]; }

 private:
  int nbody_;
  std::vector<char> allowed_;
};

// Every body in the subtree rooted at `root` (inclusive), e.g. a palm and its fingers.
std::vector<int> subtreeBodies(const mjModel* m, int root);

struct CheckResult {
  bool valid = true;
  int offending = 0;     // number of offending contacts
  double depth = 0.0;    // deepest offending penetration (m, positive = overlap)
  int geom1 = -1, geom2 = -1;  // the pair of that deepest contact
};

struct CheckerOptions {
  // Contacts shallower than this are tolerated (m). 0 = any overlap is a collision.
  double tolerance = 0.0;
  // Extra required distance between geoms (m). Applied to a private copy of the model as
  // geom margin, so the dynamics model is never inflated.
  double clearance = 0.0;
};

struct CandidatePairs;
class PartialKinematics;

// How a check runs (docs/collision.md). The checker's own driver: kinematics only for the
// bodies that moved since the same mjData's last check (bit-identical to mj_kinematics), a
// broad phase over the geom pairs MuJoCo's filter can ever pass (body boxes, geom boxes,
// bounding spheres, the oriented-box test above), MuJoCo's own narrow-phase function on every
// pair that survives, and the contacts of a body pair reused while neither body moved. Models
// it does not cover (<pair> elements, collision="predefined", height fields, contacts disabled)
// run MuJoCo's mj_kinematics + mj_collision instead, as checkWithMujoco does.
class CollisionChecker {
 public:
  explicit CollisionChecker(const mjModel* m, CheckerOptions options = {});
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // The checker's own copy of the model: geom margins grown by the clearance, a stack of
  // kCheckerStack and room for kCheckerConstraintRows constraint rows (njmax): enough for
  // mj_kinematics / mj_collision / mj_jacSite, not for mj_forward or mj_step.
  const mjModel* model() const { return model_; }
  static constexpr int kCheckerStack = 1 << 17;  // mjtNum values (1 MB)
  // The scene's njmax of 1000 makes every mjData 13 MB (efc_AR alone is njmax^2 values), all of
  // it zeroed by mj_makeData; checks use no constraint rows.
  static constexpr int kCheckerConstraintRows = 1;

  // Full qpos (m->nq values).
  CheckResult check(std::span<const double> qpos, const ContactAllowance* allowance = nullptr) const;
  // The same answer as check(...).valid, faster on colliding states: stops at the first
  // offending contact (so it cannot report a contact-buffer overflow behind it).
  bool isValid(std::span<const double> qpos, const ContactAllowance* allowance = nullptr) const;
  // For callers that set the state themselves (qpos and mocap poses; the pooled mjData keeps
  // whatever the previous check left in fields setState does not write).
  CheckResult check(const std::function<void(mjData*)>& setState,
                    const ContactAllowance* allowance = nullptr) const;
  bool isValid(const std::function<void(mjData*)>& setState, const ContactAllowance* allowance = nullptr) const;

  // The reference: MuJoCo's mj_kinematics + mj_collision on the same model copy (with whatever
  // mjcb_contactfilter is installed), evaluated the same way. For tests and benchmarks.
  CheckResult checkWithMujoco(std::span<const double> qpos, const ContactAllowance* allowance = nullptr) const;
  CheckResult checkWithMujoco(const std::function<void(mjData*)>& setState,
                              const ContactAllowance* allowance = nullptr) const;
  // False when this model runs MuJoCo's pipeline for every check (see the class comment).
  bool usesOwnDriver() const { return pairs_ != nullptr; }

  // "ring (ring_seg03) vs card (card_top): 2.31 mm deep" — for error messages.
  std::string describe(const CheckResult& r) const;

 private:
  struct Scratch;  // one mjData and what the driver keeps about its last state
  struct Tally;    // the offending contacts of one check
  struct ScratchDeleter {
    void operator()(Scratch* s) const;
  };
  using ScratchPtr = std::unique_ptr<Scratch, ScratchDeleter>;
  template <class SetState>
  CheckResult run(const SetState& setState, const ContactAllowance* allowance, bool firstOnly) const;
  CheckResult runDriver(Scratch& s, const ContactAllowance* allowance, bool firstOnly) const;
  CheckResult runMujoco(Scratch& s, const ContactAllowance* allowance) const;
  bool collideGeoms(Scratch& s, int bodyPair, const Tally* stopAt) const;
  void refreshBounds(Scratch& s) const;
  ScratchPtr acquire() const;
  void release(ScratchPtr s) const;

  ModelPtr ownedCopy_;  // margins + clearance, small stack (model_ points here)
  const mjModel* model_;
  CheckerOptions options_;
  std::unique_ptr<const CandidatePairs> pairs_;  // null: MuJoCo's pipeline for every check
  std::unique_ptr<const PartialKinematics> kinematics_;
  std::vector<char> geomBounded_, bodyBounded_;  // finite boxes (no plane / unbounded geom)
  std::vector<std::array<double, 3>> geomExtents_;  // geomLocalExtents
  std::vector<double> geomGrow_;                     // box growth: the geom's margin (>= 0) + guard
  std::vector<std::vector<std::pair<int, int>>> bodyPairsOf_;  // per body: (its body pair, the other body)
  mutable std::mutex poolMutex_;
  mutable std::vector<ScratchPtr> pool_;
};

}  // namespace tangle::sim
