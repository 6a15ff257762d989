#pragma once
// URDF loading (urdfdom, errors as InputError) and an independent forward-kinematics walk of a
// URDF chain with Eigen. The walk exists to cross-check the MJCF that urdf2mjcf produces: it uses
// nothing from MuJoCo and nothing from the converter.
#include <Eigen/Geometry>
#include <string>
#include <urdf_model/model.h>
#include <urdf_world/types.h>
#include <vector>

namespace tangle::modelgen {

// Reads a whole text file; InputError(path, "", reason) if it cannot.
std::string readTextFile(const std::string& path);

// Parses URDF text with urdfdom. urdfdom's console output is captured, not printed: on failure
// the first error it reported becomes the InputError reason (where = `where`).
urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& text, const std::string& where);
urdf::ModelInterfaceSharedPtr loadUrdfFile(const std::string& path);

// A revolute or prismatic joint needs <limit> with lower <= upper (urdf2mjcf writes it as the
// joint's range); InputError(where, "joint 'NAME'", reason) otherwise. Other types pass.
void requireJointLimits(const urdf::Joint& j, const std::string& where);

class UrdfChain {
 public:
  // The chain from `base` to `tip` (base must be an ancestor of tip, or equal to it).
  // Movable joints (revolute, continuous, prismatic) are the chain's coordinates, in order from
  // base to tip; fixed joints only contribute their origin. Mimic joints are not supported in a
  // chain (InputError). `where` names the model in error messages.
  UrdfChain(const urdf::ModelInterface& model, const std::string& base, const std::string& tip,
            const std::string& where = "urdf");
  UrdfChain(const std::string& urdfPath, const std::string& base, const std::string& tip);

  const std::vector<std::string>& jointNames() const { return names_; }
  std::size_t dofs() const { return names_.size(); }
  // Joint limits; continuous joints report -inf/+inf and continuous(i) = true.
  double lower(std::size_t i) const { return joints_[moving_[i]].lower; }
  double upper(std::size_t i) const { return joints_[moving_[i]].upper; }
  bool continuous(std::size_t i) const { return joints_[moving_[i]].type == Type::Continuous; }

  // Pose of the tip link frame in the base link frame. q.size() must equal dofs().
  Eigen::Isometry3d tipPose(const Eigen::VectorXd& q) const;

 private:
  enum class Type { Fixed, Revolute, Continuous, Prismatic };
  struct Joint {
    Type type;
    Eigen::Isometry3d origin;  // parent link frame -> joint (= child link) frame at q = 0
    Eigen::Vector3d axis;
    double lower, upper;
  };
  void build(const urdf::ModelInterface& model, const std::string& base, const std::string& tip,
             const std::string& where);

  std::vector<Joint> joints_;      // base -> tip, fixed ones included
  std::vector<std::size_t> moving_;  // indices of movable joints in joints_
  std::vector<std::string> names_;
};

}  // namespace tangle::modelgen
