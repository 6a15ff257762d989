// The collision checker's own driver (sim/partial_kinematics, sim/broadphase, CollisionChecker)
// against MuJoCo's mj_kinematics + mj_collision without any prefilter: bit-identical poses, and
// the same answer, offending count, depth and pair on thousands of states — free, colliding and
// within a nanometre of contact — at every clearance the planners use, with and without contact
// allowances, in sequences that move one part at a time (the driver's caches) and from threads.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "sim/collision.hpp"
#include "sim/error.hpp"
#include "sim/partial_kinematics.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"
#include "tests/test_util.hpp"

using namespace tangle::sim;

namespace {

// The clearances checks run at: none (tangle check, executor), level 1 and level 2's follow and
// fine lines (0.5 mm), the executor's disturbance checks (0.6 mm), level 2's free motions (3 mm).
constexpr double kClearances[] = {0.0, 0.0005, 0.0006, 0.003};

// MuJoCo alone is the reference: no prefilter while a test runs.
struct PlainMujoco {
  PlainMujoco() {
    installMujocoHandlers();
    setContactPrefilter(false);
  }
  ~PlainMujoco() { setContactPrefilter(true); }
};

// Counts of what a comparison covered, so a test can demand that it saw each kind of state.
struct Coverage {
  int checks = 0, colliding = 0;
};

// One state through the driver (check and isValid, in the order `validFirst` says) and through
// the reference checker's MuJoCo pipeline.
template <class SetState>
void expectSame(const CollisionChecker& driver, const CollisionChecker& reference, const SetState& setState,
                const ContactAllowance* allowance, bool validFirst, Coverage& cov, const std::string& label) {
  const CheckResult want = reference.checkWithMujoco(setState, allowance);
  bool valid;
  CheckResult got;
  if (validFirst) {
    valid = driver.isValid(setState, allowance);
    got = driver.check(setState, allowance);
  } else {
    got = driver.check(setState, allowance);
    valid = driver.isValid(setState, allowance);
  }
  ASSERT_EQ(got.valid, want.valid) << label;
  ASSERT_EQ(valid, want.valid) << label;
  ASSERT_EQ(got.offending, want.offending) << label;
  if (std::isnan(want.depth))
    ASSERT_TRUE(std::isnan(got.depth)) << label;
  else
    ASSERT_NEAR(got.depth, want.depth, 1e-12) << label;
  ASSERT_EQ(got.geom1, want.geom1) << label;
  ASSERT_EQ(got.geom2, want.geom2) << label;
  ++cov.checks;
  cov.colliding += !want.valid;
}

// Temporary MJCF file for the hand-written test models.
struct TempModel {
  explicit TempModel(const std::string& xml) {
    path = std::filesystem::temp_directory_path() /
           ("tangle_collision_driver_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".xml");
    testutil::writeFile(path, xml);
  }
  ~TempModel() { std::filesystem::remove(path); }
  std::filesystem::path path;
  static inline int counter = 0;
};

// Every joint type, several joints on one body, off-centre joint anchors, a mocap body, geoms of
// every primitive type and a mesh, an <exclude>, a floor and a static wall, all crowded together.
const char* kAllKinds = R"(
<mujoco model="all_kinds">
  <compiler angle="radian" autolimits="true"/>
  <size nconmax="2000"/>
  <asset><mesh name="tet" vertex="0 0 0  0.09 0 0  0 0.08 0  0 0 0.1  0.05 0.05 0.05"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <geom name="wall" type="box" pos="0.33 0 0.4" size="0.02 0.12 0.12" euler="0 0.2 0.1"/>
    <body name="base" pos="0 0 0.4">
      <joint name="lift" type="slide" axis="0 0.3 1" range="-0.3 0.3"/>
      <geom name="base_box" type="box" size="0.05 0.05 0.05"/>
      <body name="link1" pos="0.1 0 0" euler="0.1 0.2 0.3">
        <joint name="h1" type="hinge" axis="0 1 0" pos="-0.02 0 0"/>
        <joint name="h2" type="hinge" axis="1 0 0.2" pos="0.01 0.01 0"/>
        <geom name="l1_capsule" type="capsule" fromto="0 0 0 0.15 0 0" size="0.02"/>
        <geom name="l1_cylinder" type="cylinder" pos="0.15 0 0" size="0.03 0.02" euler="0.3 0 0"/>
        <body name="link2" pos="0.15 0 0">
          <joint name="b2" type="ball" pos="0.02 0 0"/>
          <geom name="l2_ellipsoid" type="ellipsoid" size="0.04 0.02 0.03" pos="0.05 0 0"/>
          <geom name="l2_mesh" type="mesh" mesh="tet" pos="0.1 0 0"/>
          <body name="link3" pos="0.17 0 0">
            <joint name="h3" type="hinge" axis="0 0 1"/>
            <geom name="l3_sphere" type="sphere" size="0.03" pos="0.05 0 0"/>
            <geom name="l3_box" type="box" size="0.06 0.01 0.02" pos="0.02 0.03 0" euler="0 0 0.7"/>
          </body>
        </body>
      </body>
    </body>
    <body name="loose" pos="0.15 0.1 0.45">
      <freejoint/>
      <geom name="loose_box" type="box" size="0.04 0.03 0.02"/>
      <geom name="loose_sphere" type="sphere" size="0.02" pos="0.05 0 0"/>
      <geom name="loose_cylinder" type="cylinder" size="0.02 0.05" pos="0 0.05 0"/>
      <geom name="loose_visual" type="box" size="0.2 0.2 0.2" contype="0" conaffinity="0"/>
    </body>
    <body name="handle" mocap="true" pos="0.1 0.1 0.4">
      <geom name="handle_box" type="box" size="0.05 0.02 0.02"/>
      <geom name="handle_capsule" type="capsule" size="0.02 0.04" pos="0 0 0.05"/>
    </body>
    <body name="paddle" pos="0.05 -0.1 0.4">
      <joint name="spin" type="hinge" axis="0 0 1"/>
      <geom name="paddle_box" type="box" size="0.12 0.02 0.02" pos="0.05 0 0"/>
    </body>
  </worldbody>
  <contact><exclude body1="base" body2="link2"/></contact>
</mujoco>
)";

// A random state of any model: hinges and slides in their range (+-pi unlimited), ball and free
// quaternions random and not normalised, free positions near `centre`, mocap poses near theirs.
void randomState(const mjModel* m, mjData* d, std::mt19937& rng, const double centre[3], double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int j = 0; j < m->njnt; ++j) {
    const int a = m->jnt_qposadr[j];
    switch (m->jnt_type[j]) {
      case mjJNT_FREE:
        for (int k = 0; k < 3; ++k) d->qpos[a + k] = centre[k] + spread * u(rng);
        for (int k = 3; k < 7; ++k) d->qpos[a + k] = 2 * u(rng);
        break;
      case mjJNT_BALL:
        for (int k = 0; k < 4; ++k) d->qpos[a + k] = 2 * u(rng);
        break;
      default: {
        const double lo = m->jnt_limited[j] ? m->jnt_range[2 * j] : -M_PI;
        const double hi = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : M_PI;
        d->qpos[a] = lo + (hi - lo) * 0.5 * (1 + u(rng));
      }
    }
  }
  for (int i = 0; i < m->nmocap; ++i) {
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * i + k] = centre[k] + spread * u(rng);
    for (int k = 0; k < 4; ++k) d->mocap_quat[4 * i + k] = 2 * u(rng);
  }
}

