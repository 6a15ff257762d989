find_package(GTest REQUIRED)
include(GoogleTest)

# The single-node Slurm of ctest -L cluster (scripts/slurm-local.sh): one folder per build tree,
# short (munged's socket path) and fixed, so a cluster left by a killed run is found and cleared.
# Exit code 77 (not root, no slurm-wlm) marks start/stop skipped; the tests then skip themselves.
string(MD5 TANGLE_BUILD_HASH "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${TANGLE_BUILD_HASH}" 0 10 TANGLE_BUILD_HASH)
set(TANGLE_SLURM_TEST_DIR "/tmp/tangle-slurm-${TANGLE_BUILD_HASH}")
add_test(NAME cluster.start COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh start ${TANGLE_SLURM_TEST_DIR})
add_test(NAME cluster.stop COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh stop ${TANGLE_SLURM_TEST_DIR})
set_tests_properties(cluster.start PROPERTIES FIXTURES_SETUP slurm_cluster LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 180)
set_tests_properties(cluster.stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 180)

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
  if(name STREQUAL "test_slurm" OR name STREQUAL "test_cluster")
    target_link_libraries(${name} PRIVATE tangle_bench_slurm)
  endif()
  # ctest -L regression: the CI-sized success-rate and physics gates; ctest -L bench: tangle-bench.
  set(label unit)
  if(name STREQUAL "test_regression" OR name STREQUAL "test_physics" OR name STREQUAL "test_level1_regression"
     OR name STREQUAL "test_instances_regression")
    set(label regression)
  elseif(name STREQUAL "test_bench")
    set(label bench)
  endif()
  if(name STREQUAL "test_cluster")
    # ctest -L cluster: bench/slurm on a real single-node Slurm, started and stopped below.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cluster
      FIXTURES_REQUIRED slurm_cluster ENVIRONMENT "TANGLE_SLURM_DIR=${TANGLE_SLURM_TEST_DIR}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
  endif()
endforeach()

# The include graph against the CMake target graph (scripts/layers.py configures a scratch tree);
# the link side is the layer_check_* programs of the top-level CMakeLists.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layers.IncludesFollowTheTargetGraph
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/layers.py check --cmake ${CMAKE_COMMAND})
set_tests_properties(Layers.IncludesFollowTheTargetGraph PROPERTIES LABELS unit TIMEOUT 300)

# The validator as a command for measurement scripts (scripts/support_sweep.py); not a test.
add_executable(plan_check plan_check.cpp)
tangle_target_defaults(plan_check)
target_link_libraries(plan_check PRIVATE mujoco::mujoco Eigen3::Eigen nlohmann_json::nlohmann_json)
