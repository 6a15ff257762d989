// `tangle`: the command-line front end. Exit codes: 0 success, 1 the task failed (e.g. no plan),
// 2 bad input (one line naming the file and the field), 3 internal error.
#include <cstdio>
#include <exception>
#include <string>

#include <ompl/util/Console.h>

#include "apps/commands.hpp"
#include "sim/error.hpp"

namespace {

// Last line of defence for "one line on stderr": no message may carry a line break out.
int fail(int code, const char* prefix, const char* what) {
  std::string msg = what;
  for (char& c : msg)
    if (c == '\n' || c == '\r') c = ' ';
  while (!msg.empty() && msg.back() == ' ') msg.pop_back();
  std::fprintf(stderr, "tangle: %s%s\n", prefix, msg.c_str());
  return code;
}

// CLI11 reports a mistyped subcommand only as "A subcommand is required": name it instead.
std::string unknownSubcommand(const CLI::App& app, int argc, char** argv) {
  const CLI::App* cur = &app;
  for (int i = 1; i < argc && cur->get_require_subcommand_min() > 0; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";  // an option (e.g. --help): CLI11's business
    const auto match = cur->get_subcommands([&](const CLI::App* sub) { return sub->check_name(word); });
    if (match.empty()) {
      std::string names;
      for (const CLI::App* sub : cur->get_subcommands([](const CLI::App*) { return true; }))
        names += (names.empty() ? "" : ", ") + sub->get_name();
      return "unknown subcommand '" + word + "' (expected one of " + names + ")";
    }
    cur = match.front();
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL's per-plan Info lines drown our output
  CLI::App app{"tangle: two-level manipulation planning for the ring-and-card puzzle"};
  app.require_subcommand(1);
  tangle::apps::addUrdf2MjcfCommand(app);
  tangle::apps::addSnapshotCommand(app);
  tangle::apps::addCheckCommand(app);
  tangle::apps::addRoadmapCommand(app);
  tangle::apps::addRingCommand(app);
  tangle::apps::addRenderCommands(app);
  tangle::apps::addSolveCommand(app);
  tangle::apps::addInstancesCommand(app);
  if (const std::string bad = unknownSubcommand(app, argc, argv); !bad.empty())
    return fail(2, "command line: ", bad.c_str());
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {  // a subcommand's own verdict (e.g. 1 = task failed)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    return fail(2, "command line: ", e.what());
  } catch (const tangle::InputError& e) {
    return fail(2, "", e.what());
  } catch (const std::exception& e) {
    return fail(3, "internal error: ", e.what());
  } catch (...) {
    return fail(3, "internal error: ", "unknown exception");
  }
  return 0;
}
