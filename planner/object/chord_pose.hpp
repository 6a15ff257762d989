#pragma once
// Chord poses: the ring standing perpendicular to the card with its centre in the card plane. It
// then crosses the plane at two points a diameter apart, P1 = centre + R d and P2 = centre - R d
// (d = (cos theta, sin theta) in the card plane), and everything about the ring and the card
// reduces to those two points: a crossing whose tube is there must be clear of the material by
// the tube's radius (CardLayout::crossingRadius), while a crossing where the gap sits may be
// anywhere — the card's thickness is then inside the gap, centred, which is exactly the narrow
// passage of every unhooking. So the 6-D narrow passages become 2-D regions (a crossing in a
// void), and straight motions between chord poses of one spin and sign stay chord poses (centre
// linear, theta linear: the 3-D slerp turns about the card normal). docs/ring-planner.md.
#include <Eigen/Core>

#include <optional>

#include "planner/object/card_layout.hpp"
#include "sim/pose.hpp"

namespace tangle::planner {

struct ChordPose {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // card plane (m)
  double theta = 0;  // direction d from the centre to P1 (rad)
  // Where the gap is, as an angle along the ring from d toward the card normal: 0 = at P1,
  // pi = at P2, pi/2 = on the +z side of the card.
  double spin = 0;
  // Ring axis = sign * (d x n), n the card normal: the ring's linking number is +sign with the
  // hole P1 is in and -sign with the hole P2 is in (sim/topology.hpp's convention).
  int sign = 1;

  Eigen::Vector2d direction() const;
  Eigen::Vector2d p1(double radius) const { return centre + radius * direction(); }
  Eigen::Vector2d p2(double radius) const { return centre - radius * direction(); }
};

// The ring pose (card frame) of a chord pose; `normalOffset` moves it along the card normal.
sim::Pose liftChord(const ChordPose& c, const RingShape& ring, double normalOffset = 0);

// The chord pose nearest a ring pose: from the two points where its centre circle crosses the
// card plane (P1 the first of them along the ring after its gap), spread to a diameter apart
// about their midpoint; the spin keeps the gap's place along the ring relative to P1, the sign
// the axis' side. Nothing when the circle does not cross the plane twice.
std::optional<ChordPose> projectToChord(const sim::Pose& ringInCard, const RingShape& ring);

// What the crossings must satisfy: with the gap elsewhere (any spin but 0 and pi, the ring can
// then spin freely about its axis) both crossings clear; with the gap at one crossing only the
// other.
enum class ChordMode { Hooked, GapAtP1, GapAtP2 };
ChordMode chordModeOfSpin(double spin);  // exactly 0 -> GapAtP1, exactly pi -> GapAtP2

// The void of each crossing as chordValid sees it (-1: its disc meets material).
struct ChordVoids {
  int p1 = -1, p2 = -1;
};
ChordVoids chordVoids(const CardLayout& layout, const Eigen::Vector2d& centre, double theta);
bool chordValid(const CardLayout& layout, const Eigen::Vector2d& centre, double theta, ChordMode mode);
// The straight chord motion a -> b (centre linear, theta the short way), sampled so that no
// crossing moves more than 0.5 mm between checks. Spin and sign play no part in the plane.
bool chordMotionValid(const CardLayout& layout, const ChordPose& a, const ChordPose& b, ChordMode mode);

}  // namespace tangle::planner
