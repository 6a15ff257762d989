add_executable(tangle
  tangle.cpp
  cmd_urdf2mjcf.cpp
  cmd_snapshot.cpp
  cmd_check.cpp
  cmd_roadmap.cpp
  cmd_ring.cpp
  cmd_render.cpp
  cmd_solve.cpp
  cmd_instances.cpp)
tangle_target_defaults(tangle)
target_include_directories(tangle SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(tangle PRIVATE tangle_manipulation tangle_object tangle_exec tangle_modelgen tangle_render CLI11::CLI11
  nlohmann_json::nlohmann_json)
