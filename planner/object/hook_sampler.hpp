#pragma once
// Where the ring can hook around the card, found from the geometry alone, and seeded valid ring
// poses there: the reusable source of level-1 instances (tests, bench_ring --families, and the
// scenario generator built on it).
//
//   HookSampler sampler(world);                       // sites from the compiled model
//   for (const HookSite& s : sampler.sites()) ...     // e.g. "hole_a/top", "hole_a+hole_b"
//   std::mt19937_64 rng(seed);
//   auto pose = sampler.sample(site, +1, rng);        // valid, linking == site.linking(+1)
//   auto inst = sampler.instance(Problem::ChangeHole, rng);  // start + goal of that problem type
//
// Every random choice goes through the caller's generator, so one seed gives one sequence.
#include <array>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "planner/object/chord_pose.hpp"
#include "planner/scenario.hpp"

namespace tangle::planner {

// A place the ring can hook: a bar of the card between the hole its crossing P1 is in and the
// void its crossing P2 is in (the outside, or another hole: then the ring goes around the bar
// between the two holes, through both).
struct HookSite {
  std::string name;   // "<hole>/<side>": the ring goes from the hole to the outside across the
                      // card's top, left, bottom or right side (e.g. "hole_a/top" = around the
                      // rim above hole_a), or "<hole>+<hole>": around the bar between them
  int hole = -1;      // CardLayout void of P1 (a hole)
  int other = -1;     // void of P2: 0 = outside, or a hole
  int side = -1;      // 0 right (+x), 1 top (+y), 2 left (-x), 3 bottom (-y): the side of the
                      // card's box the chord P1 -> P2 leaves by; -1 for a hole+hole site
  ChordPose representative;  // the chord pose with the most clearance found (spin pi/2, sign +1)
  double margin = 0;         // its crossings' clearance beyond CardLayout::crossingRadius (m)
  std::array<int, 2> holeSites{-1, -1};  // hole site index (0 hole_a, 1 hole_b) of P1's and P2's void

  // The linking numbers (hole_a, hole_b) of a ring hooked here with this sign.
  std::array<int, 2> linking(int sign) const;
};

struct HookSampleOptions {
  double maxTilt = 10 * M_PI / 180;  // ring plane turned off perpendicular (random in-plane axis
                                     // through the centre), uniform in [0, maxTilt] (rad)
  double maxNormalOffset = 0.003;    // centre off the card plane along its normal, uniform in +-(m)
  bool randomSpin = true;            // gap anywhere along the ring; false: spin pi/2
  int attempts = 4000;               // draws before giving up
};

// A level-1 problem instance: valid start and goal with the problem's topology.
struct RingInstance {
  Problem problem = Problem::TakeOut;
  sim::Pose start, goal;  // card frame
  std::string startSite, goalSite;  // "" for a free pose
};

class HookSampler {
 public:
  explicit HookSampler(std::shared_ptr<const RingWorld> world);

  const CardLayout& layout() const { return layout_; }
  const RingWorld& world() const { return *world_; }
  // In a fixed order: each hole's sides (right, top, left, bottom), then the hole+hole sites.
  const std::vector<HookSite>& sites() const { return sites_; }
  const HookSite* find(const std::string& name) const;  // nullptr if there is no such site

  // A valid ring pose hooked at `site` with linking numbers site.linking(sign): crossings drawn
  // uniformly (P1 in the hole, the chord's direction toward P2 leaving by the site's side), spin
  // uniform, then tilted and offset (options); checked in the world. Nothing after `attempts`.
  std::optional<sim::Pose> sample(const HookSite& site, int sign, std::mt19937_64& rng,
                                  const HookSampleOptions& options = {}) const;
  // A valid free ring pose (linking 0, 0) with its centre uniform in the box lo..hi (card frame)
  // and a uniform orientation.
  std::optional<sim::Pose> sampleFree(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::mt19937_64& rng,
                                      int attempts = 4000) const;
  // The free region "in front of the card" (the robot's side, card -z): over the card's width and
  // from the hole centres to above the top edge, 1-20 cm clear of the card's face.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> frontRegion() const;

  // A random instance of a problem type: TakeOut from any site to a free pose in front of the
  // card; ChangeHole between sites of different holes (not hole+hole sites); FlipReinsert at one
  // site, the goal with the opposite sign; CenterHook at a hole+hole site, flipped. Sites, signs
  // and poses are drawn uniformly. Nothing when the geometry has no such site.
  std::optional<RingInstance> instance(Problem problem, std::mt19937_64& rng,
                                       const HookSampleOptions& options = {}) const;

 private:
  void enumerateSites();
  std::optional<ChordPose> drawChord(const HookSite& site, std::mt19937_64& rng) const;
  // The side of the card's box (0 right, 1 top, 2 left, 3 bottom) a ray from p leaves it by.
  int sideLeft(const Eigen::Vector2d& p, const Eigen::Vector2d& toward) const;

  std::shared_ptr<const RingWorld> world_;
  CardLayout layout_;
  std::vector<HookSite> sites_;
};

}  // namespace tangle::planner
