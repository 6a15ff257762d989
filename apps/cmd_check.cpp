// `tangle check MODEL.xml`: loads a model and reports what a planner would trip over:
// sizes, the puzzle's named parts, and every penetrating contact at each keyframe.
#include <cstdio>

#include "apps/commands.hpp"
#include "apps/model_input.hpp"
#include "sim/collision.hpp"
#include "sim/error.hpp"
#include "sim/puzzle.hpp"
#include "sim/world.hpp"

namespace tangle::apps {
namespace {

int runCheck(const std::string& path) {
  sim::ModelPtr m = loadModelInput(path);  // a URDF is validated with urdfdom first
  std::printf("%s: nq %d, nv %d, nbody %d, ngeom %d, nu %d, nkey %d\n", path.c_str(), m->nq, m->nv,
              m->nbody, m->ngeom, m->nu, m->nkey);
  sim::DataPtr d = sim::makeData(m.get());
  const bool hasPuzzle = mj_name2id(m.get(), mjOBJ_BODY, "ring") >= 0;
  sim::Puzzle puzzle;
  if (hasPuzzle) {
    puzzle = sim::Puzzle::find(m.get(), path);
    std::printf("ring: %d capsules, centre-line radius %.1f mm, tube radius %.1f mm\n",
                puzzle.ring.segments, puzzle.ring.centreRadius * 1e3, puzzle.ring.tubeRadius * 1e3);
  }
  sim::CollisionChecker checker(m.get());
  // An overflow is reported below as one line naming the file, not as MuJoCo's warning too.
  const sim::QuietContactFullWarning quiet;
  int bad = 0;
  const int nstates = std::max(1, m->nkey);
  for (int k = 0; k < nstates; ++k) {
    if (m->nkey > 0)
      mj_resetDataKeyframe(m.get(), d.get(), k);
    else
      mj_resetData(m.get(), d.get());
    mj_kinematics(m.get(), d.get());
    const char* keyName = m->nkey > 0 ? mj_id2name(m.get(), mjOBJ_KEY, k) : nullptr;
    const std::string label = m->nkey > 0 ? "key '" + std::string(keyName ? keyName : "?") + "'" : "qpos0";
    sim::CheckResult r;
    try {
      r = checker.check(std::span<const double>(d->qpos, static_cast<size_t>(m->nq)));
    } catch (const ContactBufferFull& e) {
      throw InputError(path, "size/nconmax",
                       "contact buffer full at " + label + " (room for " +
                           std::to_string(e.capacity()) + " contacts): raise <size nconmax>");
    }
    std::printf("%s: %s", label.c_str(), checker.describe(r).c_str());
    if (hasPuzzle) {
      const auto link = puzzle.linking(m.get(), puzzle.ringPose({d->qpos, static_cast<size_t>(m->nq)}));
      std::printf("; ring links hole_a %+d, hole_b %+d", link[0], link[1]);
    }
    std::printf("\n");
    if (!r.valid) ++bad;
  }
  return bad == 0 ? 0 : 1;
}

}  // namespace

void addCheckCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "load a model, report its parts and contacts at each keyframe");
  auto path = std::make_shared<std::string>();
  cmd->add_option("model", *path, "MJCF (or URDF) file")->required();
  cmd->callback([path] {
    const int rc = runCheck(*path);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tangle::apps
