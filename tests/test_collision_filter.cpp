// The OBB contact prefilter must never change what MuJoCo finds: same contacts, same depths.
#include <gtest/gtest.h>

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
