# Physics playback of a plan: the step loop and its parts (servos, grasp/support constraints,
# disturbances, replanning, measurements and verdict).
add_library(tangle_exec
  scene.cpp
  servos.cpp
  constraints.cpp
  disturbance.cpp
  replanning.cpp
  measurements.cpp
  result_json.cpp
  executor.cpp)
tangle_target_defaults(tangle_exec)
target_link_libraries(tangle_exec PUBLIC tangle_plan tangle_sim)
