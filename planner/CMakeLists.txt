# The planner on floors, one library each; a floor links only those below it, and every library
# is also linked whole on its own (tangle_layer_check below), so a call against the order fails
# to link:
#   tangle_scenario     scenario.*, scene_models.*: the problem file and its compiled models
#   tangle_object       object/: level 1, the ring alone (roadmap, queries, baselines)
#   tangle_robot        robot/: the PR2's arms, their kinematic chains, IK
#   tangle_grasp        grasp/: the grasp set
#   tangle_world        world/: the level-2 world (scene, robot, grasps, collision checks)
#   tangle_motion       motion/: arm motions (RRTConnect, tool lines) and the IK follower
#   tangle_manipulation manipulation/: the two-level search, plan output, replanning
# tangle_planner is all of them, for the tools on top.
add_library(tangle_scenario
  scenario.cpp
  scene_models.cpp)
target_link_libraries(tangle_scenario PUBLIC tangle_plan tangle_sim PRIVATE yaml-cpp)

# Level 1's files are one target whatever they are called: planner/object grows by whole files.
file(GLOB TANGLE_OBJECT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/object/*.cpp)
add_library(tangle_object ${TANGLE_OBJECT_SOURCES})
target_link_libraries(tangle_object PUBLIC tangle_scenario tangle_sim ${OMPL_LIBRARIES} PRIVATE yaml-cpp)

add_library(tangle_robot
  robot/arm_chain.cpp
  robot/robot.cpp
  robot/ik.cpp)
target_link_libraries(tangle_robot PUBLIC tangle_plan tangle_sim)

add_library(tangle_grasp grasp/grasp_set.cpp)
target_link_libraries(tangle_grasp PUBLIC tangle_robot tangle_sim)

add_library(tangle_world world/manip_world.cpp)
target_link_libraries(tangle_world PUBLIC tangle_grasp tangle_robot tangle_scenario tangle_sim)

add_library(tangle_motion
  motion/arm_planner.cpp
  motion/follower.cpp)
target_link_libraries(tangle_motion PUBLIC tangle_world tangle_robot tangle_plan ${OMPL_LIBRARIES})

add_library(tangle_manipulation
  manipulation/solve_context.cpp
  manipulation/track.cpp
  manipulation/search.cpp
  manipulation/moves.cpp
  manipulation/two_level.cpp
  manipulation/replan.cpp
  manipulation/supports.cpp)
target_link_libraries(tangle_manipulation PUBLIC tangle_motion tangle_world tangle_object tangle_scenario
  tangle_exec tangle_plan ${OMPL_LIBRARIES})

foreach(floor tangle_scenario tangle_object tangle_robot tangle_grasp tangle_world tangle_motion
              tangle_manipulation)
  tangle_target_defaults(${floor})
  # Only OMPL's own dir: its config also lists /usr/include, which breaks -isystem include_next.
  target_include_directories(${floor} SYSTEM PUBLIC ${OMPL_INCLUDE_DIR})
endforeach()

add_library(tangle_planner INTERFACE)
target_link_libraries(tangle_planner INTERFACE tangle_manipulation tangle_motion tangle_world tangle_grasp
  tangle_robot tangle_object tangle_scenario)
