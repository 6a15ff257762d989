#include "modelgen/urdf2mjcf.hpp"

#include <mujoco/mujoco.h>
#include <tinyxml.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <utility>

#include "modelgen/urdf_chain.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::modelgen {

Urdf2MjcfOptions pr2Options() {
  Urdf2MjcfOptions o;
  o.classPrefix = "pr2";
  o.defaultArmature = 0.01;
  for (const char* s : {"r", "l"}) {
    const std::string p = s;
    for (const char* f : {"_gripper_l_finger_joint", "_gripper_r_finger_joint",
                          "_gripper_l_finger_tip_joint", "_gripper_r_finger_tip_joint"})
      o.armature[p + f] = 0.001;
  }
  // kp [N m/rad], kv [N m s/rad], effort scale. Explicit kv is kept below the explicit-damping
  // stability bound kv*dt/I < 1 at dt = 2 ms for the smallest link inertia (+ armature) it drives.
  struct Gain {
    const char* joint;
    double kp, kv, scale;
  };
  const Gain gains[] = {
      {"shoulder_pan", 2000, 100, 1},  {"shoulder_lift", 2000, 100, 3},
      {"upper_arm_roll", 1000, 10, 1}, {"elbow_flex", 1000, 30, 1},
      {"forearm_roll", 300, 5, 1},     {"wrist_flex", 300, 5, 1},
      {"wrist_roll", 300, 3, 1},
  };
  for (const char* s : {"r", "l"}) {
    const std::string p = s;
    for (const Gain& g : gains)
      o.actuators.push_back({p + "_" + g.joint + "_joint", p + "_" + g.joint, g.kp, g.kv, g.scale});
    // Finger: a stiff position servo against a force limit (the URDF effort, 1000, is "not
    // enforced"). Commanded shut on a tube it stalls at the limit: 6 N m on the driven joint is
    // ~33 N per pad (docs/physics.md: the grip that holds the ring through a plan's velocity
    // steps; 8 N per pad does not). kp 200 keeps it at the limit for any object wider than ~4 mm.
    ActuatorSpec finger{p + "_gripper_l_finger_joint", p + "_gripper", 200, 0.2, 1};
    finger.forceLimit = 6;
    o.actuators.push_back(finger);
  }
  // Fingertip pads (rubber on the real gripper): their contact parameters win over whatever
  // they touch (priority), chosen by measurement in docs/physics.md.
  o.geomClasses.push_back({"pad", "_finger_tip_pad",
                           "condim=\"6\" friction=\"1 0.01 0.001\" solref=\"0.004 1\" "
                           "solimp=\"0.99 0.999 0.001\" priority=\"1\""});
  return o;
}

