#pragma once
// RAII owners for mjModel / mjData, and the one place MuJoCo's error hooks are installed.
#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace tangle::sim {

// Makes mju_error throw tangle::MujocoError and routes mju_warning to stderr. Idempotent;
// called by every loader, so no tool can forget it.
void installMujocoHandlers();

// While one lives, MuJoCo's "contact buffer full" warning is not printed by this thread: for
// callers that report the overflow themselves (CollisionChecker throws ContactBufferFull, and
// `tangle check` turns that into one line naming the model file). Other warnings still print.
class QuietContactFullWarning {
 public:
  QuietContactFullWarning();
  ~QuietContactFullWarning();
  QuietContactFullWarning(const QuietContactFullWarning&) = delete;
  QuietContactFullWarning& operator=(const QuietContactFullWarning&) = delete;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads an MJCF (or URDF) file; throws InputError(path, "", MuJoCo's message) on failure.
ModelPtr loadModel(const std::string& path);
// Loads `basePath` with extra static bodies appended to its worldbody (`worldbodyXml`, MJCF
// body elements). MuJoCo resolves includes relative to the main file only, so the base file's
// folder is copied to a private temporary folder beside a small wrapper; errors name `where`.
ModelPtr loadModelWithExtras(const std::string& basePath, const std::string& worldbodyXml,
                             const std::string& where);
// An exact copy (mj_copyModel): for users that change a compiled model (move the card, switch
// welds) without compiling it again.
ModelPtr copyModel(const mjModel* m);
DataPtr makeData(const mjModel* m);

// Name lookups that throw InputError(model, "<kind> '<name>'", "not found").
int requireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& where);

// Path of a committed file under the source tree (models/, scenarios/, ...).
std::string sourcePath(const std::string& relative);

}  // namespace tangle::sim