bool sameBits(const mjtNum* a, const mjtNum* b, int n) { return std::memcmp(a, b, sizeof(mjtNum) * n) == 0; }

// The poses the driver relies on: every body frame and every collidable geom frame.
void expectSamePoses(const mjModel* m, const mjData* got, const mjData* want, const std::string& label) {
  for (int b = 0; b < m->nbody; ++b) {
    ASSERT_TRUE(sameBits(got->xpos + 3 * b, want->xpos + 3 * b, 3)) << label << " body " << b;
    ASSERT_TRUE(sameBits(got->xquat + 4 * b, want->xquat + 4 * b, 4)) << label << " body " << b;
    ASSERT_TRUE(sameBits(got->xmat + 9 * b, want->xmat + 9 * b, 9)) << label << " body " << b;
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (!m->geom_contype[g] && !m->geom_conaffinity[g]) continue;
    ASSERT_TRUE(sameBits(got->geom_xpos + 3 * g, want->geom_xpos + 3 * g, 3)) << label << " geom " << g;
    ASSERT_TRUE(sameBits(got->geom_xmat + 9 * g, want->geom_xmat + 9 * g, 9)) << label << " geom " << g;
  }
}

// Sequences of states that change one part at a time: per step, each joint (and mocap body)
// keeps its value with probability `keep`, so often only one arm, or only the ring, moves.
void comparePosesAlongSequences(const mjModel* m, double keep, int steps) {
  const PartialKinematics partial(m);
  PartialKinematics::State state;
  DataPtr fast = makeData(m), full = makeData(m);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  DataPtr next = makeData(m);
  const double centre[3] = {0.1, 0, 0.45};
  int moved = 0;
  for (int i = 0; i < steps; ++i) {
    randomState(m, next.get(), rng, centre, 0.2);
    for (int j = 0; j < m->njnt; ++j) {
      if (u(rng) < keep) continue;
      const int a = m->jnt_qposadr[j];
      const int n = m->jnt_type[j] == mjJNT_FREE ? 7 : m->jnt_type[j] == mjJNT_BALL ? 4 : 1;
      mju_copy(fast->qpos + a, next->qpos + a, n);
    }
    for (int k = 0; k < m->nmocap; ++k)
      if (u(rng) >= keep) {
        mju_copy3(fast->mocap_pos + 3 * k, next->mocap_pos + 3 * k);
        mju_copy4(fast->mocap_quat + 4 * k, next->mocap_quat + 4 * k);
      }
    mju_copy(full->qpos, fast->qpos, m->nq);
    mju_copy(full->mocap_pos, fast->mocap_pos, 3 * m->nmocap);
    mju_copy(full->mocap_quat, fast->mocap_quat, 4 * m->nmocap);
    partial.update(m, fast.get(), state);
    mj_kinematics(m, full.get());
    moved += static_cast<int>(state.moved.size());
    expectSamePoses(m, fast.get(), full.get(), "step " + std::to_string(i));
    ASSERT_TRUE(sameBits(fast->qpos, full->qpos, m->nq)) << "normalised qpos, step " << i;
  }
  // Partial updates really happened (not every body every time), and many.
  EXPECT_LT(moved, steps * (m->nbody - 1));
  EXPECT_GT(moved, steps);
}

}  // namespace