namespace {

// ------------------------------------------------------------------ formatting

std::string num(double v) {
  if (std::abs(v) < 1e-15) v = 0;  // also turns -0 into 0
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

// Colours are stored as float by urdfdom: print them at float precision (0.18, not 0.180000007).
std::string colour(const urdf::Color& c) {
  char b[100];
  std::snprintf(b, sizeof b, "%.6g %.6g %.6g %.6g", static_cast<double>(c.r), static_cast<double>(c.g),
                static_cast<double>(c.b), static_cast<double>(c.a));
  return b;
}

std::string nums(std::initializer_list<double> vs) {
  std::string s;
  for (double v : vs) {
    if (!s.empty()) s += ' ';
    s += num(v);
  }
  return s;
}

std::string xmlEscape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string attr(const std::string& key, const std::string& value) {
  return " " + key + "=\"" + xmlEscape(value) + "\"";
}

// pos / quat attributes of a URDF pose (omitted when zero / identity).
std::string poseAttrs(const urdf::Pose& p) {
  std::string s;
  if (p.position.x != 0 || p.position.y != 0 || p.position.z != 0)
    s += attr("pos", nums({p.position.x, p.position.y, p.position.z}));
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  if (std::abs(q.w() - 1) > 1e-15 || q.vec().norm() > 1e-15)
    s += attr("quat", nums({q.w(), q.x(), q.y(), q.z()}));
  return s;
}

// ------------------------------------------------------------------ the tree

struct Body {
  urdf::LinkConstSharedPtr link;
  urdf::JointConstSharedPtr joint;  // null for the root
  int parent = -1;
  std::vector<int> children;                   // body indices, URDF file order
  std::vector<urdf::JointConstSharedPtr> sites;  // fixed joints to frame links
};

struct Tree {
  std::string where;
  urdf::ModelInterfaceSharedPtr model;
  std::vector<Body> bodies;                 // depth-first, file order
  std::map<std::string, int> bodyIndex;
  std::map<std::string, int> fileOrder;     // joint name -> position in the file
};

bool isFrameLink(const urdf::Link& l) {
  const bool massless = !l.inertial || l.inertial->mass <= 0;
  return l.child_joints.empty() && massless && l.visual_array.empty() && l.collision_array.empty() &&
         !l.visual && !l.collision && l.parent_joint && l.parent_joint->type == urdf::Joint::FIXED;
}

void checkGeometry(const Tree& t, const urdf::Link& l, const urdf::GeometrySharedPtr& g) {
  const std::string field = "link '" + l.name + "'";
  if (!g) throw InputError(t.where, field, "geometry without a shape");
  switch (g->type) {
    case urdf::Geometry::BOX:
    case urdf::Geometry::CYLINDER:
    case urdf::Geometry::SPHERE:
      return;
    case urdf::Geometry::MESH:
      throw InputError(t.where, field,
                       "mesh geometry is not supported (only box, cylinder and sphere)");
    default:
      throw InputError(t.where, field, "unsupported geometry type");
  }
}

void addBody(Tree& t, const urdf::LinkConstSharedPtr& link, const urdf::JointConstSharedPtr& joint,
             int parent) {
  const int id = static_cast<int>(t.bodies.size());
  t.bodies.push_back(Body{link, joint, parent, {}, {}});
  t.bodyIndex[link->name] = id;
  if (parent >= 0) t.bodies[static_cast<std::size_t>(parent)].children.push_back(id);

  for (const auto& v : link->visual_array) checkGeometry(t, *link, v->geometry);
  for (const auto& c : link->collision_array) checkGeometry(t, *link, c->geometry);

  std::vector<urdf::JointSharedPtr> kids = link->child_joints;
  std::sort(kids.begin(), kids.end(), [&](const auto& a, const auto& b) {
    return t.fileOrder.at(a->name) < t.fileOrder.at(b->name);
  });
  for (const auto& j : kids) {
    const std::string field = "joint '" + j->name + "'";
    if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR ||
        j->type == urdf::Joint::UNKNOWN)
      throw InputError(t.where, field, "unsupported joint type (floating/planar/unknown)");
    const auto child = t.model->getLink(j->child_link_name);
    if (!child) throw InputError(t.where, field, "child link not found");
    if (isFrameLink(*child)) {
      t.bodies[static_cast<std::size_t>(id)].sites.push_back(j);
      continue;
    }
    if (j->type != urdf::Joint::FIXED && j->axis.x == 0 && j->axis.y == 0 && j->axis.z == 0)
      throw InputError(t.where, field, "zero joint axis");
    addBody(t, child, j, id);
  }
}

Tree buildTree(const std::string& text, const std::string& where) {
  Tree t;
  t.where = where;
  t.model = parseUrdf(text, where);

  // urdfdom keeps joints in a std::map (sorted by name); the file order comes from TinyXML.
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (doc.Error() || !robot) throw InputError(where, "", "malformed URDF: no <robot> element");
  int k = 0;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    if (name && !t.fileOrder.count(name)) t.fileOrder[name] = k++;
  }
  for (const auto& [name, j] : t.model->joints_)
    if (!t.fileOrder.count(name)) t.fileOrder[name] = k++;

  const auto root = t.model->getRoot();
  if (!root) throw InputError(where, "", "malformed URDF: no root link");
  addBody(t, root, nullptr, -1);
  return t;
}

