// `tangle urdf2mjcf IN.urdf OUT.xml`: converts a primitive-shape URDF into a standalone,
// includable MJCF (see modelgen/urdf2mjcf.hpp). Bad input -> InputError -> exit 2.
#include <cstdio>
#include <memory>
#include <string>

#include "apps/commands.hpp"
#include "modelgen/urdf2mjcf.hpp"

namespace tangle::apps {

void addUrdf2MjcfCommand(CLI::App& app) {
  struct Args {
    std::string in, out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "urdf2mjcf", "Convert a URDF built from primitive shapes into an MJCF (PR2 actuator tuning)");
  cmd->add_option("input", args->in, "URDF file to read")->required();
  cmd->add_option("output", args->out, "MJCF file to write (replaced atomically)")->required();
  cmd->callback([args] {
    modelgen::convertUrdfFileTo(args->in, args->out);
    std::printf("wrote %s\n", args->out.c_str());
  });
}

}  // namespace tangle::apps
