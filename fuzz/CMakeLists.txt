# libFuzzer targets (TANGLE_FUZZ=ON, clang only; run with scripts/fuzz.sh).
#
# The readers are compiled here from their own sources into one small library instead of linking
# tangle_planner / tangle_sim: it keeps the fuzz build to a few translation units (minutes less
# on a 2-core CI machine), and the coverage the fuzzer steers by is only the readers'. They get
# the sanitizers (TANGLE_SANITIZE) and -fsanitize=fuzzer-no-link from tangle_target_defaults.
add_library(tangle_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/planner/scenario.cpp
  ${PROJECT_SOURCE_DIR}/planner/object/roadmap.cpp
  ${PROJECT_SOURCE_DIR}/plan/vocabulary.cpp
  ${PROJECT_SOURCE_DIR}/plan/json_io.cpp
  ${PROJECT_SOURCE_DIR}/plan/plan.cpp
  ${PROJECT_SOURCE_DIR}/sim/pose.cpp)
tangle_target_defaults(tangle_fuzz_readers)
target_link_libraries(tangle_fuzz_readers PUBLIC mujoco::mujoco Eigen3::Eigen yaml-cpp
  nlohmann_json::nlohmann_json)

set(TANGLE_FUZZERS fuzz_scenario fuzz_roadmap fuzz_plan fuzz_pose)
foreach(name ${TANGLE_FUZZERS})
  add_executable(${name} ${name}.cpp)
  tangle_target_defaults(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE tangle_fuzz_readers)
endforeach()
add_custom_target(fuzzers DEPENDS ${TANGLE_FUZZERS})