// ------------------------------------------------------------------ emitting

using BodyPair = std::pair<int, int>;  // (smaller index, larger index)

class Writer {
 public:
  void line(int depth, const std::string& s) {
    out_.append(static_cast<std::size_t>(2 * depth), ' ');
    out_ += s;
    out_ += '\n';
  }
  std::string str() const { return out_; }

 private:
  std::string out_;
};

double armatureOf(const Urdf2MjcfOptions& o, const std::string& joint) {
  const auto it = o.armature.find(joint);
  return it != o.armature.end() ? it->second : o.defaultArmature;
}

void emitGeom(Writer& w, int depth, const std::string& cls, const std::string& name,
              const urdf::Pose& origin, const urdf::Geometry& g, const std::string& material) {
  std::string s = "<geom" + (name.empty() ? "" : attr("name", name)) + attr("class", cls);
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      s += attr("type", "box") + attr("size", nums({b.dim.x / 2, b.dim.y / 2, b.dim.z / 2}));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      s += attr("type", "cylinder") + attr("size", nums({c.radius, c.length / 2}));
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(g);
      s += attr("type", "sphere") + attr("size", num(sp.radius));
      break;
    }
    default:
      break;  // rejected in checkGeometry
  }
  s += poseAttrs(origin);
  if (!material.empty()) s += attr("material", material);
  w.line(depth, s + "/>");
}

void emitBody(Writer& w, const Tree& t, const Urdf2MjcfOptions& o, int id, int depth,
              std::set<std::string>& geomNames) {
  const Body& b = t.bodies[static_cast<std::size_t>(id)];
  const urdf::Link& l = *b.link;
  std::string open = "<body" + attr("name", l.name);
  if (b.joint) open += poseAttrs(b.joint->parent_to_joint_origin_transform);
  if (b.parent < 0) open += attr("childclass", o.classPrefix);
  w.line(depth, open + ">");
  const int d = depth + 1;

  if (l.inertial && l.inertial->mass > 0) {
    const urdf::Inertial& in = *l.inertial;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const auto& r = in.origin.rotation;
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
    I = R * I * R.transpose();  // into link axes, so no inertial quat is needed
    std::string s = "<inertial";
    s += attr("pos", nums({in.origin.position.x, in.origin.position.y, in.origin.position.z}));
    s += attr("mass", num(in.mass));
    s += attr("fullinertia", nums({I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}));
    w.line(d, s + "/>");
  }

  if (b.joint && b.joint->type != urdf::Joint::FIXED) {
    const urdf::Joint& j = *b.joint;
    std::string s = "<joint" + attr("name", j.name);
    s += attr("type", j.type == urdf::Joint::PRISMATIC ? "slide" : "hinge");
    s += attr("axis", nums({j.axis.x, j.axis.y, j.axis.z}));
    if (j.type != urdf::Joint::CONTINUOUS) {
      requireJointLimits(j, t.where);
      s += attr("range", nums({j.limits->lower, j.limits->upper}));
    }
    if (j.dynamics && j.dynamics->damping > 0) s += attr("damping", num(j.dynamics->damping));
    if (j.dynamics && j.dynamics->friction > 0) s += attr("frictionloss", num(j.dynamics->friction));
    const double arm = armatureOf(o, j.name);
    if (arm > 0) s += attr("armature", num(arm));
    w.line(d, s + "/>");
  }

  const auto uniqueName = [&](std::string n) {
    if (!geomNames.insert(n).second)
      throw InputError(t.where, "link '" + l.name + "'", "duplicate collision name '" + n + "'");
    return n;
  };
  const std::size_t nc = l.collision_array.size();
  for (std::size_t i = 0; i < nc; ++i) {
    const auto& c = *l.collision_array[i];
    std::string n = !c.name.empty() ? c.name
                    : nc == 1       ? l.name + "_collision"
                                    : l.name + "_collision" + std::to_string(i);
    std::string cls = o.classPrefix + "_collision";
    for (const GeomClassSpec& gc : o.geomClasses)
      if (n.size() >= gc.suffix.size() && n.compare(n.size() - gc.suffix.size(), gc.suffix.size(), gc.suffix) == 0) {
        cls = o.classPrefix + "_" + gc.name;
        break;
      }
    emitGeom(w, d, cls, uniqueName(n), c.origin, *c.geometry, "");
  }
  for (const auto& v : l.visual_array) {
    std::string material;
    if (v->material && !v->material->name.empty()) material = v->material->name;
    else if (!v->material_name.empty()) material = v->material_name;
    emitGeom(w, d, o.classPrefix + "_visual", "", v->origin, *v->geometry, material);
  }
  for (const auto& sj : b.sites) {
    w.line(d, "<site" + attr("name", sj->child_link_name) +
                  poseAttrs(sj->parent_to_joint_origin_transform) + attr("size", num(o.siteSize)) +
                  "/>");
  }
  for (int c : b.children) emitBody(w, t, o, c, d, geomNames);
  w.line(depth, "</body>");
}

