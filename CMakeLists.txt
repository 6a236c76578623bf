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
# The sanitizer build of CI (scripts/test.sh, build-san/): AddressSanitizer (with LeakSanitizer) and
# UndefinedBehaviorSanitizer plus float-cast-overflow (not part of GCC's -fsanitize=undefined), every
# finding fatal, so that a finding fails its test. docs/testing.md.
option(VSPLAN_SANITIZE "Build everything with -fsanitize=address,undefined,float-cast-overflow (fatal)" OFF)
if(VSPLAN_SANITIZE)
  set(_vsplan_san -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
  add_compile_options(${_vsplan_san} -fno-omit-frame-pointer)
  add_link_options(${_vsplan_san})
endif()
# The libFuzzer targets of tests/fuzz/ (scripts/fuzz.sh, docs/testing.md): clang only, everything built with
# ASan and UBSan (clang's -fsanitize=undefined includes float-cast-overflow) and libFuzzer's coverage. Only the
# fuzz_* targets need building: they pull in core, planners and bench/suite.cc, not the tests or the CLI.
option(VSPLAN_FUZZ "Build the libFuzzer targets of tests/fuzz/ (clang)" OFF)
if(VSPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VSPLAN_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(_vsplan_fuzz_san -fsanitize=address,undefined -fno-sanitize-recover=all)
  add_compile_options(${_vsplan_fuzz_san} -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  add_link_options(${_vsplan_fuzz_san})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Eigen's alignment is part of vsplan's ABI: with -march=native (AVX-512) Eigen aligns ImageVec, Matrix4d...
# to 64 bytes, with the default x86-64 flags to 16, which changes the layout of every structure holding them.
# The values this build compiles with are detected here and made PUBLIC on vsplan_core (and so exported to the
# installed package), so that whatever links it, a plugin built with other flags included, agrees on them.
string(MD5 _vsplan_flags_hash "${CMAKE_CXX_COMPILER};${CMAKE_CXX_FLAGS}")
set(_vsplan_align_dir "${CMAKE_BINARY_DIR}/eigen_align")
file(WRITE "${_vsplan_align_dir}/eigen_align.cc" "#include <Eigen/Core>\n#include <cstdio>\n"
  "int main() { std::printf(\"%d;%d\", EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES); }\n")
try_run(_vsplan_align_run_${_vsplan_flags_hash} _vsplan_align_compile_${_vsplan_flags_hash}
  "${_vsplan_align_dir}" "${_vsplan_align_dir}/eigen_align.cc"
  LINK_LIBRARIES Eigen3::Eigen
  COMPILE_OUTPUT_VARIABLE _vsplan_align_log RUN_OUTPUT_VARIABLE _vsplan_align)
if(NOT _vsplan_align_compile_${_vsplan_flags_hash} OR NOT _vsplan_align MATCHES "^[0-9]+;[0-9]+$")
  message(FATAL_ERROR "Cannot read Eigen's alignment with CMAKE_CXX_FLAGS='${CMAKE_CXX_FLAGS}': ${_vsplan_align_log}")
endif()
list(GET _vsplan_align 0 VSPLAN_EIGEN_MAX_ALIGN_BYTES)
list(GET _vsplan_align 1 VSPLAN_EIGEN_MAX_STATIC_ALIGN_BYTES)
message(STATUS "Eigen ${Eigen3_VERSION}: EIGEN_MAX_ALIGN_BYTES=${VSPLAN_EIGEN_MAX_ALIGN_BYTES}, "
  "EIGEN_MAX_STATIC_ALIGN_BYTES=${VSPLAN_EIGEN_MAX_STATIC_ALIGN_BYTES} (exported with vsplan_core)")
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
# JSON written and read with a library (summary.json, manifest.json, the output marker): nlohmann-json3-dev.
find_package(nlohmann_json 3 REQUIRED)
# Leveled logging (core/log.cc only; no header includes spdlog): libspdlog-dev 1.10.
find_package(spdlog REQUIRED)

# ---- BEGIN third-party deps for planners/estimators (OMPL, NLopt, Ceres, OpenCV) ----
# Debian 12 packages: libompl-dev 1.5.2, libnlopt(-cxx)-dev 2.7.1, libceres-dev 2.1, libopencv-dev 4.6.
# Everything is consumed through imported targets, so third-party headers are SYSTEM and only
# reach the targets that link them. No global include_directories()/link_libraries().
#
# OMPL 1.5.2 ships no imported target, only OMPL_INCLUDE_DIRS / OMPL_LIBRARIES. OMPL_LIBRARIES also
# names Boost .so files (serialization/filesystem/system, present only with the Boost -dev packages)
# and a bare "ode": keep only entries that are existing files. libompl.so itself records its Boost and
# ODE runtime libraries as DT_NEEDED, so the link works with or without the Boost -dev packages.
find_package(ompl REQUIRED)
set(_vsplan_ompl_libs "")
set(_vsplan_ompl_core "")
foreach(_lib IN LISTS OMPL_LIBRARIES)
  if(EXISTS "${_lib}" AND NOT IS_DIRECTORY "${_lib}")
    list(APPEND _vsplan_ompl_libs "${_lib}")
    get_filename_component(_name "${_lib}" NAME)
    if(_name MATCHES "^libompl\\.")
      set(_vsplan_ompl_core "${_lib}")
    endif()
  endif()
endforeach()
if(NOT _vsplan_ompl_core)
  message(FATAL_ERROR "OMPL: no existing libompl in OMPL_LIBRARIES='${OMPL_LIBRARIES}'")
endif()
# Drop the compiler's implicit dirs (/usr/include): -isystem /usr/include breaks #include_next.
set(_vsplan_ompl_incs "")
foreach(_dir IN LISTS OMPL_INCLUDE_DIRS)
  if(IS_DIRECTORY "${_dir}" AND NOT _dir IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    list(APPEND _vsplan_ompl_incs "${_dir}")
  endif()
endforeach()
add_library(vsplan::ompl INTERFACE IMPORTED)
set_target_properties(vsplan::ompl PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${_vsplan_ompl_incs}"
  INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_vsplan_ompl_incs}"
  INTERFACE_LINK_LIBRARIES "${_vsplan_ompl_libs}")
message(STATUS "OMPL ${OMPL_VERSION}: OMPL_LIBRARIES=${OMPL_LIBRARIES}; kept=${_vsplan_ompl_libs}")

# NLopt: the C config (cmake/nlopt) and the C++ config (cmake/nlopt_cxx) share the package name NLopt.
# Either target serves nlopt.hpp (a header-only wrapper over the C API in 2.7). Later code links
# vsplan::nlopt, whichever target the config defined.
find_package(NLopt REQUIRED CONFIG)
if(TARGET NLopt::nlopt)
  set(_vsplan_nlopt_target NLopt::nlopt)
elseif(TARGET NLopt::nlopt_cxx)
  set(_vsplan_nlopt_target NLopt::nlopt_cxx)
else()
  message(FATAL_ERROR "NLopt config at ${NLopt_DIR} defined neither NLopt::nlopt nor NLopt::nlopt_cxx")
endif()
add_library(vsplan::nlopt INTERFACE IMPORTED)
set_target_properties(vsplan::nlopt PROPERTIES INTERFACE_LINK_LIBRARIES ${_vsplan_nlopt_target})
message(STATUS "NLopt ${NLopt_VERSION}: ${_vsplan_nlopt_target} from ${NLopt_DIR}")

# Ceres: Ceres::ceres (libceres.a on Debian); its config finds glog, gflags, SuiteSparse, BLAS/LAPACK.
find_package(Ceres REQUIRED)
if(NOT TARGET Ceres::ceres)
  message(FATAL_ERROR "Ceres config at ${Ceres_DIR} defined no Ceres::ceres target")
endif()
# Linked as the shared libceres.so when there is one beside the archive: libceres.a holds weak Eigen template
# instances (PlainObjectBase<MatrixXd>::resize, ColPivHouseholderQR...) that the static link would merge with
# ours, so that Ceres, built with the default x86-64 flags, would run our copies built with the user's flags
# (-march=native) or the reverse (see the visibility comment below). Debian's libceres.so keeps its Eigen to
# itself: it neither exports nor imports an Eigen symbol.
get_target_property(_vsplan_ceres_a Ceres::ceres IMPORTED_LOCATION_RELEASE)
if(NOT _vsplan_ceres_a)
  get_target_property(_vsplan_ceres_a Ceres::ceres IMPORTED_LOCATION)
endif()
string(REGEX REPLACE "\\.a$" ".so" _vsplan_ceres_so "${_vsplan_ceres_a}")
add_library(vsplan::ceres INTERFACE IMPORTED)
if(_vsplan_ceres_a MATCHES "\\.a$" AND EXISTS "${_vsplan_ceres_so}")
  get_target_property(_vsplan_ceres_inc Ceres::ceres INTERFACE_INCLUDE_DIRECTORIES)
  set_target_properties(vsplan::ceres PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_vsplan_ceres_inc}"
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_vsplan_ceres_inc}"
    INTERFACE_LINK_LIBRARIES "${_vsplan_ceres_so};glog::glog;gflags;Threads::Threads;Eigen3::Eigen")
  message(STATUS "Ceres ${Ceres_VERSION}: linking the shared ${_vsplan_ceres_so}")
else()
  set_target_properties(vsplan::ceres PROPERTIES INTERFACE_LINK_LIBRARIES Ceres::ceres)
  message(STATUS "Ceres ${Ceres_VERSION}: ${_vsplan_ceres_a}")
endif()

# OpenCV: only the components we need, only as imported targets (never OpenCV_INCLUDE_DIRS).
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
add_library(vsplan::opencv INTERFACE IMPORTED)
set_target_properties(vsplan::opencv PROPERTIES INTERFACE_LINK_LIBRARIES "opencv_core;opencv_calib3d")
# ---- END third-party deps ----

# Only the shared libraries a binary calls directly are recorded as its DT_NEEDED (issue 13: every library
# loaded costs start-up time in the dynamic loader); the ones they need come in through their own DT_NEEDED.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  add_link_options(LINKER:--as-needed)
endif()

# Our own code is -Wall -Wextra clean; third-party headers come in as SYSTEM through imported targets.
set(VSPLAN_WARNINGS -Wall -Wextra)
# GCC 12's own avx512fintrin.h trips -W(maybe-)uninitialized inside Eigen's AVX-512 kernels (GCC PR 105593,
# fixed in GCC 13) when the flags enable AVX-512 (e.g. -march=native): a false positive, silenced only then.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "${CMAKE_CXX_FLAGS}")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() { return 0; }"
    VSPLAN_FLAGS_ENABLE_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(VSPLAN_FLAGS_ENABLE_AVX512)
    list(APPEND VSPLAN_WARNINGS -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endif()

# Symbols stay inside the binary that defines them (docs/testing.md, "Compiler flags and OMPL"). The system
# libompl.so defines and calls, through its PLT, some 600 weak Eigen template instances (`nm -DC libompl.so`);
# had our executables exported their own instances of the same templates, the dynamic linker would bind
# libompl's calls to ours. Ours differ whenever our flags do: Eigen allocates dynamic matrices with plain
# malloc only when its alignment is 16 bytes and AddressSanitizer is off (Eigen/src/Core/util/Memory.h), so
# with -march=native (AVX: 32/64 bytes) or -fsanitize=address OMPL freed its own matrices with our
# handmade_aligned_free ("double free or corruption" in ProjectionMatrix::ComputeRandom). Hidden by default,
# libompl resolves to its own copies whatever flags this project is built with. No vsplan symbol needs to be
# exported: plugins link their own copy of vsplan_core and are reached through dlsym on their side only.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

# core/: geometry, camera, robots, scenario, planning interface, trajectory, control, simulation, metrics.
add_library(vsplan_core
  core/status.cc
  core/geometry.cc
  core/joint_path.cc
  core/camera.cc
  core/interaction.cc
  core/robot.cc
  core/options.cc
  core/planner.cc
  core/spline.cc
  core/certificate.cc
  core/timing.cc
  core/scaled_scene.cc
  core/control.cc
  core/sim.cc
  core/metrics.cc
  core/scenario.cc
  core/plugin.cc
  core/yaml_util.cc
  core/text.cc
  core/log.cc
)
target_include_directories(vsplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/vsplan>)
target_link_libraries(vsplan_core PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS} PRIVATE yaml-cpp spdlog::spdlog)
target_compile_definitions(vsplan_core PUBLIC EIGEN_MAX_ALIGN_BYTES=${VSPLAN_EIGEN_MAX_ALIGN_BYTES}
  EIGEN_MAX_STATIC_ALIGN_BYTES=${VSPLAN_EIGEN_MAX_STATIC_ALIGN_BYTES})
# Plugins (shared libraries) link the installed core: it must be position independent.
set_target_properties(vsplan_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(vsplan_core PRIVATE ${VSPLAN_WARNINGS})

# planners/: one folder per family, each with an explicit Register...(Registry*) call.
add_library(vsplan_planners
  planners/potential_field/potential_field.cc
  planners/classic/classic.cc
  planners/classic/predictive.cc
  planners/classic/adaptive.cc
  planners/classic/replanning.cc
  planners/classic/broyden.cc
  planners/register_all.cc
)
# NLopt here only for the predictive tracker (planners/classic/predictive.cc); the NLopt planners are a module.
target_link_libraries(vsplan_planners PUBLIC vsplan_core PRIVATE vsplan_planner_specs vsplan::nlopt)

# The OMPL and NLopt families are modules (issue 13, core/plugin.h): libvsplan_ompl.so and libvsplan_nlopt.so,
# dlopen()ed by the registry on the first use of one of their planners, so that a process which does not use
# them does not load and relocate OMPL (+ Boost) at start-up. The host declares their planners from
# vsplan_planner_specs (names, option tables, capabilities; neither library's headers). OMPL and NLopt are
# linked only by their planner folders. planners/common/: what both share (the image model).
add_library(vsplan_planner_specs STATIC planners/ompl/ompl_options.cc planners/nlopt/nlopt_options.cc)
target_link_libraries(vsplan_planner_specs PUBLIC vsplan_core)
target_compile_options(vsplan_planner_specs PRIVATE ${VSPLAN_WARNINGS})
add_library(vsplan_planner_common STATIC planners/common/image_model.cc)
target_link_libraries(vsplan_planner_common PUBLIC vsplan_core)
target_compile_options(vsplan_planner_common PRIVATE ${VSPLAN_WARNINGS})
add_library(vsplan_ompl_planners STATIC planners/ompl/ompl_planners.cc planners/ompl/ompl_messages.cc)
target_link_libraries(vsplan_ompl_planners PUBLIC vsplan_core vsplan_planner_common vsplan_planner_specs PRIVATE vsplan::ompl)
target_compile_options(vsplan_ompl_planners PRIVATE ${VSPLAN_WARNINGS})
add_library(vsplan_nlopt_planners STATIC planners/nlopt/nlopt_planners.cc planners/nlopt/trajectory_model.cc)
target_link_libraries(vsplan_nlopt_planners PUBLIC vsplan_core vsplan_planner_common vsplan_planner_specs PRIVATE vsplan::nlopt)
target_compile_options(vsplan_nlopt_planners PRIVATE ${VSPLAN_WARNINGS})
set_target_properties(vsplan_planner_specs vsplan_planner_common vsplan_ompl_planners vsplan_nlopt_planners
  PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Where the modules are built (the build tree's module folder, searched last) and installed (relative to the
# executable, searched first): core/plugin.cc.
set(VSPLAN_BUILD_MODULE_DIR "${CMAKE_BINARY_DIR}/lib/vsplan")
include(GNUInstallDirs)
file(RELATIVE_PATH VSPLAN_MODULE_RELDIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}"
  "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/vsplan")
set_property(SOURCE core/plugin.cc APPEND PROPERTY COMPILE_DEFINITIONS
  VSPLAN_MODULE_RELDIR="${VSPLAN_MODULE_RELDIR}" VSPLAN_BUILD_MODULE_DIR="${VSPLAN_BUILD_MODULE_DIR}")
set(VSPLAN_MODULES vsplan_ompl vsplan_nlopt)
add_library(vsplan_ompl MODULE planners/ompl/ompl_module.cc)
target_link_libraries(vsplan_ompl PRIVATE vsplan_ompl_planners)
add_library(vsplan_nlopt MODULE planners/nlopt/nlopt_module.cc)
target_link_libraries(vsplan_nlopt PRIVATE vsplan_nlopt_planners)
foreach(_m IN LISTS VSPLAN_MODULES)
  set_target_properties(${_m} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${VSPLAN_BUILD_MODULE_DIR}")
  target_compile_options(${_m} PRIVATE ${VSPLAN_WARNINGS})
endforeach()
# Whatever links the planners gets the modules built (tests, benchmarks, the command line).
add_dependencies(vsplan_planners vsplan_ompl vsplan_nlopt)

# estimators/: pose, homography, fundamental matrix and scaled reconstruction (OpenCV + Ceres inside only), as a
# static library ...
add_library(vsplan_estimators STATIC
  estimators/pose.cc
  estimators/homography.cc
  estimators/reconstruction.cc
)
target_link_libraries(vsplan_estimators PUBLIC vsplan_core PRIVATE vsplan::ceres vsplan::opencv)
target_compile_options(vsplan_estimators PRIVATE ${VSPLAN_WARNINGS})
set_target_properties(vsplan_estimators PROPERTIES POSITION_INDEPENDENT_CODE ON)
# ... and as the module libvsplan_estimators.so, which the run pipeline loads on first use (issue 13,
# estimators/estimators_module.h); the static library serves the estimators' own tests and benchmarks.
add_library(vsplan_estimators_module MODULE estimators/estimators_module.cc)
target_link_libraries(vsplan_estimators_module PRIVATE vsplan_estimators)
set_target_properties(vsplan_estimators_module PROPERTIES OUTPUT_NAME vsplan_estimators
  LIBRARY_OUTPUT_DIRECTORY "${VSPLAN_BUILD_MODULE_DIR}")
target_compile_options(vsplan_estimators_module PRIVATE ${VSPLAN_WARNINGS})
list(APPEND VSPLAN_MODULES vsplan_estimators_module)
target_compile_options(vsplan_planners PRIVATE ${VSPLAN_WARNINGS})

# The run pipeline (scenario -> problem -> plan -> closed loop -> metrics): above core, planners and
# estimators, since an unknown target's problem comes from the estimators.
add_library(vsplan_pipeline STATIC pipeline/run.cc)
target_link_libraries(vsplan_pipeline PUBLIC vsplan_planners)
add_dependencies(vsplan_pipeline vsplan_estimators_module)
target_compile_options(vsplan_pipeline PRIVATE ${VSPLAN_WARNINGS})

# Provenance compiled into the binary (manifest.json, `vsplan --version`): the library versions and flags at
# configure time (cmake/build_info.h.in), the source tree's `git describe --always --dirty` at every build.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _vsplan_bt)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_vsplan_bt}}" VSPLAN_ALL_CXX_FLAGS)
configure_file(cmake/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/vsplan_build_info.h @ONLY)
add_custom_target(vsplan_git_describe
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/vsplan_git.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_describe.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/vsplan_git.h
  COMMENT "git describe" VERBATIM)

# The paper scenarios the conformance checks run on, compiled in (bench/conformance.cc), so that an installed
# `vsplan conformance --plugin LIB` needs no source tree. Rewritten only when a scenario changes.
string(CONCAT _vsplan_conf_text "// Generated by CMakeLists.txt from bench/scenarios/paper/ (do not edit).\n#pragma once\n"
  "namespace vsplan {\nstruct ConformanceScenarioText {\n  const char* name;\n  const char* yaml;\n};\n"
  "inline constexpr ConformanceScenarioText kConformanceScenarios[] = {\n")
foreach(_s known_planar joint_limits unknown_planar_correct unknown_nonplanar_bad)
  set(_f "${PROJECT_SOURCE_DIR}/bench/scenarios/paper/${_s}.yaml")
  file(READ "${_f}" _y)
  string(APPEND _vsplan_conf_text "    {\"${_s}\", R\"vsplan_yaml(${_y})vsplan_yaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_f}")
endforeach()
string(APPEND _vsplan_conf_text "};\n}  // namespace vsplan\n")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/generated/vsplan_conformance_scenarios.h.tmp" "${_vsplan_conf_text}")
configure_file("${CMAKE_CURRENT_BINARY_DIR}/generated/vsplan_conformance_scenarios.h.tmp"
  "${CMAKE_CURRENT_BINARY_DIR}/generated/vsplan_conformance_scenarios.h" COPYONLY)

# bench/: the command line and the writers.
find_package(Threads REQUIRED)
add_library(vsplan_bench bench/cli.cc bench/conformance.cc bench/writers.cc bench/output_dir.cc bench/slurm.cc bench/suite.cc bench/generate.cc
  bench/runner.cc bench/files.cc bench/csv.cc bench/stats.cc bench/provenance.cc bench/runs_table.cc bench/ompl_log.cc
  bench/tables.cc)
add_dependencies(vsplan_bench vsplan_git_describe)
target_include_directories(vsplan_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vsplan_bench PUBLIC vsplan_pipeline nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11 Threads::Threads)
target_compile_options(vsplan_bench PRIVATE ${VSPLAN_WARNINGS})
add_executable(vsplan bench/main.cc)
target_link_libraries(vsplan PRIVATE vsplan_bench)
target_compile_options(vsplan PRIVATE ${VSPLAN_WARNINGS})

if(VSPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VSPLAN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(VSPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(vsplan_microbench bench/microbench.cc)
  target_link_libraries(vsplan_microbench PRIVATE vsplan_pipeline benchmark::benchmark)
  target_compile_definitions(vsplan_microbench PRIVATE VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(vsplan_microbench PRIVATE ${VSPLAN_WARNINGS})
  # Fixed amounts of work for callgrind instruction counts and cold-process timings (docs/performance.md).
  add_executable(vsplan_perf_probe bench/perf_probe.cc)
  target_link_libraries(vsplan_perf_probe PRIVATE vsplan_pipeline)
  target_compile_definitions(vsplan_perf_probe PRIVATE VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(vsplan_perf_probe PRIVATE ${VSPLAN_WARNINGS})
  # The IBVS control step against ViSP's vpServo::computeControlLaw (docs/performance.md), only where ViSP
  # is installed: libvisp-dev is optional and not in scripts/deps.sh.
  # ViSP's config appends -fopenmp (and -fPIC) to CMAKE_CXX_FLAGS, which CMake applies to every target of this
  # folder: Eigen then went parallel, and vsplan loaded libgomp at start-up (issue 13). Its flags are not ours.
  set(_vsplan_cxx_flags "${CMAKE_CXX_FLAGS}")
  find_package(VISP QUIET COMPONENTS visp_core visp_visual_features visp_vs)
  set(CMAKE_CXX_FLAGS "${_vsplan_cxx_flags}")
  if(VISP_FOUND)
    add_executable(vsplan_visp_bench bench/visp_bench.cc)
    target_include_directories(vsplan_visp_bench SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
    target_link_libraries(vsplan_visp_bench PRIVATE vsplan_pipeline benchmark::benchmark ${VISP_LIBRARIES})
    target_compile_definitions(vsplan_visp_bench PRIVATE VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(vsplan_visp_bench PRIVATE ${VSPLAN_WARNINGS})
  endif()
endif()

# Issue 15: one step of the predictive tracker against one step of the feed-forward tracking law.
if(VSPLAN_BUILD_BENCHMARKS)
  add_executable(vsplan_predictive_bench bench/predictive_bench.cc)
  target_link_libraries(vsplan_predictive_bench PRIVATE vsplan_pipeline benchmark::benchmark)
  target_compile_definitions(vsplan_predictive_bench PRIVATE VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(vsplan_predictive_bench PRIVATE ${VSPLAN_WARNINGS})
endif()

# Microbenchmarks of the estimators (linear step and Ceres refinement separately).
if(VSPLAN_BUILD_BENCHMARKS)
  add_executable(vsplan_estimators_bench bench/estimators_bench.cc)
  target_link_libraries(vsplan_estimators_bench PRIVATE vsplan_estimators benchmark::benchmark)
  target_compile_options(vsplan_estimators_bench PRIVATE ${VSPLAN_WARNINGS})
endif()

# ---- Install: the core library and headers, the command line, and a CMake package for plugins ----
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS vsplan_core EXPORT vsplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vsplan)
install(DIRECTORY core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vsplan/core FILES_MATCHING PATTERN "*.h")
install(TARGETS vsplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${VSPLAN_MODULES} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/vsplan)
install(EXPORT vsplanTargets NAMESPACE vsplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsplan)
configure_package_config_file(cmake/vsplanConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/vsplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vsplanConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vsplanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vsplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsplan)
