#include "modelgen/urdf_chain.hpp"

#include <console_bridge/console.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "sim/error.hpp"

namespace tangle::modelgen {
namespace {

// Collects urdfdom's console_bridge messages instead of printing them.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && firstError.empty()) firstError = text;
  }
  std::string firstError;
};

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

std::string readTextFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return ss.str();
}

urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& text, const std::string& where) {
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string reason = !thrown.empty() ? thrown : handler.firstError;
    if (reason.empty()) reason = "urdfdom could not parse the URDF";
    throw InputError(where, "", "malformed URDF: " + oneLine(reason));
  }
  return model;
}

urdf::ModelInterfaceSharedPtr loadUrdfFile(const std::string& path) {
  return parseUrdf(readTextFile(path), path);
}

void requireJointLimits(const urdf::Joint& j, const std::string& where) {
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::PRISMATIC) return;
  if (!j.limits) throw InputError(where, "joint '" + j.name + "'", "missing <limit>");
  if (!(j.limits->lower <= j.limits->upper))
    throw InputError(where, "joint '" + j.name + "'", "lower limit above upper limit");
}

UrdfChain::UrdfChain(const urdf::ModelInterface& model, const std::string& base,
                     const std::string& tip, const std::string& where) {
  build(model, base, tip, where);
}

UrdfChain::UrdfChain(const std::string& urdfPath, const std::string& base, const std::string& tip) {
  const auto model = loadUrdfFile(urdfPath);
  build(*model, base, tip, urdfPath);
}

void UrdfChain::build(const urdf::ModelInterface& model, const std::string& base,
                      const std::string& tip, const std::string& where) {
  if (!model.getLink(base)) throw InputError(where, "link '" + base + "'", "not found");
  if (!model.getLink(tip)) throw InputError(where, "link '" + tip + "'", "not found");

  // Walk up from the tip to the base, then reverse.
  std::vector<urdf::JointConstSharedPtr> path;
  std::string link = tip;
  while (link != base) {
    const auto l = model.getLink(link);
    if (!l->parent_joint)
      throw InputError(where, "link '" + base + "'", "is not an ancestor of '" + tip + "'");
    path.push_back(l->parent_joint);
    link = l->parent_joint->parent_link_name;
  }
  std::reverse(path.begin(), path.end());

  for (const auto& j : path) {
    Joint out;
    const auto& p = j->parent_to_joint_origin_transform;
    out.origin = Eigen::Isometry3d::Identity();
    out.origin.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    out.origin.linear() =
        Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
            .normalized()
            .toRotationMatrix();
    out.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
    out.lower = -std::numeric_limits<double>::infinity();
    out.upper = std::numeric_limits<double>::infinity();
    switch (j->type) {
      case urdf::Joint::FIXED:
        out.type = Type::Fixed;
        break;
      case urdf::Joint::REVOLUTE:
        out.type = Type::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = Type::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = Type::Prismatic;
        break;
      default:
        throw InputError(where, "joint '" + j->name + "'",
                         "unsupported joint type in a chain (floating/planar)");
    }
    if (out.type != Type::Fixed) {
      if (j->mimic) throw InputError(where, "joint '" + j->name + "'", "mimic joints are not supported in a chain");
      if (out.axis.norm() < 1e-12) throw InputError(where, "joint '" + j->name + "'", "zero axis");
      out.axis.normalize();
      if (out.type != Type::Continuous && j->limits) {
        out.lower = j->limits->lower;
        out.upper = j->limits->upper;
      }
      moving_.push_back(joints_.size());
      names_.push_back(j->name);
    }
    joints_.push_back(out);
  }
}

Eigen::Isometry3d UrdfChain::tipPose(const Eigen::VectorXd& q) const {
  if (static_cast<std::size_t>(q.size()) != names_.size())
    throw std::invalid_argument("UrdfChain::tipPose: expected " + std::to_string(names_.size()) +
                                " joint values, got " + std::to_string(q.size()));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::size_t k = 0;
  for (const Joint& j : joints_) {
    T = T * j.origin;
    switch (j.type) {
      case Type::Fixed:
        break;
      case Type::Revolute:
      case Type::Continuous:
        T.rotate(Eigen::AngleAxisd(q[static_cast<Eigen::Index>(k++)], j.axis));
        break;
      case Type::Prismatic:
        T.translate(j.axis * q[static_cast<Eigen::Index>(k++)]);
        break;
    }
  }
  return T;
}

}  // namespace tangle::modelgen