struct Mimic {
  std::string joint, master;
  double multiplier, offset;
};

std::vector<Mimic> mimics(const Tree& t) {
  std::vector<Mimic> out;
  for (const Body& b : t.bodies) {
    if (!b.joint || !b.joint->mimic) continue;
    const auto& m = *b.joint->mimic;
    const auto master = t.model->getJoint(m.joint_name);
    const std::string field = "joint '" + b.joint->name + "'";
    if (!master) throw InputError(t.where, field, "mimics unknown joint '" + m.joint_name + "'");
    if (master->type == urdf::Joint::FIXED || b.joint->type == urdf::Joint::FIXED)
      throw InputError(t.where, field, "mimic between fixed joints");
    if (master->mimic) throw InputError(t.where, field, "mimics a joint that is itself a mimic");
    if (!t.bodyIndex.count(master->child_link_name))
      throw InputError(t.where, field, "mimicked joint has no body");
    out.push_back({b.joint->name, master->name, m.multiplier, m.offset});
  }
  return out;
}

std::string emit(const Tree& t, const Urdf2MjcfOptions& o, const std::vector<BodyPair>* excludes) {
  Writer w;
  const std::string& P = o.classPrefix;
  w.line(0, "<!-- Generated by `tangle urdf2mjcf` from the URDF " +
                std::filesystem::path(t.where).filename().string() +
                ". Do not edit: change the URDF and regenerate. -->");
  w.line(0, "<mujoco" + attr("model", t.model->getName()) + ">");
  w.line(1, "<compiler angle=\"radian\" autolimits=\"true\"/>");
  if (!excludes) {
    // Internal first pass only: report every body pair so the overlap test sees all of them.
    w.line(1, "<option><flag filterparent=\"disable\"/></option>");
    w.line(1, "<size nconmax=\"5000\"/>");
  }
  w.line(1, "<default>");
  w.line(2, "<default" + attr("class", P) + ">");
  w.line(3, "<site group=\"2\" rgba=\"1 0.5 0 0.8\"/>");
  w.line(3, "<default" + attr("class", P + "_collision") + ">");
  w.line(4,
         "<geom group=\"3\" contype=\"1\" conaffinity=\"1\" condim=\"4\" "
         "friction=\"1 0.01 0.0001\" solref=\"0.01 1\" solimp=\"0.95 0.99 0.001\" "
         "rgba=\"0.4 0.6 0.9 0.25\"/>");
  for (const GeomClassSpec& gc : o.geomClasses) {
    w.line(4, "<default" + attr("class", P + "_" + gc.name) + ">");
    w.line(5, "<geom " + gc.attributes + "/>");
    w.line(4, "</default>");
  }
  w.line(3, "</default>");
  w.line(3, "<default" + attr("class", P + "_visual") + ">");
  w.line(4, "<geom group=\"1\" contype=\"0\" conaffinity=\"0\" density=\"0\"/>");
  w.line(3, "</default>");
  w.line(2, "</default>");
  w.line(1, "</default>");

  // Materials actually used by visuals, by name (std::map order = deterministic).
  std::map<std::string, urdf::Color> materials;
  for (const Body& b : t.bodies)
    for (const auto& v : b.link->visual_array) {
      std::string name = v->material ? v->material->name : v->material_name;
      if (name.empty()) continue;
      urdf::MaterialSharedPtr m = t.model->getMaterial(name);
      if (!m) m = v->material;
      if (m) materials.emplace(name, m->color);
    }
  if (!materials.empty()) {
    w.line(1, "<asset>");
    for (const auto& [name, c] : materials)
      w.line(2, "<material" + attr("name", name) + attr("rgba", colour(c)) + "/>");
    w.line(1, "</asset>");
  }

  w.line(1, "<worldbody>");
  std::set<std::string> geomNames;
  emitBody(w, t, o, 0, 2, geomNames);
  w.line(1, "</worldbody>");

  if (excludes && !excludes->empty()) {
    w.line(1, "<contact>");
    for (const auto& [a, b] : *excludes)
      w.line(2, "<exclude" + attr("body1", t.bodies[static_cast<std::size_t>(a)].link->name) +
                    attr("body2", t.bodies[static_cast<std::size_t>(b)].link->name) + "/>");
    w.line(1, "</contact>");
  }

  const auto ms = mimics(t);
  if (!ms.empty()) {
    w.line(1, "<equality>");
    for (const Mimic& m : ms)
      w.line(2, "<joint" + attr("name", m.joint + "_mimic") + attr("joint1", m.joint) +
                    attr("joint2", m.master) +
                    attr("polycoef", nums({m.offset, m.multiplier, 0, 0, 0})) +
                    " solref=\"0.005 1\" solimp=\"0.95 0.99 0.001\"/>");
    w.line(1, "</equality>");
  }

  std::vector<std::string> acts;
  for (const ActuatorSpec& a : o.actuators) {
    const auto j = t.model->getJoint(a.joint);
    if (!j || j->type == urdf::Joint::FIXED || !t.bodyIndex.count(j->child_link_name)) continue;
    std::string s = "<general" + attr("name", a.name) + attr("joint", a.joint);
    if (j->type == urdf::Joint::CONTINUOUS || !j->limits) {
      s += attr("ctrllimited", "false");
    } else {
      s += attr("ctrllimited", "true") + attr("ctrlrange", nums({j->limits->lower, j->limits->upper}));
    }
    const double effort = a.forceLimit > 0 ? a.forceLimit : j->limits ? j->limits->effort * a.effortScale : 0;
    if (effort > 0) s += attr("forcelimited", "true") + attr("forcerange", nums({-effort, effort}));
    else s += attr("forcelimited", "false");
    s += attr("biastype", "affine") + attr("gainprm", num(a.kp)) +
         attr("biasprm", nums({0, -a.kp, -a.kv}));
    acts.push_back(s + "/>");
  }
  if (!acts.empty()) {
    w.line(1, "<actuator>");
    for (const auto& s : acts) w.line(2, s);
    w.line(1, "</actuator>");
  }
  w.line(0, "</mujoco>");
  return w.str();
}

