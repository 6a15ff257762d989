#pragma once
// Who holds the ring, and how a grasp or a release changes that: written once, here, for the
// plan's validator, the executor and the planner.
#include <array>

#include "plan/vocabulary.hpp"

namespace tangle::plan {

constexpr int index(Arm a) { return a == Arm::Right ? 0 : 1; }  // right 0, left 1 (arrays per arm)
constexpr Arm other(Arm a) { return a == Arm::Right ? Arm::Left : Arm::Right; }
constexpr Holder holderOf(Arm a) { return a == Arm::Right ? Holder::Right : Holder::Left; }
constexpr bool holds(Holder h, Arm a) { return h == Holder::Both || h == holderOf(a); }
// `h` with arm `a` holding (true) or not (false); the other arm as it was.
constexpr Holder withArm(Holder h, Arm a, bool holding) {
  const bool right = a == Arm::Right ? holding : holds(h, Arm::Right);
  const bool left = a == Arm::Left ? holding : holds(h, Arm::Left);
  return right && left ? Holder::Both : right ? Holder::Right : left ? Holder::Left : Holder::None;
}

// The holding state along a plan: the holder, the grasp each gripper holds, and the arm that
// grasped last (the one that keeps the ring when a hand-off is interrupted).
struct Hold {
  Holder holder = Holder::None;
  Arm primary = Arm::Right;
  std::array<int, 2> grasp{-1, -1};  // grasp id per arm (index(Arm)); -1: that gripper holds nothing

  bool holds(Arm a) const { return plan::holds(holder, a); }
  int graspOf(Arm a) const { return grasp[static_cast<std::size_t>(index(a))]; }
  // A grasp by `a` of grasp `id`, or a release by `a` (id ignored). The caller checks that the
  // event makes sense (the validator: no grasp by a holding arm, no release by a free one).
  void apply(EventType type, Arm a, int id) {
    const bool grasping = type == EventType::Grasp;
    holder = withArm(holder, a, grasping);
    grasp[static_cast<std::size_t>(index(a))] = grasping ? id : -1;
    if (grasping) primary = a;
  }
};

}  // namespace tangle::plan
