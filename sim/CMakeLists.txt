add_library(tangle_sim
  world.cpp
  pose.cpp
  collision.cpp
  broadphase.cpp
  partial_kinematics.cpp
  topology.cpp
  puzzle.cpp
  plan.cpp
  executor.cpp)
tangle_target_defaults(tangle_sim)
target_link_libraries(tangle_sim PUBLIC mujoco::mujoco Eigen3::Eigen Threads::Threads)
target_link_libraries(tangle_sim PUBLIC nlohmann_json::nlohmann_json)