// ------------------------------------------------------------------ contact excludes

// Body pairs whose geoms penetrate at qpos0, found by compiling `xml` with MuJoCo in memory.
std::set<BodyPair> overlappingPairs(const Tree& t, const std::string& xml) {
  sim::installMujocoHandlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* fname = "urdf2mjcf_pass1.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(xml.size())) != 0)
    throw MujocoError("urdf2mjcf: could not create the in-memory file");
  const int fi = mj_findFileVFS(vfs.get(), fname);
  std::memcpy(vfs->filedata[fi], xml.data(), xml.size());
  char err[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(fname, vfs.get(), err, sizeof err);
  } catch (const MujocoError& e) {
    mj_deleteVFS(vfs.get());
    throw InputError(t.where, "", std::string("MuJoCo rejects the converted model: ") + e.what());
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError(t.where, "", std::string("MuJoCo rejects the converted model: ") + err);
  sim::ModelPtr model(m);
  sim::DataPtr data = sim::makeData(m);
  mj_kinematics(m, data.get());
  mj_collision(m, data.get());

  std::set<BodyPair> out;
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& c = data->contact[i];
    if (c.dist >= 0) continue;
    const char* n1 = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[c.geom1]);
    const char* n2 = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[c.geom2]);
    if (!n1 || !n2) continue;
    const auto a = t.bodyIndex.find(n1), b = t.bodyIndex.find(n2);
    if (a == t.bodyIndex.end() || b == t.bodyIndex.end() || a->second == b->second) continue;
    out.insert({std::min(a->second, b->second), std::max(a->second, b->second)});
  }
  return out;
}

