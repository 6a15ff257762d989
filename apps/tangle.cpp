// `tangle`: the command-line front end. Exit codes: 0 success, 1 the task failed (e.g. no plan),
// 2 bad input (one line naming the file and the field), 3 internal error.
#include <cstdio>
#include <exception>

#include "apps/commands.hpp"
#include "sim/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tangle: two-level manipulation planning for the ring-and-card puzzle"};
  app.require_subcommand(1);
  tangle::apps::addUrdf2MjcfCommand(app);
  tangle::apps::addSnapshotCommand(app);
  tangle::apps::addCheckCommand(app);
  tangle::apps::addRoadmapCommand(app);
  tangle::apps::addRingCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {  // a subcommand's own verdict (e.g. 1 = task failed)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tangle: command line: %s\n", e.what());
    return 2;
  } catch (const tangle::InputError& e) {
    std::fprintf(stderr, "tangle: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tangle: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
