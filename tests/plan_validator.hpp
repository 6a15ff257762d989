#pragma once
// Test-side plan validator: replays DIR/plan.json on DIR/scene.xml with raw MuJoCo calls and
// checks what docs/plan-format.md promises. It shares no code with the planner (only MuJoCo,
// Eigen and nlohmann-json), so a planner bug cannot hide behind its own checks.
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace plancheck {

struct Report {
  bool ok = true;
  std::vector<std::string> problems;
  int samples = 0, checked = 0;
  double worstPenetration = 0, worstGripDrift = 0;
  int linkA = 0, linkB = 0, startLinkA = 0, startLinkB = 0;
  void fail(const std::string& s) {
    ok = false;
    if (problems.size() < 12) problems.push_back(s);
  }
  std::string summary() const {
    std::ostringstream o;
    for (const auto& p : problems) o << "  - " << p << "\n";
    return o.str();
  }
};

namespace detail {

inline Eigen::Quaterniond quat(const nlohmann::json& a) {
  return Eigen::Quaterniond(a[3].get<double>(), a[4].get<double>(), a[5].get<double>(), a[6].get<double>()).normalized();
}
inline Eigen::Vector3d pos(const nlohmann::json& a) {
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}
inline double angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2 * std::acos(std::min(1.0, std::abs(a.dot(b))));
}
inline bool inSubtree(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return false;
}

// Signed crossings of the ring's centre circle (radius R, in the ring body's xy plane) through
// a box site's rectangle (its x/y half-sizes), counted on a 2000-gon.
inline int linking(const mjData* d, const mjModel* m, int ringBody, double R, int site) {
  Eigen::Matrix3d Rs, Rr;
  for (int i = 0; i < 9; ++i) Rs(i / 3, i % 3) = d->site_xmat[9 * site + i];
  for (int i = 0; i < 9; ++i) Rr(i / 3, i % 3) = d->xmat[9 * ringBody + i];
  const Eigen::Vector3d ps(d->site_xpos + 3 * site), pr(d->xpos + 3 * ringBody);
  int link = 0;
  const int n = 2000;
  auto pt = [&](int k) {
    const double t = 2 * M_PI * k / n;
    return Eigen::Vector3d(Rs.transpose() * (pr + Rr * Eigen::Vector3d(R * std::cos(t), R * std::sin(t), 0) - ps));
  };
  Eigen::Vector3d a = pt(0);
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d b = pt(k % n);
    if ((a.z() < 0) != (b.z() < 0)) {
      const Eigen::Vector3d x = a + (a.z() / (a.z() - b.z())) * (b - a);
      if (std::abs(x.x()) <= m->site_size[3 * site] && std::abs(x.y()) <= m->site_size[3 * site + 1])
        link += b.z() > a.z() ? 1 : -1;
    }
    a = b;
  }
  return link;
}

}  // namespace detail

