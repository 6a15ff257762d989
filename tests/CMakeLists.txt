find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tests/test_*.cpp; each links every library (the test decides what it uses).
file(GLOB TANGLE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${TANGLE_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  tangle_target_defaults(${name})
  target_compile_definitions(${name} PRIVATE
    TANGLE_BINARY="$<TARGET_FILE:tangle>" TANGLE_BUILD_DIR="${CMAKE_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE tangle_sim tangle_plan tangle_exec tangle_planner tangle_modelgen
    tangle_render tangle_bench_lib nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(${name} tangle)
  # ctest -L regression: the CI-sized success-rate and physics gates; ctest -L bench: tangle-bench.
  set(label unit)
  if(name STREQUAL "test_regression" OR name STREQUAL "test_physics")
    set(label regression)
  elseif(name STREQUAL "test_bench")
    set(label bench)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endforeach()

# The include graph against the CMake target graph (scripts/layers.py configures a scratch tree);
# the link side is the layer_check_* programs of the top-level CMakeLists.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layers.IncludesFollowTheTargetGraph
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/layers.py check --cmake ${CMAKE_COMMAND})
set_tests_properties(Layers.IncludesFollowTheTargetGraph PROPERTIES LABELS unit TIMEOUT 300)
