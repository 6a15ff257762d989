#pragma once
// Replanning during playback (docs/robustness.md): when the run leaves its plan, the servos hold
// still while the ring settles, a replanner is asked for a plan from the state of then, and that
// plan is spliced in; if it has none, the old plan carries on, delayed by the stop.
#include <mujoco/mujoco.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "exec/scene.hpp"
#include "plan/holding.hpp"
#include "plan/plan.hpp"
#include "sim/pose.hpp"

namespace tangle::exec {

// What a replanner gets when the executor abandons the plan.
struct ExecState {
  double t = 0;                    // plan time (s)
  std::string reason;
  std::vector<double> qpos;        // full qpos (m->nq)
  plan::Hold hold;                 // holder, grasp ids, and the arm that grasped last
  sim::Pose ring, card;            // world, now
  sim::Pose goalRing;              // the plan's goal, moved with the card
};
// Returns a plan that starts at the state (its samples from t = 0), or nullopt with `failure` set.
using Replanner = std::function<std::optional<plan::Plan>(const ExecState& state, std::string& failure)>;

struct ReplanRecord {
  double t = 0;            // plan time of the replan
  std::string reason;
  double seconds = 0;      // wall time of the replanner
  bool success = false;
  std::string failure;
};

struct ReplanOptions {
  int maxReplans = 3;
  // Between noticing and replanning the servos hold still and the ring settles: at least
  // settle s, then until the ring moves slower than settledSpeed / settledSpin, at most settleMax s.
  double settle = 0.05, settleMax = 0.5;
  double settledSpeed = 0.005;     // m/s
  double settledSpin = 0.05;       // rad/s
};

class Replanning {
 public:
  Replanning(Replanner replanner, ReplanOptions o) : replanner_(std::move(replanner)), o_(o) {}

  // Stop following the plan at t (if a replanner exists, none is pending, and replans are left):
  // the servos hold the reference of t while the ring settles.
  void request(double t, std::string reason);
  bool pending() const { return pending_; }
  // Where in the plan the reference is: t, or the time it stopped at while a replan is pending.
  double referenceTime(double t) const { return pending_ ? holdT_ : t; }
  // The pending replan is due: settled long enough (or waited the longest).
  bool due(double t, const mjData* d, const ExecScene& scene) const;

  // Asks the replanner from the state now and splices its plan into `p` after sample `seg` and
  // before event `nextEvent`; or, without a plan, delays the rest of `p` by the stop.
  void replan(double t, const mjModel* m, mjData* d, const ExecScene& scene, const plan::Hold& hold, plan::Plan& p,
              size_t seg, size_t nextEvent);
  const std::vector<ReplanRecord>& records() const { return records_; }

 private:
  static void splice(plan::Plan& p, const plan::Plan& fresh, double t, size_t seg, size_t nextEvent);

  Replanner replanner_;
  ReplanOptions o_;
  bool pending_ = false;
  double replanAt_ = 0, replanLatest_ = 0;
  double holdT_ = 0;  // plan time at which the reference stopped
  std::string reason_;
  std::vector<ReplanRecord> records_;
};

}  // namespace tangle::exec