TEST(PartialKinematics, BitIdenticalToMjKinematicsOnTheScene) {
  installMujocoHandlers();
  ModelPtr m = loadModel(sourcePath("models/scene.xml"));
  comparePosesAlongSequences(m.get(), 0.9, 3000);
}

TEST(PartialKinematics, BitIdenticalToMjKinematicsOnEveryJointType) {
  installMujocoHandlers();
  const TempModel file(kAllKinds);
  ModelPtr m = loadModel(file.path.string());
  ASSERT_GT(m->nmocap, 0);
  // a geom placed in its body's inertial frame (the paddle's): the driver computes that frame too
  ASSERT_TRUE(std::any_of(m->geom_sameframe, m->geom_sameframe + m->ngeom, [](mjtByte f) { return f == 2; }));
  comparePosesAlongSequences(m.get(), 0.7, 3000);
}

// The bench's states (ring scattered around the card, robot at home) and near-contact states
// between them, at every clearance.
TEST(CollisionDriver, SameAsMujocoOnRingPosesAroundTheCard) {
  const PlainMujoco plain;
  ModelPtr m = loadModel(sourcePath("models/scene.xml"));
  const Puzzle puzzle = Puzzle::find(m.get(), "models/scene.xml");
  const Pose card = puzzle.cardPose(m.get());
  const int home = mj_name2id(m.get(), mjOBJ_KEY, "home");
  const std::vector<double> q0(m->key_qpos + home * m->nq, m->key_qpos + (home + 1) * m->nq);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double clearance : kClearances) {
    const CollisionChecker driver(m.get(), {0.0, clearance}), reference(m.get(), {0.0, clearance});
    ASSERT_TRUE(driver.usesOwnDriver());
    std::mt19937 rng(17);
    Coverage cov;
    int nearContact = 0;
    auto poseAt = [&](const Pose& p) {
      std::vector<double> q = q0;
      puzzle.setRingPose(q, card * p);
      return q;
    };
    Pose last = Pose{Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Quaterniond::Identity()};  // far: free
    for (int i = 0; i < 1500; ++i) {
      const Pose p{Eigen::Vector3d(0.2 * u(rng), 0.15 * u(rng), 0.08 * u(rng)),
                   Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized()};
      const std::vector<double> q = poseAt(p);
      const std::string label = "clearance " + std::to_string(clearance) + " pose " + std::to_string(i);
      expectSame(driver, reference, [&](mjData* d) { mju_copy(d->qpos, q.data(), m->nq); }, nullptr, i % 2,
                 cov, label);
      // Every tenth pose: bisect towards the last one where validity changes, to 1e-9 of the way.
      const bool validHere = reference.checkWithMujoco(q).valid;
      if (i % 10 == 0 && validHere != reference.checkWithMujoco(poseAt(last)).valid) {
        double lo = 0, hi = 1;  // validity at lo equals validHere
        for (int k = 0; k < 32; ++k) {
          const double mid = 0.5 * (lo + hi);
          const Pose pm{p.p + mid * (last.p - p.p), p.q.slerp(mid, last.q)};
          (reference.checkWithMujoco(poseAt(pm)).valid == validHere ? lo : hi) = mid;
        }
        for (double t : {lo, hi}) {
          const std::vector<double> qn = poseAt(Pose{p.p + t * (last.p - p.p), p.q.slerp(t, last.q)});
          expectSame(driver, reference, [&](mjData* d) { mju_copy(d->qpos, qn.data(), m->nq); }, nullptr, t == lo,
                     cov, label + " near contact");
        }
        ++nearContact;
      }
      last = p;
    }
    EXPECT_GT(cov.colliding, 300) << clearance;
    EXPECT_LT(cov.colliding, cov.checks - 300) << clearance;
    EXPECT_GT(nearContact, 30) << clearance;
  }
}

