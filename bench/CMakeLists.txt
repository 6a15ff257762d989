add_executable(bench_collision bench_collision.cpp)
tangle_target_defaults(bench_collision)
target_link_libraries(bench_collision PRIVATE tangle_sim benchmark::benchmark)

add_executable(bench_ring bench_ring.cpp)
tangle_target_defaults(bench_ring)
target_link_libraries(bench_ring PRIVATE tangle_object CLI11::CLI11)

# tangle-bench's parts: the campaign (scenarios, run list), the run list's child processes
# (runner), statistics, the writers of its outputs (which work the same on results read back from
# results.json), merging shards, and the campaign as a Slurm job array.
add_library(tangle_bench_lib
  text.cpp
  results.cpp
  machine.cpp
  runner.cpp
  stats.cpp
  writers.cpp
  campaign.cpp
  merge.cpp
  slurm_campaign.cpp)
tangle_target_defaults(tangle_bench_lib)
target_include_directories(tangle_bench_lib SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(tangle_bench_lib PUBLIC tangle_plan tangle_sim tangle_scenario tangle_bench_slurm nlohmann_json::nlohmann_json)

# tangle-bench: Table I, one `tangle solve` child process per run (needs tangle and bench_ring
# next to it in build/bin; bench/plot_times.py draws the box plots).
add_executable(tangle_bench tangle_bench.cpp)
set_target_properties(tangle_bench PROPERTIES OUTPUT_NAME tangle-bench)
tangle_target_defaults(tangle_bench)
target_include_directories(tangle_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(tangle_bench PRIVATE tangle_bench_lib tangle_scenario CLI11::CLI11)
add_dependencies(tangle_bench tangle bench_ring)

# bench_replan: replanning after seeded slips and card pushes, in physics (docs/robustness.md).
add_executable(bench_replan bench_replan.cpp)
tangle_target_defaults(bench_replan)
target_include_directories(bench_replan SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(bench_replan PRIVATE tangle_manipulation tangle_exec CLI11::CLI11 nlohmann_json::nlohmann_json)

# bench_grasp_physics: the finger-pad/tube contact model, friction grasps and supports measured on
# the real scene (docs/physics.md).
add_executable(bench_grasp_physics bench_grasp_physics.cpp)
tangle_target_defaults(bench_grasp_physics)
target_include_directories(bench_grasp_physics SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(bench_grasp_physics PRIVATE tangle_planner tangle_exec CLI11::CLI11 nlohmann_json::nlohmann_json)

# bench/slurm: job arrays for tangle-bench on Slurm (shards, sbatch script, submit, wait,
# resubmit; docs/cluster.md). Knows nothing of the benchmark's results.
add_library(tangle_bench_slurm STATIC slurm.cpp)
tangle_target_defaults(tangle_bench_slurm)
target_link_libraries(tangle_bench_slurm PUBLIC tangle_sim)  # InputError (sim/error.hpp)

# bench_slurm: the fixed overhead of the Slurm path (submit -> all tasks done; docs/cluster.md).
add_executable(bench_slurm bench_slurm.cpp)
tangle_target_defaults(bench_slurm)
target_link_libraries(bench_slurm PRIVATE tangle_bench_slurm CLI11::CLI11)
