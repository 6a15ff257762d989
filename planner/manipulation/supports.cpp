#include "planner/manipulation/supports.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "planner/manipulation/search.hpp"  // searchDebug: the one TANGLE_DEBUG switch
#include "planner/object/roadmap.hpp"       // ringTravel
#include "sim/error.hpp"

namespace tangle::planner {

using namespace support_tuning;

namespace {

std::string mm(double m, int digits = 1) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f mm", digits, m * 1e3);
  return b;
}

// Level 1's world and level 2's follow check (the robot in `q`, at its start) both clear the ring at `p`.
bool clearForPlanning(const sim::Pose& p, const RingWorld& ring, const ManipWorld& w, std::vector<double>& q) {
  if (!ring.isValid(p)) return false;
  w.setRing(q, w.cardPose() * p);
  return w.checkFollow(q, std::nullopt).valid;
}

bool isSupport(const ManipWorld& w, int body) {
  const auto& s = w.supportBodies();
  return std::find(s.begin(), s.end(), body) != s.end();
}

}  // namespace

std::vector<double> robotStartState(const ManipWorld& w, const sim::Pose& ringWorld) {
  std::vector<double> state = w.homeQpos();
  for (Arm s : {Arm::Right, Arm::Left}) {
    w.robot().setArm(state, s, w.robot().keyArm("side", s));
    w.robot().setFingers(state, s, Robot::kFingerOpen);
  }
  w.setRing(state, ringWorld);
  return state;
}