namespace {

std::vector<int> unite(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<int> complement(const mjModel* m, const std::vector<int>& bodies) {
  std::vector<int> rest;
  for (int b = 0; b < m->nbody; ++b)
    if (std::find(bodies.begin(), bodies.end(), b) == bodies.end()) rest.push_back(b);
  return rest;
}

// The hinge joints of a set of bodies (an arm with its fingers).
std::vector<int> hingesOf(const mjModel* m, const std::vector<int>& bodies) {
  std::vector<int> out;
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_HINGE && std::find(bodies.begin(), bodies.end(), m->jnt_bodyid[j]) != bodies.end())
      out.push_back(j);
  return out;
}

// Level 2's kind of states: an arm or both move (anywhere in range, or a step from where they
// were), the ring moves near the card, or nothing moves; each check with one of the allowances
// level 2 uses (holding gripper vs ring; only one arm's pairs count, with or without its gripper
// touching the ring) or none.
class SceneSequence {
 public:
  explicit SceneSequence(const mjModel* m, unsigned seed)
      : m_(m), puzzle_(Puzzle::find(m, "models/scene.xml")), card_(puzzle_.cardPose(m)), rng_(seed) {
    const int home = mj_name2id(m, mjOBJ_KEY, "home");
    q_.assign(m->key_qpos + home * m->nq, m->key_qpos + (home + 1) * m->nq);
    for (const char* root : {"r_shoulder_pan_link", "l_shoulder_pan_link"})
      arms_.push_back(subtreeBodies(m, mj_name2id(m, mjOBJ_BODY, root)));
    for (const char* root : {"r_gripper_palm_link", "l_gripper_palm_link"})
      grippers_.push_back(subtreeBodies(m, mj_name2id(m, mjOBJ_BODY, root)));
    const std::vector<int> ring{puzzle_.ringBody};
    for (int i = 0; i < 5; ++i) allowances_.emplace_back(m);
    allowances_[0].allow(grippers_[0], ring);
    allowances_[1].allow(unite(grippers_[0], grippers_[1]), ring);
    const std::vector<int> notRight = complement(m, arms_[0]), notLeft = complement(m, arms_[1]);
    allowances_[2].allow(notRight, notRight);
    allowances_[3].allow(notLeft, notLeft);
    allowances_[3].allow(grippers_[1], ring);
    allowances_[4].allow(notLeft, notLeft);
  }

