#pragma once
// Test-side check of a level-1 ring path (card frame): its ends, its spacing, every pose and 8
// points between consecutive poses checked with the collision checker called directly (not the
// planner's motion validator), and the problem's topology at the ends.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planner/object/ring_problem.hpp"

namespace ringcheck {

inline void expectPathValid(const tangle::planner::RingWorld& world, tangle::planner::Problem problem,
                            const tangle::sim::Pose& start, const tangle::sim::Pose& goal,
                            const std::vector<tangle::sim::Pose>& path, const std::string& what = "") {
  using namespace tangle;
  ASSERT_GE(path.size(), 2u) << what;
  EXPECT_LT((path.front().p - start.p).norm(), 1e-12) << what;
  EXPECT_LT(sim::angleBetween(path.front().q, start.q), 1e-7) << what;
  EXPECT_LT((path.back().p - goal.p).norm(), 1e-12) << what;
  EXPECT_LT(sim::angleBetween(path.back().q, goal.q), 1e-7) << what;
  sim::CollisionChecker checker(world.model());
  const sim::Puzzle& puzzle = world.puzzle();
  std::vector<double> q(world.model()->qpos0, world.model()->qpos0 + world.model()->nq);
  const double radius = world.ringRadius();
  int bad = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const sim::Pose &a = path[i], &b = path[i + 1];
    const double travel = (a.p - b.p).norm() + radius * sim::angleBetween(a.q, b.q);
    ASSERT_LE(travel, 0.001 + 1e-9) << what << ": poses " << i << "-" << i + 1 << " too far apart";
    ASSERT_LE(sim::angleBetween(a.q, b.q), 0.01 + 1e-9) << what;
    for (int k = 0; k < 8; ++k) {
      const double t = k / 8.0;
      sim::Pose p{a.p + t * (b.p - a.p), a.q.slerp(t, b.q)};
      puzzle.setRingPose(q, world.cardPose() * p);
      bad += !checker.isValid(q);
    }
  }
  puzzle.setRingPose(q, world.cardPose() * path.back());
  bad += !checker.isValid(q);
  EXPECT_EQ(bad, 0) << what << ": colliding poses along the path";
  std::string why;
  EXPECT_TRUE(planner::topologyMatches(problem, world.linking(path.front()), world.linking(path.back()), &why))
      << what << ": " << why;
}

}  // namespace ringcheck