RestingEnd settleRing(const ManipWorld& w, const std::vector<double>& robotStart, const sim::Pose& given,
                      const std::string& where, const std::string& field) {
  // A copy of the plan's own model (contacts, solver, timestep as the execution has them), with
  // no equality on: no fixture, no grasp weld.
  sim::ModelPtr mp = sim::copyModel(w.model());
  mjModel* m = mp.get();
  for (int e = 0; e < m->neq; ++e) m->eq_active[e] = 0;
  sim::DataPtr dp = sim::makeData(m);
  mjData* d = dp.get();
  const sim::Puzzle& pz = w.puzzle();
  const int ringDof = m->jnt_dofadr[pz.ringJoint];
  std::vector<double> state = robotStart;
  pz.setRingPose(state, w.cardPose() * given);
  mju_copy(d->qpos, state.data(), m->nq);
  mju_zero(d->qvel, m->nv);
  // The robot is held where it starts: every step its joints are put back (the ring never
  // touches it, or the settle fails below).
  RestingEnd r;
  r.resting = true;
  r.given = given;
  double slowSince = -1;
  const double radius = pz.ring.centreRadius + pz.ring.tubeRadius;
  auto record = [&] {
    std::vector<double> q(d->qpos, d->qpos + m->nq);
    const sim::Pose p = w.cardPose().inverse() * pz.ringPose(q);
    if (r.fall.empty() || ringTravel(p, r.fall.back(), radius) >= kLiftStep)
      r.fall.push_back(p);
  };
  record();
  while (d->time < kMaxSettleTime) {
    mj_step(m, d);
    for (int i = 0; i < m->nq; ++i)
      if (i < pz.ringQposAdr || i >= pz.ringQposAdr + 7) d->qpos[i] = state[static_cast<size_t>(i)];
    for (int i = 0; i < m->nv; ++i)
      if (i < ringDof || i >= ringDof + 6) d->qvel[i] = 0;
    const double v = mju_norm3(d->qvel + ringDof), s = mju_norm3(d->qvel + ringDof + 3);
    if (!std::isfinite(v) || !std::isfinite(s)) throw InputError(where, field, "the ring's settle diverged in physics");
    if (v < kRestSpeed && s < kRestSpin) {
      if (slowSince < 0) slowSince = d->time;
      if (d->time - slowSince >= kRestFor) break;
    } else {
      slowSince = -1;
    }
    record();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
      if ((b1 == pz.ringBody && isSupport(w, b2)) || (b2 == pz.ringBody && isSupport(w, b1)))
        r.impact = std::max(r.impact, -con.dist);
    }
    if (d->qpos[pz.ringQposAdr + 2] < 0.05) break;  // on the floor already
  }
  mj_forward(m, d);
  std::vector<double> q(d->qpos, d->qpos + m->nq);
  const sim::Pose settledWorld = pz.ringPose(q);
  const sim::Pose givenWorld = w.cardPose() * given;
  r.settled = w.cardPose().inverse() * settledWorld;
  r.fall.push_back(r.settled);
  r.drop = givenWorld.p.z() - settledWorld.p.z();
  r.moved = (settledWorld.p - givenWorld.p).norm();
  r.turned = sim::angleBetween(settledWorld.q, givenWorld.q);
  r.restTime = slowSince < 0 ? d->time : slowSince;
  r.speed = mju_norm3(d->qvel + ringDof);
  r.spin = mju_norm3(d->qvel + ringDof + 3);
  std::set<std::string> touching, bodies;
  bool floor = false, robot = false;
  std::string deepest;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist > 0) continue;
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    if (b1 != pz.ringBody && b2 != pz.ringBody) continue;
    const int other = b1 == pz.ringBody ? con.geom2 : con.geom1;
    const int ob = m->geom_bodyid[other];
    if (isSupport(w, ob)) {
      const char* gn = mj_id2name(m, mjOBJ_GEOM, other);
      touching.insert(gn ? gn : std::to_string(other));
      int top = ob;
      while (m->body_parentid[top] > 0) top = m->body_parentid[top];
      bodies.insert(mj_id2name(m, mjOBJ_BODY, top) ? mj_id2name(m, mjOBJ_BODY, top) : "?");
      if (-con.dist > r.depth) deepest = gn ? gn : std::to_string(other);
      r.depth = std::max(r.depth, -con.dist);
    } else if (ob == 0) {
      floor = true;
    } else {
      robot = true;
    }
  }
  r.touching.assign(touching.begin(), touching.end());
  for (const auto& b : bodies) r.support += (r.support.empty() ? "" : "+") + b;
  const std::string pose = "released at " + field + " the ring ";
  if (floor || settledWorld.p.z() < 0.05)
    throw InputError(where, field, "nothing under it to rest on: falls " + mm(r.drop) + " onto the floor");
  // A ring through a hole cannot leave the card: how far it swings as it comes to hang is set by
  // the ring's and the hole's geometry, not by a drop, so the travel bound is for unlinked rings.
  // A settle that changes the linking (seen: off the bridge, into the other hole) gives a start
  // or goal of another problem.
  const std::array<int, 2> linkedBefore = pz.linking(m, givenWorld), linkedAfter = pz.linking(m, settledWorld);
  const bool hooked = linkedBefore[0] != 0 || linkedBefore[1] != 0;
  if (linkedAfter != linkedBefore)
    throw InputError(where, field, pose + "changes its linking with the holes as it settles (" + std::to_string(linkedBefore[0]) +
                                       "," + std::to_string(linkedBefore[1]) + " becomes " + std::to_string(linkedAfter[0]) +
                                       "," + std::to_string(linkedAfter[1]) +
                                       "): the card slid through the ring's gap or the ring through the card");
  if (!hooked && r.moved > kMaxSettleTravel)
    throw InputError(where, field, "nothing close under it to rest on: falls " + mm(r.drop) + " (moves " + mm(r.moved) +
                                       ", more than " + mm(kMaxSettleTravel) + ")" +
                                       (robot ? " onto the robot" : touching.empty() ? "" : " onto " + *touching.begin()));
  if (robot) throw InputError(where, field, pose + "comes to lie on the robot, not on the card or the table");
  if (slowSince < 0 || d->time - slowSince < kRestFor - 1e-9) {
    char b[96];
    std::snprintf(b, sizeof b, "does not come to rest within %.1f s (%.1f mm/s at the end)", kMaxSettleTime, r.speed * 1e3);
    throw InputError(where, field, pose + b);
  }
  if (touching.empty()) throw InputError(where, field, pose + "rests on nothing (no contact with the card or the table)");
  if (r.depth > kMaxRestDepth)
    throw InputError(where, field, pose + "comes to rest " + mm(r.depth, 2) + " inside " + deepest + " (more than " +
                                       mm(kMaxRestDepth, 2) + "): physics wedged it into its support");
  return r;
}

