#include "planner/object/ring_problem.hpp"

#include <cstdlib>

#include "sim/error.hpp"

namespace tangle::planner {

std::shared_ptr<RingWorld> makeRingWorld(const Scenario& s) {
  sim::ModelPtr model;
  if (s.obstacles.empty()) {
    model = sim::loadModel(s.objectModel);
  } else {
    // Obstacles are placed relative to the scenario's card, so resolve the card pose first.
    sim::ModelPtr plain = sim::loadModel(s.objectModel);
    const sim::Pose card = s.hasCardPose ? s.cardPose : sim::Puzzle::find(plain.get(), s.objectModel).cardPose(plain.get());
    model = sim::loadModelWithExtras(s.objectModel, obstacleXml(s, card), s.path);
  }
  return std::make_shared<RingWorld>(std::move(model), s.objectModel, s.hasCardPose ? &s.cardPose : nullptr);
}

bool topologyMatches(Problem p, const std::array<int, 2>& a, const std::array<int, 2>& b, std::string* why) {
  auto hookedOne = [](const std::array<int, 2>& l) { return std::abs(l[0]) + std::abs(l[1]) == 1; };
  auto say = [&](const char* s) {
    if (why) *why = s;
    return false;
  };
  switch (p) {
    case Problem::TakeOut:
      if (!hookedOne(a)) return say("start must be hooked in exactly one hole");
      if (b[0] != 0 || b[1] != 0) return say("goal must be free of the card");
      return true;
    case Problem::FlipReinsert:
      if (!hookedOne(a)) return say("start must be hooked in exactly one hole");
      if (b[0] != -a[0] || b[1] != -a[1]) return say("goal must be the start's hole, flipped (opposite sign)");
      return true;
    case Problem::ChangeHole:
      if (!hookedOne(a) || !hookedOne(b)) return say("start and goal must each be hooked in one hole");
      if ((a[0] != 0) == (b[0] != 0)) return say("goal must be hooked in the other hole");
      return true;
    case Problem::CenterHook:
      if (std::abs(a[0]) != 1 || a[1] != -a[0]) return say("start must pass through both holes around the bridge");
      if (b[0] != -a[0] || b[1] != -a[1]) return say("goal must be the start flipped (both signs reversed)");
      return true;
  }
  return say("unknown problem");
}

std::string ringPathProblem(const RingWorld& world, Problem problem, const sim::Pose& start, const sim::Pose& goal,
                            const std::vector<sim::Pose>& path, double step, double angle) {
  if (path.size() < 2) return "fewer than 2 poses";
  auto same = [](const sim::Pose& a, const sim::Pose& b) {
    return (a.p - b.p).norm() < 1e-9 && sim::angleBetween(a.q, b.q) < 1e-7;  // acos near 1: ~1e-8 of rounding
  };
  if (!same(path.front(), start)) return "does not start at the start";
  if (!same(path.back(), goal)) return "does not end at the goal";
  sim::CollisionChecker checker(world.model());
  std::vector<double> q(world.model()->qpos0, world.model()->qpos0 + world.model()->nq);
  const double radius = world.ringRadius();
  auto collides = [&](const sim::Pose& p) {
    world.puzzle().setRingPose(q, world.cardPose() * p);
    return !checker.isValid(q);
  };
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const sim::Pose &a = path[i], &b = path[i + 1];
    const double turn = sim::angleBetween(a.q, b.q);
    if ((a.p - b.p).norm() + radius * turn > step + 1e-9 || turn > angle + 1e-9)
      return "poses " + std::to_string(i) + " and " + std::to_string(i + 1) + " too far apart";
    for (int k = 0; k < 8; ++k)
      if (collides({a.p + (k / 8.0) * (b.p - a.p), a.q.slerp(k / 8.0, b.q).normalized()}))
        return "collision near pose " + std::to_string(i);
  }
  if (collides(path.back())) return "collision at the goal";
  std::string why;
  if (!topologyMatches(problem, world.linking(path.front()), world.linking(path.back()), &why)) return why;
  return "";
}

void checkScenarioPoses(const Scenario& s, const RingWorld& world) {
  for (const auto& [pose, field] : {std::pair{&s.ringStart, "ring.start"}, std::pair{&s.ringGoal, "ring.goal"}})
    if (const auto c = world.check(*pose); !c.valid) throw InputError(s.path, field, "in collision: " + world.describe(c));
  const auto a = world.linking(s.ringStart), b = world.linking(s.ringGoal);
  std::string why;
  if (!topologyMatches(s.problem, a, b, &why)) {
    char links[96];
    std::snprintf(links, sizeof links, " (linking numbers start %+d/%+d, goal %+d/%+d)", a[0], a[1], b[0], b[1]);
    throw InputError(s.path, "ring", problemName(s.problem) + ": " + why + links);
  }
}

}  // namespace tangle::planner
