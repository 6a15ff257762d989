// `plan_check DIR FAMILY [--tolerance M]`: the test-side validator (tests/plan_validator.hpp, no
// planner code) on DIR/plan.json, for measurement scripts (scripts/support_sweep.py). FAMILY
// (takeout, changehole, flipreinsert, centerhook) names the start/goal linking the plan must
// have. Prints one JSON object (ok, problems, samples, worst penetration and grip drift, linking
// numbers); exit 0 when the plan passes, 1 when it does not, 2 on bad arguments.
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/plan_validator.hpp"
#include "tests/test_util.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 5 && std::string(argv[3]) == "--tolerance")) {
    std::fprintf(stderr, "usage: plan_check DIR FAMILY [--tolerance M]\n");
    return 2;
  }
  const std::string dir = argv[1], family = argv[2];
  if (family != "takeout" && family != "changehole" && family != "flipreinsert" && family != "centerhook") {
    std::fprintf(stderr, "plan_check: FAMILY: unknown family '%s' (takeout, changehole, flipreinsert, centerhook)\n",
                 family.c_str());
    return 2;
  }
  char* end = nullptr;
  const double tolerance = argc == 5 ? std::strtod(argv[4], &end) : 0.0;
  if (argc == 5 && (end == argv[4] || *end || !(tolerance >= 0))) {
    std::fprintf(stderr, "plan_check: --tolerance: '%s' is not a length in metres >= 0\n", argv[4]);
    return 2;
  }
  const plancheck::Report r = plancheck::validate(
      dir, [&](int a0, int b0, int a1, int b1) { return testutil::topologyOf(family, a0, b0, a1, b1); }, tolerance);
  const nlohmann::json out = {{"ok", r.ok},
                              {"problems", r.problems},
                              {"samples", r.samples},
                              {"checked", r.checked},
                              {"worst_penetration_m", r.worstPenetration},
                              {"worst_grip_drift_m", r.worstGripDrift},
                              {"start_link", {r.startLinkA, r.startLinkB}},
                              {"goal_link", {r.linkA, r.linkB}}};
  std::printf("%s\n", out.dump().c_str());
  return r.ok ? 0 : 1;
}
