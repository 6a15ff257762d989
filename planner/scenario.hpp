#pragma once
// A planning problem as a YAML file (format: docs/scenario-format.md).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plan/vocabulary.hpp"
#include "sim/pose.hpp"

namespace tangle::planner {

enum class Problem { TakeOut, FlipReinsert, ChangeHole, CenterHook };
std::string problemName(Problem p);

using plan::GraspSet;
using plan::Support;  // how the ring is held when no gripper holds it

struct Obstacle {
  std::string name;
  enum class Kind { Box, Capsule } kind = Kind::Box;
  sim::Pose pose;              // in `frame`
  bool inCardFrame = false;    // frame: card (default world)
  std::vector<double> size;    // box: 3 half-sizes; capsule: radius, half-length
};

struct Scenario {
  std::string path;            // the file it was read from
  std::string name;
  Problem problem = Problem::TakeOut;
  std::string description;
  std::string sceneModel;      // robot scene (absolute path)
  std::string objectModel;     // object-only world (absolute path)
  std::string roadmap;         // roadmap file (absolute path)
  sim::Pose cardPose;          // world
  bool hasCardPose = false;    // false: the model's own placement
  sim::Pose ringStart, ringGoal;  // card frame
  Support startSupport = Support::Fixture, goalSupport = Support::Fixture;
  double resolution = 0.001;   // m of ring-point travel per collision check
  double timeLimit = 30;       // s, whole solve
  // planning.grasps; unset: Faces when an end rests on a real support, else Paper (graspSetFor).
  std::optional<GraspSet> graspSet;
  std::vector<Obstacle> obstacles;
  std::string camera;          // scene camera for videos; empty: the renderer's default
};

// A support word: `real` (= `resting`: the ring lies on the card or the table by contact) or
// `fixture` (the paper's: held where it is). Else InputError(where, field, ...).
Support parseSupport(const std::string& word, const std::string& where, const std::string& field);
// A command line's `--support WORD` (both ends) or `START,GOAL`: the start's and the goal's support.
std::pair<Support, Support> parseSupportPair(const std::string& spec, const std::string& where, const std::string& field);

// The grasp set a solve of `s` uses: the scenario's, else Faces for a resting end (the ring lies
// against its support on one face), else the paper's.
GraspSet graspSetFor(const Scenario& s);

// Reads and checks a scenario; every problem is InputError(path, field, reason).
Scenario loadScenario(const std::string& path);

// "x,y,z,qw,qx,qy,qz" or "x,y,z" optionally followed by ":" and rotations about the frame's
// axes in degrees, composed left to right, e.g. "-0.08,0.08,0:y90z180".
sim::Pose parsePoseSpec(const std::string& spec, const std::string& where, const std::string& field);

// The obstacles as MJCF static bodies (for sim::loadModelWithExtras), placed in the world with
// the card at `cardWorld`. Names: obstacle_<name>.
std::string obstacleXml(const Scenario& s, const sim::Pose& cardWorld);

}  // namespace tangle::planner
