# MuJoCo world, collision checking, poses, the puzzle's parts and topology: the bottom layer.
add_library(tangle_sim
  world.cpp
  pose.cpp
  collision.cpp
  broadphase.cpp
  partial_kinematics.cpp
  topology.cpp
  puzzle.cpp)
tangle_target_defaults(tangle_sim)
target_link_libraries(tangle_sim PUBLIC mujoco::mujoco Eigen3::Eigen Threads::Threads)
