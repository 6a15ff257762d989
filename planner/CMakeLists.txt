# Level 1: the ring's roadmap planner (planner/object). Level 2 (grasp, arm, manipulation) joins it.
add_library(tangle_planner
  scenario.cpp
  object/roadmap.cpp
  object/ring_world.cpp
  object/ring_space.cpp
  object/ring_planner.cpp
  object/ring_query.cpp
  object/ring_problem.cpp
  object/baselines.cpp
  object/card_layout.cpp
  object/chord_pose.cpp
  object/hook_sampler.cpp
  object/auto_roadmap.cpp
  arm/arm_chain.cpp
  arm/robot.cpp
  grasp/grasp_set.cpp
  grasp/ik.cpp
  grasp/follower.cpp
  arm/arm_planner.cpp
  manipulation/manip_world.cpp
  manipulation/two_level.cpp
  manipulation/replan.cpp)
tangle_target_defaults(tangle_planner)
# Only OMPL's own dir: its config also lists /usr/include, which breaks -isystem include_next.
target_include_directories(tangle_planner SYSTEM PUBLIC ${OMPL_INCLUDE_DIR})
target_link_libraries(tangle_planner PUBLIC tangle_sim ${OMPL_LIBRARIES} yaml-cpp)
