#pragma once
// URDF -> MJCF conversion for robots built from primitive shapes (box, cylinder, sphere).
//
// The output is one standalone MJCF file that MuJoCo 2.2 loads on its own and that a scene can
// <include>: compiler settings, default classes under a parent class "pr2" (configurable), assets
// (materials), the body tree, position actuators, mimic equalities and contact excludes. It has no
// <option>, <visual>, lights, floor or keyframes: the including scene owns those.
//
// Rules (see models/pr2/README.md for the why):
//  * body = URDF link (same name), joint = URDF joint (same name); fixed joints give a child body
//    without a joint (no fusing), except a massless leaf link without geometry, which becomes a
//    <site> on its parent body at the joint pose.
//  * revolute -> hinge with range, continuous -> hinge without range, prismatic -> slide.
//    floating / planar joints and mesh geometry are rejected with InputError.
//  * every <collision> -> geom class <prefix>_collision, every <visual> -> geom class
//    <prefix>_visual (material from the URDF material).
//  * <mimic> -> <equality><joint polycoef="offset multiplier 0 0 0">.
//  * contact excludes: every parent-child link pair; plus every pair whose collision geoms
//    penetrate at q = 0 and whose connecting tree path carries a single degree of freedom (only
//    fixed joints plus one joint and the joints that mimic it). The overlap test runs the
//    converted model through MuJoCo (mj_kinematics + mj_collision) in memory.
//  * output order follows the URDF: children in file order of their <joint> elements; numbers
//    printed with %.12g; no timestamps, so the same URDF gives the same bytes.
#include <map>
#include <string>
#include <vector>

namespace tangle::modelgen {

// A position servo on one joint: force = kp (ctrl - q) - kv qdot, clamped to +-effort*effortScale.
struct ActuatorSpec {
  std::string joint;      // URDF joint name; the spec is skipped when the URDF has no such joint
  std::string name;       // actuator name
  double kp = 0;
  double kv = 0;
  double effortScale = 1;  // forcerange = +-(URDF effort * effortScale) ...
  double forceLimit = 0;   // ... unless > 0: forcerange = +-forceLimit
};

// Collision geoms whose name ends with `suffix` get a default class of their own,
// <prefix>_<name>, nested in <prefix>_collision, with extra geom attributes (e.g. contact
// parameters of gripper pads).
struct GeomClassSpec {
  std::string name;
  std::string suffix;
  std::string attributes;  // MJCF geom attributes, e.g. condim="6" priority="1"
};

struct Urdf2MjcfOptions {
  std::string classPrefix = "pr2";          // parent default class; children <prefix>_collision/_visual
  double defaultArmature = 0.01;             // armature for every non-fixed joint ...
  std::map<std::string, double> armature;    // ... unless listed here by joint name
  std::vector<ActuatorSpec> actuators;       // in output order
  std::vector<GeomClassSpec> geomClasses;    // the first whose suffix matches a collision name wins
  double siteSize = 0.006;                   // radius of the sites made from frame links
};

// The options used for models/pr2/pr2.xml (gains, armature, effort scaling; README documents them).
Urdf2MjcfOptions pr2Options();

// Converts URDF text; `where` names the source in error messages. Throws InputError.
std::string urdfToMjcf(const std::string& urdfText, const std::string& where,
                       const Urdf2MjcfOptions& options = pr2Options());

// Reads a URDF file and returns the MJCF text. Throws InputError(path, ...) on any bad input.
std::string convertUrdfFile(const std::string& urdfPath,
                            const Urdf2MjcfOptions& options = pr2Options());

// Converts urdfPath and writes the MJCF to mjcfPath atomically (temp file + rename).
void convertUrdfFileTo(const std::string& urdfPath, const std::string& mjcfPath,
                       const Urdf2MjcfOptions& options = pr2Options());

}  // namespace tangle::modelgen