std::vector<sim::Pose> straightLine(const sim::Pose& a, const sim::Pose& b, double step, double radius) {
  const double len = ringTravel(a, b, radius);
  const int n = std::max(1, static_cast<int>(std::ceil(len / step - 1e-9)));
  std::vector<sim::Pose> out;
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / n;
    out.push_back({a.p + t * (b.p - a.p), a.q.slerp(t, b.q).normalized()});
  }
  out.push_back(b);
  return out;
}

void findFreePose(RestingEnd& end, const RingWorld& ring, const ManipWorld& w, const std::vector<double>& robotStart,
                  const std::string& where, const std::string& field) {
  // Card frame: +y up (off the rim), then up and off the card's faces, then the faces, then sideways.
  const double s = std::sqrt(0.5);
  const Eigen::Vector3d dirs[] = {{0, 1, 0}, {0, s, s}, {0, s, -s}, {0, 0, 1}, {0, 0, -1},
                                  {s, s, 0}, {-s, s, 0}, {1, 0, 0}, {-1, 0, 0}};
  std::vector<double> q = robotStart;
  const Eigen::Vector3d up = w.cardPose().q.inverse() * Eigen::Vector3d(0, 0, 1);  // world up in the card frame
  const double depth = end.depth + kSupportDepthSlack;
  auto clear = [&](const sim::Pose& p) { return clearForPlanning(p, ring, w, q); };
  const double radius = ring.ringRadius();
  auto liftKeepsRule = [&](const sim::Pose& to) {
    for (const sim::Pose& p : straightLine(end.settled, to, kLiftStep, radius)) {
      w.setRing(q, w.cardPose() * p);
      if (!w.checkFollow(q, std::nullopt, false, depth).valid) return false;
    }
    return true;
  };
  if (searchDebug()) {
    const auto c = ring.check(end.settled);
    std::fprintf(stderr, "free pose for %s: settled %s\n", field.c_str(), c.valid ? "clear" : ring.describe(c).c_str());
    for (const Eigen::Vector3d& dir : dirs)
      for (int k = 1; k <= 80; ++k) {
        const sim::Pose p{end.settled.p + (k * kLiftStep) * dir, end.settled.q};
        const auto cc = ring.check(p);
        if (k % 10 == 0 || cc.valid) std::fprintf(stderr, "  dir %+.2f %+.2f %+.2f at %.1f mm: %s\n", dir.x(), dir.y(), dir.z(), k * kLiftStep * 1e3, cc.valid ? "clear" : ring.describe(cc).c_str());
        if (cc.valid) break;
      }
  }
  const int steps = static_cast<int>(std::lround(kMaxLift / kLiftStep));
  for (int k = 1; k <= steps; ++k)
    for (const Eigen::Vector3d& dir : dirs) {
      if (dir.dot(up) < -1e-9) continue;  // never down into what carries it
      const sim::Pose p{end.settled.p + (k * kLiftStep) * dir, end.settled.q};
      if (clear(p) && liftKeepsRule(p)) {
        end.free = p;
        end.lift = k * kLiftStep;
        end.way = straightLine(end.settled, p, kLiftStep, radius);
        return;
      }
    }
  // Where it turned as it settled (CenterHook's start turns 1.13 rad about the bridge) no
  // translation may clear it: back along the way physics took it, the first pose with the
  // clearance whose way there keeps the lift's rule.
  std::vector<sim::Pose> way{end.settled};
  double travel = 0;
  for (size_t k = end.fall.size() - 1; k-- > 0;) {
    const sim::Pose& p = end.fall[k];
    const std::vector<sim::Pose> step = straightLine(way.back(), p, kLiftStep, radius);
    bool keeps = true;
    for (size_t j = 1; j < step.size() && keeps; ++j) {
      w.setRing(q, w.cardPose() * step[j]);
      keeps = w.checkFollow(q, std::nullopt, false, depth).valid;
    }
    if (!keeps) {  // the way back goes deeper into the support than the rest pose
      if (searchDebug())
        std::fprintf(stderr, "free pose for %s: the fall, reversed, leaves the lift's rule after %.1f mm (pose %zu of %zu)\n",
                     field.c_str(), travel * 1e3, k, end.fall.size());
      break;
    }
    travel += ringTravel(p, way.back(), radius);
    way.insert(way.end(), step.begin() + 1, step.end());
    if (clear(p)) {
      end.free = p;
      end.lift = travel;
      end.way = std::move(way);
      return;
    }
  }
  // Wedged (CenterHook's start lies between the bridge and the holes' lower edges): small turns
  // about the ring's own axes, each with the translations above, nearest first (ring-point
  // travel: |dp| + radius * angle; ties in the listed order), the lift a straight line.
  struct Candidate {
    double travel;
    sim::Pose pose;
  };
  std::vector<Candidate> turned;
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  const int turns = static_cast<int>(std::lround(kMaxLiftTurn / kLiftTurnStep));
  for (int a = 1; a <= turns; ++a)
    for (const Eigen::Vector3d& axis : axes)
      for (const double sign : {1.0, -1.0}) {
        const double angle = sign * a * kLiftTurnStep;
        const Eigen::Quaterniond qt = (end.settled.q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))).normalized();
        for (int k = 0; k <= steps; ++k)
          for (const Eigen::Vector3d& dir : dirs) {
            if (dir.dot(up) < -1e-9 || (k == 0 && &dir != &dirs[0])) continue;
            turned.push_back({k * kLiftStep + radius * a * kLiftTurnStep, {end.settled.p + (k * kLiftStep) * dir, qt}});
          }
      }
  std::stable_sort(turned.begin(), turned.end(), [](const Candidate& x, const Candidate& y) { return x.travel < y.travel; });
  for (const Candidate& c : turned)
    if (clear(c.pose) && liftKeepsRule(c.pose)) {
      end.free = c.pose;
      end.lift = c.travel;
      end.way = straightLine(end.settled, c.pose, kLiftStep, radius);
      if (searchDebug())
        std::fprintf(stderr, "free pose for %s: turned %.3f rad, moved %.1f mm\n", field.c_str(),
                     sim::angleBetween(end.settled.q, c.pose.q), (c.pose.p - end.settled.p).norm() * 1e3);
      return;
    }
  throw InputError(where, field, "the ring rests where neither a translation up to " + mm(kMaxLift) +
                                     ", nor one with a turn up to " + std::to_string(kMaxLiftTurn).substr(0, 4) +
                                     " rad, nor the way back along its fall gives it the planner's clearance (0.5 mm) "
                                     "keeping to its support");
}

