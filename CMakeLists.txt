cmake_minimum_required(VERSION 3.24)  # $<LINK_LIBRARY:WHOLE_ARCHIVE> (Debian 12: 3.25)
project(tangle VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TANGLE_WERROR "Treat warnings in our code as errors" OFF)
set(TANGLE_WARNINGS -Wall -Wextra -Wpedantic)
if(TANGLE_WERROR)
  list(APPEND TANGLE_WARNINGS -Werror)
endif()

# Sanitizers for OUR targets only (docs/robustness.md, scripts/sanitize.sh): e.g.
# -DTANGLE_SANITIZE=address,undefined. Use with RelWithDebInfo (-O2 -g) for readable reports.
set(TANGLE_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for our targets (empty: none)")
# libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh). Our libraries then also get
# -fsanitize=fuzzer-no-link so the fuzzer sees coverage inside the readers.
option(TANGLE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
set(TANGLE_SANITIZE_FLAGS "")
set(TANGLE_SANITIZE_WARNINGS "")
if(TANGLE_SANITIZE)
  set(TANGLE_SANITIZE_FLAGS -fsanitize=${TANGLE_SANITIZE} -fno-omit-frame-pointer
                            -fno-sanitize-recover=undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow warnings misfire inside libstdc++ at -O2 with the sanitizers' instrumentation,
    # not in our code: -Wrestrict when a short literal is assigned to a std::string (GCC PR
    # 105329, char_traits.h) and -Wmaybe-uninitialized in std::function inside std::regex
    # (std_function.h, from apps/cmd_render.cpp). The normal -O3 build keeps both.
    set(TANGLE_SANITIZE_WARNINGS -Wno-restrict -Wno-maybe-uninitialized)
  endif()
endif()
set(TANGLE_FUZZ_FLAGS "")
if(TANGLE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TANGLE_FUZZ=ON needs clang (e.g. CXX=clang++-14); got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(TANGLE_FUZZ_FLAGS -fsanitize=fuzzer-no-link)
endif()

# Every dependency is a Debian 12 package (scripts/install-deps.sh).
find_package(mujoco REQUIRED)
find_package(ompl REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Paths baked into binaries so tools and tests find the committed models from any directory.
set(TANGLE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

function(tangle_target_defaults target)
  target_compile_options(${target} PRIVATE ${TANGLE_WARNINGS})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE TANGLE_SOURCE_DIR="${TANGLE_SOURCE_DIR}")
  if(TANGLE_SANITIZE_FLAGS OR TANGLE_FUZZ_FLAGS)
    target_compile_options(${target} PRIVATE ${TANGLE_SANITIZE_FLAGS} ${TANGLE_SANITIZE_WARNINGS}
                                             ${TANGLE_FUZZ_FLAGS})
    # Link options are used by executables (static libraries ignore them).
    target_link_options(${target} PRIVATE ${TANGLE_SANITIZE_FLAGS})
  endif()
endfunction()

add_subdirectory(sim)
add_subdirectory(plan)
add_subdirectory(exec)
add_subdirectory(modelgen)
add_subdirectory(planner)
add_subdirectory(render)
add_subdirectory(apps)
add_subdirectory(bench)

# Layers the build enforces (docs/architecture.md): every library is linked whole (each of its
# objects, used or not) into an empty program with nothing but its declared dependencies, so a
# call into a library it does not depend on (a back-edge) is an undefined reference here.
set(TANGLE_LIBRARIES tangle_sim tangle_plan tangle_exec tangle_modelgen tangle_scenario tangle_object
  tangle_robot tangle_grasp tangle_world tangle_motion tangle_manipulation tangle_render tangle_bench_lib)
file(WRITE ${CMAKE_BINARY_DIR}/layer_check.cpp "int main() { return 0; }\n")
foreach(lib ${TANGLE_LIBRARIES})
  add_executable(layer_check_${lib} ${CMAKE_BINARY_DIR}/layer_check.cpp)
  tangle_target_defaults(layer_check_${lib})
  target_link_libraries(layer_check_${lib} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${lib}>")
  set_target_properties(layer_check_${lib} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/layer_check)
endforeach()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(TANGLE_FUZZ)
  add_subdirectory(fuzz)
endif()