// True if the tree path between bodies a and b carries one degree of freedom: only fixed joints,
// plus joints that are all the same joint or mimic the same master.
bool singleDofPath(const Tree& t, int a, int b) {
  std::set<std::string> families;
  const auto family = [&](const urdf::Joint& j) {
    return j.mimic ? j.mimic->joint_name : j.name;
  };
  // Depth of each body, then climb the deeper one until they meet.
  const auto depth = [&](int i) {
    int d = 0;
    while (t.bodies[static_cast<std::size_t>(i)].parent >= 0) {
      i = t.bodies[static_cast<std::size_t>(i)].parent;
      ++d;
    }
    return d;
  };
  int da = depth(a), db = depth(b);
  const auto climb = [&](int& i, int& d) {
    const Body& body = t.bodies[static_cast<std::size_t>(i)];
    if (body.joint && body.joint->type != urdf::Joint::FIXED) families.insert(family(*body.joint));
    i = body.parent;
    --d;
  };
  while (da > db) climb(a, da);
  while (db > da) climb(b, db);
  while (a != b) {
    climb(a, da);
    climb(b, db);
  }
  return families.size() <= 1;
}

std::vector<BodyPair> contactExcludes(const Tree& t, const std::string& pass1) {
  std::vector<BodyPair> out;
  std::set<BodyPair> seen;
  for (std::size_t i = 0; i < t.bodies.size(); ++i)
    for (int c : t.bodies[i].children) {
      const BodyPair p{static_cast<int>(i), c};
      out.push_back(p);
      seen.insert(p);
    }
  for (const BodyPair& p : overlappingPairs(t, pass1))  // std::set: sorted by body order
    if (!seen.count(p) && singleDofPath(t, p.first, p.second)) {
      out.push_back(p);
      seen.insert(p);
    }
  return out;
}

}  // namespace

std::string urdfToMjcf(const std::string& urdfText, const std::string& where,
                       const Urdf2MjcfOptions& options) {
  const Tree t = buildTree(urdfText, where);
  const std::string pass1 = emit(t, options, nullptr);
  const std::vector<BodyPair> excludes = contactExcludes(t, pass1);
  return emit(t, options, &excludes);
}

std::string convertUrdfFile(const std::string& urdfPath, const Urdf2MjcfOptions& options) {
  return urdfToMjcf(readTextFile(urdfPath), urdfPath, options);
}

void convertUrdfFileTo(const std::string& urdfPath, const std::string& mjcfPath,
                       const Urdf2MjcfOptions& options) {
  namespace fs = std::filesystem;
  const std::string xml = convertUrdfFile(urdfPath, options);
  const fs::path out(mjcfPath);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(mjcfPath, "", "output directory does not exist");
  const fs::path tmp =
      dir / ("." + out.filename().string() + ".tmp" + std::to_string(static_cast<long>(getpid())));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(mjcfPath, "", "cannot write " + tmp.string());
    f.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    f.close();
    if (!f) {
      fs::remove(tmp, ec);
      throw InputError(mjcfPath, "", "write failed");
    }
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(mjcfPath, "", "cannot replace the file: " + ec.message());
  }
}

}  // namespace tangle::modelgen