std::vector<sim::Pose> dropCandidates(const RestingEnd& end, const RingWorld& ring, const ManipWorld& w,
                                      const std::vector<double>& robotStart) {
  std::vector<sim::Pose> out;
  std::vector<double> q = robotStart;
  const double radius = ring.ringRadius();
  // The approach's poses above the free pose (all clear), then the fall's.
  for (size_t k = end.approach.size() - 1; k-- > 0;) {
    const sim::Pose& p = end.approach[k];
    if (!out.empty() && (p.p - out.back().p).norm() < kDropSpacing) continue;
    out.push_back(p);
  }
  for (size_t k = end.fall.size(); k-- > 0;) {
    const sim::Pose& p = end.fall[k];
    if (!out.empty() && ringTravel(p, out.back(), radius) < kDropSpacing) continue;
    if (clearForPlanning(p, ring, w, q)) out.push_back(p);
  }
  return out;
}

bool landsOnGoal(const RestingEnd& end, const sim::Pose& from, const ManipWorld& w, const std::vector<double>& robotStart,
                 RestingEnd& landed) {
  try {
    landed = settleRing(w, robotStart, from, "", "drop");
  } catch (const InputError&) {
    return false;
  }
  const double radius = w.puzzle().ring.centreRadius + w.puzzle().ring.tubeRadius;
  const double off = ringTravel(landed.settled, end.settled, radius);
  if (searchDebug())
    std::fprintf(stderr, "drop from %.1f mm above: lands %.2f mm (ring-point) from the settled goal, impact %.2f mm\n",
                 (from.p - end.settled.p).norm() * 1e3, off * 1e3, landed.impact * 1e3);
  return off <= kDropLanding && landed.impact <= kMaxDropImpact;
}