// `expectLink` returns true if the start/goal linking numbers fit the problem.
template <class TopologyFn>
Report validate(const std::string& dir, TopologyFn expectLink, double tolerance = 0.0005) {
  using nlohmann::json;
  Report r;
  json plan;
  try {
    std::ifstream f(dir + "/plan.json");
    plan = json::parse(f);
  } catch (const std::exception& e) {
    r.fail(std::string("plan.json unreadable: ") + e.what());
    return r;
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML((dir + "/" + plan.at("model").get<std::string>()).c_str(), nullptr, err, sizeof err);
  if (!m) {
    r.fail(std::string("scene.xml does not load: ") + err);
    return r;
  }
  mjData* d = mj_makeData(m);
  const int ringBody = mj_name2id(m, mjOBJ_BODY, "ring");
  const int ringJoint = m->body_jntadr[ringBody];
  const int ringAdr = m->jnt_qposadr[ringJoint];
  const int palm[2] = {mj_name2id(m, mjOBJ_BODY, "r_gripper_palm_link"), mj_name2id(m, mjOBJ_BODY, "l_gripper_palm_link")};
  const int tool[2] = {mj_name2id(m, mjOBJ_SITE, "r_gripper_tool_frame"), mj_name2id(m, mjOBJ_SITE, "l_gripper_tool_frame")};
  const int holes[2] = {mj_name2id(m, mjOBJ_SITE, "hole_a"), mj_name2id(m, mjOBJ_SITE, "hole_b")};
  const int home = mj_name2id(m, mjOBJ_KEY, "home");
  // Ring centre-line radius from its capsule end points.
  double R = 0;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == ringBody && m->geom_type[g] == mjGEOM_CAPSULE) {
      Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1], m->geom_quat[4 * g + 2], m->geom_quat[4 * g + 3]);
      R = (Eigen::Vector3d(m->geom_pos + 3 * g) + q * Eigen::Vector3d(0, 0, m->geom_size[3 * g + 1])).norm();
    }
  std::vector<int> adr;
  for (const auto& name : plan.at("joints")) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name.get<std::string>().c_str());
    if (j < 0) {
      r.fail("unknown joint " + name.get<std::string>());
      mj_deleteData(d);
      mj_deleteModel(m);
      return r;
    }
    adr.push_back(m->jnt_qposadr[j]);
  }
  const auto& S = plan.at("samples");
  r.samples = static_cast<int>(S.size());
  if (S.size() < 2) r.fail("fewer than two samples");

  auto setSample = [&](const json& s, double t, const json* next) {
    mju_copy(d->qpos, m->key_qpos + home * m->nq, m->nq);
    for (size_t k = 0; k < adr.size(); ++k) {
      double v = s["q"][k].get<double>();
      if (next) v += t * ((*next)["q"][k].get<double>() - v);
      d->qpos[adr[k]] = v;
    }
    Eigen::Vector3d p = detail::pos(s["ring"]);
    Eigen::Quaterniond q = detail::quat(s["ring"]);
    if (next) {
      p += t * (detail::pos((*next)["ring"]) - p);
      q = q.slerp(t, detail::quat((*next)["ring"]));
    }
    for (int i = 0; i < 3; ++i) d->qpos[ringAdr + i] = p[i];
    d->qpos[ringAdr + 3] = q.w(), d->qpos[ringAdr + 4] = q.x(), d->qpos[ringAdr + 5] = q.y(), d->qpos[ringAdr + 6] = q.z();
    mj_kinematics(m, d);
    mj_collision(m, d);
  };
  auto holds = [](const std::string& h, int side) { return h == "both" || h == (side == 0 ? "right" : "left"); };
  // Support contacts (a resting end's lift / set-down): in those sample ranges the ring may touch
  // the named support body (and its subtree) up to the declared depth, which may be at most 1 mm
  // and only at a resting end, at the start (lift) or the end (set-down) of the plan.
  struct SupportRange {
    int from, to, body;
    double depth;
  };
  std::vector<SupportRange> supports;
  if (plan.contains("support_contacts")) {
    for (const auto& c : plan["support_contacts"]) {
      const std::string seg = c.at("segment"), name = c.at("support");
      const int from = c.at("from"), to = c.at("to");
      const double depth = c.at("max_depth_m");
      const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
      const bool lift = seg == "lift";
      const int last = static_cast<int>(plan.at("samples").size()) - 1;
      if (body < 0) r.fail("support_contacts: no body '" + name + "'");
      if (!lift && seg != "drop") r.fail("support_contacts: unknown segment " + seg);
      if (plan.at(lift ? "start_support" : "goal_support") != "resting") r.fail("support_contacts: " + seg + " at a fixture end");
      if ((lift && from != 0) || (!lift && (from != last || to != last)) || from > to) r.fail("support_contacts: " + seg + " is not at its end of the plan");
      if (!(depth >= 0 && depth <= 0.001)) r.fail("support_contacts: " + seg + " allows " + std::to_string(depth * 1e3) + " mm");
      if (body >= 0 && lift) supports.push_back({from, to, body, depth});  // a drop allows no contact
    }
  }
  auto supportAllows = [&](size_t i, bool midpoint, int b1, int b2, double depth) {
    const int other = b1 == ringBody ? b2 : b2 == ringBody ? b1 : -1;
    if (other < 0) return false;
    for (const auto& sr : supports)
      if (static_cast<int>(i) >= sr.from && static_cast<int>(i) + (midpoint ? 1 : 0) <= sr.to &&
          detail::inSubtree(m, other, sr.body) && depth <= sr.depth)
        return true;
    return false;
  };
  bool midpointCheck = false;
  auto checkContacts = [&](const std::string& holder, size_t i, const char* what) {
    ++r.checked;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.dist >= -tolerance) continue;
      const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
      bool allowed = false;
      for (int side = 0; side < 2; ++side)
        if (holds(holder, side) && ((b1 == ringBody && detail::inSubtree(m, b2, palm[side])) ||
                                    (b2 == ringBody && detail::inSubtree(m, b1, palm[side]))))
          allowed = true;
      if (allowed || supportAllows(i, midpointCheck, b1, b2, -con.dist)) continue;
      r.worstPenetration = std::max(r.worstPenetration, -con.dist);
      std::ostringstream o;
      o << what << " " << i << ": " << mj_id2name(m, mjOBJ_GEOM, con.geom1) << " vs "
        << mj_id2name(m, mjOBJ_GEOM, con.geom2) << " " << -con.dist * 1e3 << " mm deep";
      r.fail(o.str());
    }
  };

  const Eigen::Vector3d startP = detail::pos(plan["start_ring"]), goalP = detail::pos(plan["goal_ring"]);
  const Eigen::Quaterniond startQ = detail::quat(plan["start_ring"]), goalQ = detail::quat(plan["goal_ring"]);
  bool grasped = false, released = false;
  // Ring pose in each holding tool frame at the start of its hold.
  bool holding[2] = {false, false};
  Eigen::Vector3d relP[2];
  Eigen::Quaterniond relQ[2];
  double lastT = -1;
  for (size_t i = 0; i < S.size(); ++i) {
    const json& s = S[i];
    const std::string holder = s["holder"];
    if (s["t"].get<double>() < lastT) r.fail("time goes backwards at sample " + std::to_string(i));
    lastT = s["t"].get<double>();
    setSample(s, 0, nullptr);
    midpointCheck = false;
    checkContacts(holder, i, "sample");
    // Joint limits.
    for (size_t k = 0; k < adr.size(); ++k) {
      const int j = plan["joints"][k].is_string() ? mj_name2id(m, mjOBJ_JOINT, plan["joints"][k].get<std::string>().c_str()) : -1;
      if (j >= 0 && m->jnt_limited[j] &&
          (d->qpos[adr[k]] < m->jnt_range[2 * j] - 1e-9 || d->qpos[adr[k]] > m->jnt_range[2 * j + 1] + 1e-9))
        r.fail("joint " + plan["joints"][k].get<std::string>() + " out of range at sample " + std::to_string(i));
    }
    // Support: "none" only before the first grasp (ring at start) or after the last release (at goal).
    const Eigen::Vector3d rp = detail::pos(s["ring"]);
    const Eigen::Quaterniond rq = detail::quat(s["ring"]);
    if (holder == "none") {
      const bool atStart = (rp - startP).norm() < 1e-6 && detail::angle(rq, startQ) < 1e-6;
      const bool atGoal = (rp - goalP).norm() < 1e-6 && detail::angle(rq, goalQ) < 1e-6;
      if (!(atStart && !grasped) && !(atGoal && grasped)) r.fail("ring unsupported at sample " + std::to_string(i));
      if (grasped) released = true;
    } else {
      grasped = true;
      if (released) r.fail("ring grasped again after the final release at sample " + std::to_string(i));
    }
    // Rigid in the holding gripper(s).
    for (int side = 0; side < 2; ++side) {
      if (!holds(holder, side)) {
        holding[side] = false;
        continue;
      }
      Eigen::Matrix3d Rt;
      for (int k = 0; k < 9; ++k) Rt(k / 3, k % 3) = d->site_xmat[9 * tool[side] + k];
      const Eigen::Quaterniond qt(Rt);
      const Eigen::Vector3d pt(d->site_xpos + 3 * tool[side]);
      const Eigen::Vector3d p = qt.conjugate() * (rp - pt);
      const Eigen::Quaterniond q = qt.conjugate() * rq;
      if (!holding[side]) {
        holding[side] = true;
        relP[side] = p;
        relQ[side] = q;
      } else {
        const double drift = (p - relP[side]).norm() + R * detail::angle(q, relQ[side]);
        r.worstGripDrift = std::max(r.worstGripDrift, drift);
        if (drift > 0.002) r.fail("ring slips in the " + std::string(side ? "left" : "right") + " gripper at sample " + std::to_string(i));
      }
    }
    if (i + 1 < S.size()) {
      // Spacing promised by the format, then the midpoint.
      const json& n = S[i + 1];
      double dq = 0;
      for (size_t k = 0; k < adr.size(); ++k) dq = std::max(dq, std::abs(n["q"][k].get<double>() - s["q"][k].get<double>()));
      if (dq > 0.02 + 1e-9) r.fail("joint step " + std::to_string(dq) + " rad at sample " + std::to_string(i));
      const double dp = (detail::pos(n["ring"]) - rp).norm(), da = detail::angle(detail::quat(n["ring"]), rq);
      if (dp > 0.002 + 1e-9 || da > 0.02 + 1e-9) r.fail("ring step too large at sample " + std::to_string(i));
      // Midpoint: a gripper may touch the ring if it holds at either end (closing on it or
      // opening off it passes through contact).
      std::string mid = "none";
      const std::string nh = n["holder"];
      const bool hr = holds(holder, 0) || holds(nh, 0), hl = holds(holder, 1) || holds(nh, 1);
      mid = hr && hl ? "both" : hr ? "right" : hl ? "left" : "none";
      setSample(s, 0.5, &n);
      midpointCheck = true;
      checkContacts(mid, i, "midpoint");
    }
  }
  const json& first = S.front();
  const json& last = S.back();
  if ((detail::pos(first["ring"]) - startP).norm() > 1e-6 || detail::angle(detail::quat(first["ring"]), startQ) > 1e-6)
    r.fail("first sample is not the start");
  if ((detail::pos(last["ring"]) - goalP).norm() > 1e-6 || detail::angle(detail::quat(last["ring"]), goalQ) > 1e-6)
    r.fail("last sample is not the goal");
  if (!grasped) r.fail("the ring is never grasped");
  if (last["holder"] != "none") r.fail("the ring is still held at the end");
  setSample(first, 0, nullptr);
  r.startLinkA = detail::linking(d, m, ringBody, R, holes[0]);
  r.startLinkB = detail::linking(d, m, ringBody, R, holes[1]);
  setSample(last, 0, nullptr);
  r.linkA = detail::linking(d, m, ringBody, R, holes[0]);
  r.linkB = detail::linking(d, m, ringBody, R, holes[1]);
  if (!expectLink(r.startLinkA, r.startLinkB, r.linkA, r.linkB)) r.fail("goal topology is not what the problem asks");
  mj_deleteData(d);
  mj_deleteModel(m);
  return r;
}

}  // namespace plancheck
