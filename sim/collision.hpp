#pragma once
// Collision checking on MuJoCo's own narrow phase, safe to call from many threads at once:
// one shared const mjModel, one mjData per concurrent caller (leased from a pool).
#include <mujoco/mujoco.h>

#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "sim/world.hpp"

namespace tangle::sim {

// MuJoCo 2.2 has no mid-phase: every geom pair of two nearby bodies goes to the narrow phase
// (e.g. 20 ring capsules x 5 card boxes). This installs an mjcb_contactfilter that keeps
// MuJoCo's contype/conaffinity rule and adds an exact-conservative test: two geoms whose
// oriented bounding boxes (grown by the contact margin) are separated along one of their six
// face axes cannot touch, so the pair is skipped. It never drops a real contact
// (tests/test_collision_filter.cpp compares against the unfiltered engine). Process-wide.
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

class CollisionChecker {
 public:
  explicit CollisionChecker(const mjModel* m, CheckerOptions options = {});
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // The checker's own copy of the model: geom margins grown by the clearance and a stack of
  // kCheckerStack, enough for mj_kinematics / mj_collision / mj_jacSite, not for mj_step.
  const mjModel* model() const { return model_; }
  static constexpr int kCheckerStack = 1 << 17;  // mjtNum values (1 MB)

  // Full qpos (m->nq values).
  CheckResult check(std::span<const double> qpos, const ContactAllowance* allowance = nullptr) const;
  bool isValid(std::span<const double> qpos, const ContactAllowance* allowance = nullptr) const {
    return check(qpos, allowance).valid;
  }
  // For callers that set the state themselves (qpos and, for static bodies, nothing else).
  CheckResult check(const std::function<void(mjData*)>& setState,
                    const ContactAllowance* allowance = nullptr) const;

  // "ring (ring_seg03) vs card (card_top): 2.31 mm deep" — for error messages.
  std::string describe(const CheckResult& r) const;

 private:
  CheckResult evaluate(mjData* d, const ContactAllowance* allowance) const;
  DataPtr acquire() const;
  void release(DataPtr d) const;

  ModelPtr ownedCopy_;  // margins + clearance, small stack (model_ points here)
  const mjModel* model_;
  CheckerOptions options_;
  mutable std::mutex poolMutex_;
  mutable std::vector<DataPtr> pool_;
};

}  // namespace tangle::sim