  const std::vector<double>& next() {
    switch (rng_() % 6) {
      case 0: break;
      case 1: moveRing(); break;
      case 2: moveArm(0); break;
      case 3: moveArm(1); break;
      case 4: moveArm(0), moveRing(); break;
      default: moveArm(0), moveArm(1), moveRing();
    }
    return q_;
  }
  // null (no allowance) or one of level 2's
  const ContactAllowance* allowance() {
    const unsigned k = rng_() % 6;
    return k == 5 ? nullptr : &allowances_[k];
  }

 private:
  void moveRing() {
    std::uniform_real_distribution<double> u(-1, 1);
    puzzle_.setRingPose(q_, card_ * Pose{Eigen::Vector3d(0.1 * u(rng_), 0.1 * u(rng_), 0.02 * u(rng_)),
                                         Eigen::Quaterniond(u(rng_), u(rng_), u(rng_), u(rng_)).normalized()});
  }
  void moveArm(int side) {
    std::uniform_real_distribution<double> u(0, 1);
    const bool anywhere = u(rng_) < 0.5;
    for (int j : hingesOf(m_, arms_[side])) {
      const double lo = m_->jnt_limited[j] ? m_->jnt_range[2 * j] : -M_PI;
      const double hi = m_->jnt_limited[j] ? m_->jnt_range[2 * j + 1] : M_PI;
      double& v = q_[m_->jnt_qposadr[j]];
      v = anywhere ? lo + (hi - lo) * u(rng_) : std::clamp(v + 0.4 * (u(rng_) - 0.5), lo, hi);
    }
  }
  const mjModel* m_;
  Puzzle puzzle_;
  Pose card_;
  std::mt19937 rng_;
  std::vector<double> q_;
  std::vector<std::vector<int>> arms_, grippers_;
  std::vector<ContactAllowance> allowances_;
};

}  // namespace

TEST(CollisionDriver, SameAsMujocoWithArmsMovingAndAllowances) {
  const PlainMujoco plain;
  ModelPtr m = loadModel(sourcePath("models/scene.xml"));
  for (double clearance : kClearances) {
    const CollisionChecker driver(m.get(), {0.0, clearance}), reference(m.get(), {0.0, clearance});
    SceneSequence states(m.get(), 23);
    Coverage cov;
    for (int i = 0; i < 2500; ++i) {
      const std::vector<double>& q = states.next();
      expectSame(driver, reference, [&](mjData* d) { mju_copy(d->qpos, q.data(), m->nq); }, states.allowance(),
                 i % 3 == 0, cov, "clearance " + std::to_string(clearance) + " state " + std::to_string(i));
    }
    EXPECT_GT(cov.colliding, 300) << clearance;
    EXPECT_LT(cov.colliding, cov.checks - 300) << clearance;
  }
}

// A tolerance lets shallow contacts pass; the driver applies it exactly as before.
TEST(CollisionDriver, SameAsMujocoWithATolerance) {
  const PlainMujoco plain;
  ModelPtr m = loadModel(sourcePath("models/scene.xml"));
  const CollisionChecker driver(m.get(), {0.002, 0.0005}), reference(m.get(), {0.002, 0.0005});
  SceneSequence states(m.get(), 29);
  Coverage cov;
  for (int i = 0; i < 1500; ++i) {
    const std::vector<double>& q = states.next();
    expectSame(driver, reference, [&](mjData* d) { mju_copy(d->qpos, q.data(), m->nq); }, states.allowance(), i % 2,
               cov, "state " + std::to_string(i));
  }
  EXPECT_GT(cov.colliding, 200);
}

