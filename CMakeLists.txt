cmake_minimum_required(VERSION 3.16)
project(vsplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VSPLAN_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Our own code is -Wall -Wextra clean; third-party headers come in as SYSTEM through imported targets.
set(VSPLAN_WARNINGS -Wall -Wextra)

# core/: geometry, camera, robots, scenario, planning interface, trajectory, control, simulation, metrics.
add_library(vsplan_core
  core/status.cc
  core/geometry.cc
  core/camera.cc
  core/interaction.cc
  core/robot.cc
  core/options.cc
  core/planner.cc
  core/spline.cc
  core/control.cc
  core/sim.cc
  core/metrics.cc
  core/scenario.cc
  core/run.cc
)
target_include_directories(vsplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/vsplan>)
target_link_libraries(vsplan_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_options(vsplan_core PRIVATE ${VSPLAN_WARNINGS})

# planners/: one folder per family, each with an explicit Register...(Registry*) call.
add_library(vsplan_planners
  planners/potential_field/potential_field.cc
  planners/classic/classic.cc
  planners/register_all.cc
)
target_link_libraries(vsplan_planners PUBLIC vsplan_core)
target_compile_options(vsplan_planners PRIVATE ${VSPLAN_WARNINGS})

# bench/: the command line and the writers.
add_library(vsplan_bench bench/cli.cc bench/writers.cc)
target_link_libraries(vsplan_bench PUBLIC vsplan_planners PRIVATE CLI11::CLI11)
target_compile_options(vsplan_bench PRIVATE ${VSPLAN_WARNINGS})
add_executable(vsplan bench/main.cc)
target_link_libraries(vsplan PRIVATE vsplan_bench)
target_compile_options(vsplan PRIVATE ${VSPLAN_WARNINGS})

if(VSPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(VSPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(vsplan_microbench bench/microbench.cc)
  target_link_libraries(vsplan_microbench PRIVATE vsplan_planners benchmark::benchmark)
  target_compile_definitions(vsplan_microbench PRIVATE VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(vsplan_microbench PRIVATE ${VSPLAN_WARNINGS})
endif()