void findGoalApproach(RestingEnd& end, const RingWorld& ring, const ManipWorld& w, const std::vector<double>& robotStart) {
  end.approach = {end.free};
  const Eigen::Vector3d offset = end.free.p - end.settled.p;
  if (offset.norm() < 1e-9) return;
  const Eigen::Vector3d dir = offset.normalized();
  std::vector<double> q = robotStart;
  const int steps = static_cast<int>(std::lround(kGoalApproach / kLiftStep));
  for (int k = 1; k <= steps; ++k) {
    const sim::Pose p{end.free.p + (k * kLiftStep) * dir, end.free.q};
    if (!clearForPlanning(p, ring, w, q)) break;
    end.approach.insert(end.approach.begin(), p);
  }
  if (searchDebug())
    std::fprintf(stderr, "goal approach: %.1f mm along %+.2f %+.2f %+.2f (card frame)\n",
                 (end.approach.front().p - end.free.p).norm() * 1e3, dir.x(), dir.y(), dir.z());
}

}  // namespace tangle::planner

namespace tangle::planner {

std::string staticBodyXml(const ManipWorld& w, const std::string& body) {
  const mjModel* m = w.model();
  const int root = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (root < 0) return "";
  sim::DataPtr d = w.scratchData();
  mju_copy(d->qpos, m->qpos0, m->nq);
  mj_kinematics(m, d.get());
  std::ostringstream out;
  out.precision(17);
  for (int b : sim::subtreeBodies(m, root))
    for (int g = m->body_geomadr[b]; g >= 0 && g < m->body_geomadr[b] + m->body_geomnum[b]; ++g) {
      const char* type = m->geom_type[g] == mjGEOM_BOX ? "box" : m->geom_type[g] == mjGEOM_CAPSULE ? "capsule"
                         : m->geom_type[g] == mjGEOM_CYLINDER ? "cylinder" : m->geom_type[g] == mjGEOM_SPHERE ? "sphere" : nullptr;
      if (!type || !(m->geom_contype[g] || m->geom_conaffinity[g])) continue;
      const int nsize = m->geom_type[g] == mjGEOM_BOX ? 3 : m->geom_type[g] == mjGEOM_SPHERE ? 1 : 2;
      mjtNum q[4];
      mju_mat2Quat(q, d->geom_xmat + 9 * g);
      const mjtNum* p = d->geom_xpos + 3 * g;
      const char* gn = mj_id2name(m, mjOBJ_GEOM, g);
      const std::string name = "obstacle_support_" + (gn ? std::string(gn) : std::to_string(g));
      out << "    <body name=\"" << name << "\" pos=\"" << p[0] << " " << p[1] << " " << p[2] << "\" quat=\"" << q[0] << " "
          << q[1] << " " << q[2] << " " << q[3] << "\">\n      <geom name=\"" << name << "\" type=\"" << type << "\" size=\"";
      for (int k = 0; k < nsize; ++k) out << (k ? " " : "") << m->geom_size[3 * g + k];
      out << "\" contype=\"1\" conaffinity=\"1\"/>\n    </body>\n";
    }
  return out.str();
}

}  // namespace tangle::planner
