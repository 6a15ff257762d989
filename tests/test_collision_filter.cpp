// The OBB contact prefilter must never change what MuJoCo finds: same contacts, same depths.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "sim/collision.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

using namespace tangle::sim;

namespace {

using ContactList = std::vector<std::tuple<int, int, double>>;

ContactList contacts(const mjModel* m, mjData* d) {
  mj_kinematics(m, d);
  mj_collision(m, d);
  ContactList out;
  for (int i = 0; i < d->ncon; ++i) out.emplace_back(d->contact[i].geom1, d->contact[i].geom2, d->contact[i].dist);
  return out;
}

void compareOnRandomRingPoses(const char* model, double margin) {
  installMujocoHandlers();
  ModelPtr m = loadModel(sourcePath(model));
  for (int g = 0; g < m->ngeom; ++g) m->geom_margin[g] = margin;
  const Puzzle puzzle = Puzzle::find(m.get(), model);
  const Pose card = puzzle.cardPose(m.get());
  DataPtr d = makeData(m.get());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int withContacts = 0;
  for (int i = 0; i < 3000; ++i) {
    mju_copy(d->qpos, m->qpos0, m->nq);
    // Mostly close to the card, where pairs are many and contacts shallow.
    Pose p;
    p.p = Eigen::Vector3d(0.2 * u(rng), 0.12 * u(rng), 0.04 * u(rng));
    p.q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    puzzle.setRingPose({d->qpos, static_cast<size_t>(m->nq)}, card * p);
    setContactPrefilter(false);
    const ContactList plain = contacts(m.get(), d.get());
    setContactPrefilter(true);
    const ContactList filtered = contacts(m.get(), d.get());
    // Identical pairs in identical order; depths equal to round-off (the narrow phase is the same
    // code, but its floating-point path can differ with the stack state it is called with).
    ASSERT_EQ(plain.size(), filtered.size()) << "pose " << i;
    for (size_t k = 0; k < plain.size(); ++k) {
      ASSERT_EQ(std::get<0>(plain[k]), std::get<0>(filtered[k])) << "pose " << i;
      ASSERT_EQ(std::get<1>(plain[k]), std::get<1>(filtered[k])) << "pose " << i;
      ASSERT_NEAR(std::get<2>(plain[k]), std::get<2>(filtered[k]), 1e-12) << "pose " << i;
    }
    withContacts += !plain.empty();
  }
  EXPECT_GT(withContacts, 300);  // the comparison covered many real contacts
  EXPECT_LT(withContacts, 2900);
}

}  // namespace

TEST(ContactPrefilter, SameContactsOnTheObjectModel) { compareOnRandomRingPoses("models/puzzle/ring_card.xml", 0.0); }

TEST(ContactPrefilter, SameContactsWithAMargin) { compareOnRandomRingPoses("models/puzzle/ring_card.xml", 0.004); }

TEST(ContactPrefilter, IsOnByDefault) {
  installMujocoHandlers();
  EXPECT_TRUE(contactPrefilterEnabled());
}

// The filter also skips the pairs a check's ContactAllowance allows (and honours <exclude> last).
// On the full scene with random arm configurations near the card, MuJoCo's pipeline with the
// filter (CollisionChecker::checkWithMujoco) gives the same answer, depth and offending pair as
// without it. (The checker's own driver is compared with MuJoCo in test_collision_driver.cpp.)
TEST(ContactPrefilter, SameCheckResultsWithAnAllowanceOnTheScene) {
  installMujocoHandlers();
  ModelPtr m = loadModel(sourcePath("models/scene.xml"));
  const Puzzle puzzle = Puzzle::find(m.get(), "models/scene.xml");
  const CollisionChecker checker(m.get(), CheckerOptions{0.0, 0.003});
  // "Only the right arm moves": everything but the right arm's subtree may touch itself.
  const std::vector<int> arm = subtreeBodies(m.get(), mj_name2id(m.get(), mjOBJ_BODY, "r_shoulder_pan_link"));
  std::vector<int> rest;
  for (int b = 0; b < m->nbody; ++b)
    if (std::find(arm.begin(), arm.end(), b) == arm.end()) rest.push_back(b);
  ContactAllowance allowance(m.get());
  allowance.allow(rest, rest);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int colliding = 0;
  for (int i = 0; i < 1500; ++i) {
    std::vector<double> q(m->qpos0, m->qpos0 + m->nq);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
      const double lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
      q[m->jnt_qposadr[j]] = lo + (hi - lo) * u(rng);
    }
    // The ring held somewhere near the card, often touching it (a contact the allowance skips).
    puzzle.setRingPose(q, puzzle.cardPose(m.get()) * Pose{Eigen::Vector3d(0.1 * (2 * u(rng) - 1), 0.1 * (2 * u(rng) - 1), 0.02 * (2 * u(rng) - 1)),
                                                          Eigen::Quaterniond(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized()});
    setContactPrefilter(false);
    const CheckResult plain = checker.checkWithMujoco(q, &allowance);
    setContactPrefilter(true);
    const CheckResult filtered = checker.checkWithMujoco(q, &allowance);
    ASSERT_EQ(plain.valid, filtered.valid) << "configuration " << i;
    ASSERT_EQ(plain.offending, filtered.offending) << "configuration " << i;
    ASSERT_NEAR(plain.depth, filtered.depth, 1e-12) << "configuration " << i;
    if (!plain.valid) {
      ASSERT_EQ(plain.geom1, filtered.geom1);
      ASSERT_EQ(plain.geom2, filtered.geom2);
    }
    colliding += !plain.valid;
  }
  EXPECT_GT(colliding, 100);  // the comparison saw many real collisions of the moving arm
  EXPECT_LT(colliding, 1400);
}
