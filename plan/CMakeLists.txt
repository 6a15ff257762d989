# The plan and report vocabulary and files (plan.json, report.json): what the planner writes,
# the executor plays and the benchmark reads.
add_library(tangle_plan
  vocabulary.cpp
  json_io.cpp
  plan.cpp
  report.cpp)
tangle_target_defaults(tangle_plan)
target_link_libraries(tangle_plan PUBLIC tangle_sim nlohmann_json::nlohmann_json)