// Planning runs checks from two threads on one checker (one mjData each, leased per check): the
// answers stay the single-threaded reference's, whichever mjData and cache a check lands on.
TEST(CollisionDriver, SameAnswersFromTwoThreadsSharingOneChecker) {
  const PlainMujoco plain;
  ModelPtr m = loadModel(sourcePath("models/scene.xml"));
  const CollisionChecker driver(m.get(), {0.0, 0.003}), reference(m.get(), {0.0, 0.003});
  SceneSequence states(m.get(), 31);
  std::vector<std::vector<double>> qs;
  std::vector<const ContactAllowance*> allow;
  std::vector<CheckResult> want;
  for (int i = 0; i < 800; ++i) {
    qs.push_back(states.next());
    allow.push_back(states.allowance());
    want.push_back(reference.checkWithMujoco(qs.back(), allow.back()));
  }
  std::vector<int> mismatches(2, 0);
  auto work = [&](int t) {
    for (int round = 0; round < 3; ++round)
      for (size_t k = 0; k < qs.size(); ++k) {
        const size_t i = t == 0 ? k : qs.size() - 1 - k;
        const CheckResult r = driver.check(qs[i], allow[i]);
        const bool v = driver.isValid(qs[i], allow[i]);
        mismatches[t] += r.valid != want[i].valid || v != want[i].valid || r.offending != want[i].offending ||
                         r.geom1 != want[i].geom1 || r.geom2 != want[i].geom2 || std::abs(r.depth - want[i].depth) > 1e-12;
      }
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  EXPECT_EQ(mismatches[0], 0);
  EXPECT_EQ(mismatches[1], 0);
}

// Every geom type against every other, every joint type, a mocap body, an <exclude>: crowded so
// that most pairs touch often.
TEST(CollisionDriver, SameAsMujocoOnEveryGeomAndJointType) {
  const PlainMujoco plain;
  const TempModel file(kAllKinds);
  ModelPtr m = loadModel(file.path.string());
  const int nm = m->nmocap;
  for (double clearance : {0.0, 0.003, 0.01}) {
    const CollisionChecker driver(m.get(), {0.0, clearance}), reference(m.get(), {0.0, clearance});
    ASSERT_TRUE(driver.usesOwnDriver());
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(0, 1);
    DataPtr scratch = makeData(m.get());
    std::vector<double> q(m->qpos0, m->qpos0 + m->nq), mp(3 * nm), mq(4 * nm);
    for (int b = 0; b < m->nbody; ++b)
      if (m->body_mocapid[b] >= 0) {
        mju_copy3(&mp[3 * m->body_mocapid[b]], m->body_pos + 3 * b);
        mju_copy4(&mq[4 * m->body_mocapid[b]], m->body_quat + 4 * b);
      }
    const double centre[3] = {0.12, 0.02, 0.42};
    Coverage cov;
    std::vector<std::pair<int, int>> typePairs;
    for (int i = 0; i < 3000; ++i) {
      randomState(m.get(), scratch.get(), rng, centre, 0.25);
      for (int j = 0; j < m->njnt; ++j) {
        if (u(rng) < 0.6) continue;
        const int a = m->jnt_qposadr[j];
        const int n = m->jnt_type[j] == mjJNT_FREE ? 7 : m->jnt_type[j] == mjJNT_BALL ? 4 : 1;
        std::copy(scratch->qpos + a, scratch->qpos + a + n, q.begin() + a);
      }
      if (u(rng) < 0.4) {
        mp.assign(scratch->mocap_pos, scratch->mocap_pos + 3 * nm);
        mq.assign(scratch->mocap_quat, scratch->mocap_quat + 4 * nm);
      }
      auto set = [&](mjData* d) {
        mju_copy(d->qpos, q.data(), m->nq);
        mju_copy(d->mocap_pos, mp.data(), 3 * nm);
        mju_copy(d->mocap_quat, mq.data(), 4 * nm);
      };
      expectSame(driver, reference, set, nullptr, i % 2, cov, "state " + std::to_string(i));
      const CheckResult r = reference.checkWithMujoco(set);
      if (!r.valid) typePairs.emplace_back(m->geom_type[r.geom1], m->geom_type[r.geom2]);
    }
    std::sort(typePairs.begin(), typePairs.end());
    typePairs.erase(std::unique(typePairs.begin(), typePairs.end()), typePairs.end());
    EXPECT_GT(cov.colliding, 300) << clearance;
    EXPECT_LT(cov.colliding, cov.checks - 300) << clearance;
    EXPECT_GE(typePairs.size(), 12u) << clearance;  // deepest contacts of many kinds of pair
  }
}

TEST(CollisionDriver, ContactBufferOverflowIsStillRefused) {
  installMujocoHandlers();
  const QuietContactFullWarning quiet;
  ModelPtr m = loadModel(sourcePath("models/puzzle/ring_card.xml"));
  m->nconmax = 3;
  const Puzzle puzzle = Puzzle::find(m.get(), "models/puzzle/ring_card.xml");
  const CollisionChecker checker(m.get());
  ASSERT_TRUE(checker.usesOwnDriver());
  std::vector<double> q(m->qpos0, m->qpos0 + m->nq);
  puzzle.setRingPose(q, puzzle.cardPose(m.get()));  // the ring in the card's plane: many contacts
  EXPECT_THROW(checker.check(q), tangle::ContactBufferFull);
  EXPECT_THROW(checker.checkWithMujoco(q), tangle::ContactBufferFull);
  EXPECT_FALSE(checker.isValid(q));  // stops at the first offending contact: a correct answer
  // The checker keeps answering afterwards, free states included.
  puzzle.setRingPose(q, puzzle.cardPose(m.get()) * Pose{Eigen::Vector3d(0, 0, 0.3), Eigen::Quaterniond::Identity()});
  EXPECT_TRUE(checker.check(q).valid);
  EXPECT_TRUE(checker.isValid(q));
}

// Predefined <pair>s have their own margins and precedence rules: MuJoCo's pipeline runs those.
TEST(CollisionDriver, ModelsWithExplicitPairsRunMujocosPipeline) {
  const PlainMujoco plain;
  std::string xml = kAllKinds;
  const std::string exclude = R"(<contact><exclude body1="base" body2="link2"/>)";
  xml.replace(xml.find(exclude), exclude.size(), exclude + R"(<pair geom1="loose_box" geom2="wall" margin="0.01"/>)");
  const TempModel file(xml);
  ModelPtr m = loadModel(file.path.string());
  const CollisionChecker checker(m.get()), reference(m.get());
  EXPECT_FALSE(checker.usesOwnDriver());
  std::mt19937 rng(43);
  DataPtr scratch = makeData(m.get());
  const double centre[3] = {0.12, 0.02, 0.42};
  Coverage cov;
  for (int i = 0; i < 300; ++i) {
    randomState(m.get(), scratch.get(), rng, centre, 0.12);
    const std::vector<double> q(scratch->qpos, scratch->qpos + m->nq);
    expectSame(checker, reference, [&](mjData* d) { mju_copy(d->qpos, q.data(), m->nq); }, nullptr, i % 2, cov,
               "state " + std::to_string(i));
  }
  EXPECT_GT(cov.colliding, 30);
}

// A NaN in qpos (a pose gone wrong upstream) gets MuJoCo's answer, not "free" from a box test.
TEST(CollisionDriver, NanStatesGetMujocosAnswer) {
  const PlainMujoco plain;
  for (const char* model : {"models/scene.xml", "models/puzzle/ring_card.xml"}) {
    ModelPtr m = loadModel(sourcePath(model));
    const CollisionChecker driver(m.get()), reference(m.get());
    const int home = mj_name2id(m.get(), mjOBJ_KEY, "home");
    std::vector<double> q(m->qpos0, m->qpos0 + m->nq);
    if (home >= 0) q.assign(m->key_qpos + home * m->nq, m->key_qpos + (home + 1) * m->nq);
    Coverage cov;
    for (int k = 0; k < m->nq; ++k) {
      std::vector<double> bad = q;
      bad[k] = std::nan("");
      expectSame(driver, reference, [&](mjData* d) { mju_copy(d->qpos, bad.data(), m->nq); }, nullptr, k % 2, cov,
                 std::string(model) + " qpos[" + std::to_string(k) + "]");
      expectSame(driver, reference, [&](mjData* d) { mju_copy(d->qpos, q.data(), m->nq); }, nullptr, k % 2, cov,
                 std::string(model) + " back from qpos[" + std::to_string(k) + "]");
    }
  }
}
