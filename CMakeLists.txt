cmake_minimum_required(VERSION 3.20)
project(silt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SILT_USE_DOUBLE "Use double instead of float for particle data" OFF)
option(SILT_NATIVE "Optimise for this machine's CPU (-march=native); OFF gives a portable build" ON)
option(SILT_PYTHON "Build the Python module (pybind11, for Debian's /usr/bin/python3) into build/python" ON)
option(SILT_BUILD_TESTS "Build the test suite" ON)
option(SILT_BUILD_BENCHMARKS "Build the Google Benchmark micro benchmarks" ON)
option(SILT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize_tests.sh)" OFF)
if(SILT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SILT_FUZZ)
  # Coverage instrumentation for every object, so the fuzzer sees into the parsers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library is linked into the Python module, a shared object: every object is position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# -march=native is this build's own choice, for its own targets; nothing that
# links silt inherits it (SILT_NATIVE=OFF: portable).
if(SILT_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)

find_package(Git QUIET)
set(SILT_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE SILT_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT SILT_GIT_REVISION)
    set(SILT_GIT_REVISION "unknown")
  endif()
endif()
configure_file(src/silt/version.h.in ${CMAKE_BINARY_DIR}/generated/silt/version.h @ONLY)

add_library(silt_core STATIC
  src/silt/core/neighbour_grid.cpp
  src/silt/core/ply.cpp
  src/silt/fluid/density.cpp
  src/silt/fluid/tait.cpp
  src/silt/fluid/non_pressure_forces.cpp
  src/silt/fluid/wcsph.cpp
  src/silt/fluid/dfsph.cpp
  src/silt/fluid/pressure_solver.cpp
  src/silt/fluid/hydrostatic_start.cpp
  src/silt/fluid/xsph.cpp
  src/silt/fluid/viscosity_solver.cpp
  src/silt/fluid/implicit_viscosity.cpp
  src/silt/boundary/boundary_particles.cpp
  src/silt/boundary/mesh.cpp
  src/silt/boundary/sampling.cpp
  src/silt/boundary/wall_friction.cpp
  src/silt/boundary/stickiness.cpp
  src/silt/boundary/wall_guard.cpp
  src/silt/boundary/wall_repulsion.cpp
  src/silt/granular/friction.cpp
  src/silt/granular/plastic_stress.cpp
  src/silt/granular/rigid_clusters.cpp
  src/silt/porous/darcy.cpp
  src/silt/porous/drag.cpp
  src/silt/porous/pore_pressure.cpp
  src/silt/porous/absorption.cpp
  src/silt/porous/emission.cpp
  src/silt/scene/scene.cpp
  src/silt/scene/scene_parser.cpp
  src/silt/scene/scene_schema.cpp
  src/silt/scene/fill.cpp
  src/silt/scene/memory_estimate.cpp
  src/silt/scene/emitters.cpp
  src/silt/sim/build_world.cpp
  src/silt/sim/step.cpp
  src/silt/sim/stages.cpp
  src/silt/sim/settle.cpp
  src/silt/sim/domain.cpp
  src/silt/sim/run.cpp
  src/silt/io/atomic_file.cpp
  src/silt/io/frame.cpp
  src/silt/io/stats.cpp
  src/silt/io/checkpoint.cpp
  src/silt/io/output_directory.cpp
  src/silt/io/frame_reader.cpp
)
target_include_directories(silt_core PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(silt_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader)
target_compile_options(silt_core PUBLIC -Wall -Wextra)
if(SILT_USE_DOUBLE)
  target_compile_definitions(silt_core PUBLIC SILT_USE_DOUBLE)
endif()

# Surfaces and renders (issue 4): OpenVDB level sets and meshes, libpng, the
# preview renderer, POV-Ray scenes. Kept apart so the fuzzers need none of it.
# Debian's OpenVDB ships its Find module under the multiarch cmake folder.
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(PNG REQUIRED)
add_library(silt_visual STATIC
  src/silt/api/simulation.cpp
  src/silt/surface/grains.cpp
  src/silt/surface/surfaces.cpp
  src/silt/render/camera.cpp
  src/silt/render/external_program.cpp
  src/silt/render/image.cpp
  src/silt/render/preview.cpp
  src/silt/render/povray.cpp
  src/silt/render/render_run.cpp
  src/silt/app/progress.cpp
)
target_link_libraries(silt_visual PUBLIC silt_core OpenVDB::openvdb PNG::PNG)

add_executable(silt src/silt/app/main.cpp src/silt/app/bench.cpp src/silt/app/thread_policy.cpp)
target_link_libraries(silt PRIVATE silt_visual CLI11::CLI11)

if(SILT_PYTHON)
  add_subdirectory(python)
endif()

if(SILT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SILT_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# libFuzzer targets (clang only): scripts/fuzz.sh builds them in build-fuzz/.
option(SILT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(SILT_FUZZ)
  add_executable(fuzz_scene fuzz/fuzz_scene.cpp)
  add_executable(fuzz_obj fuzz/fuzz_mesh.cpp)
  add_executable(fuzz_ply fuzz/fuzz_mesh.cpp)
  target_compile_definitions(fuzz_obj PRIVATE SILT_FUZZ_FORMAT="obj")
  target_compile_definitions(fuzz_ply PRIVATE SILT_FUZZ_FORMAT="ply")
  foreach(target fuzz_scene fuzz_obj fuzz_ply)
    target_link_libraries(${target} PRIVATE silt_core)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
