#pragma once
// The named parts of the ring-and-card puzzle in a compiled model, resolved once.
#include <mujoco/mujoco.h>

#include <span>
#include <array>
#include <string>

#include "sim/pose.hpp"
#include "sim/topology.hpp"

namespace tangle::sim {

struct Puzzle {
  int cardBody = -1, standBody = -1, ringBody = -1;
  int ringJoint = -1, ringQposAdr = -1;
  int holeSite[2] = {-1, -1};  // hole_a, hole_b
  RingGeometry ring;

  // Throws InputError(where, "<kind> '<name>'", "not found in the model") for a missing part.
  static Puzzle find(const mjModel* m, const std::string& where);

  // Card pose in the world as the model places it (static body: from body_pos/quat chain).
  Pose cardPose(const mjModel* m) const;
  // Ring pose from / into a qpos vector (world frame).
  Pose ringPose(std::span<const double> qpos) const;
  void setRingPose(std::span<double> qpos, const Pose& world) const;

  // Hash of the card, stand and ring geometry in the card/ring frames (card placement excluded):
  // a roadmap grown on one geometry is only trusted on the same one.
  std::string geometryFingerprint(const mjModel* m) const;
  // True if the model has collision geoms outside the card, stand and ring (extra obstacles).
  bool hasOtherGeoms(const mjModel* m) const;

  // Linking numbers of the ring (world pose) with hole_a and hole_b, card placed as in `m`.
  std::array<int, 2> linking(const mjModel* m, const Pose& ringWorld) const;
};

}  // namespace tangle::sim
