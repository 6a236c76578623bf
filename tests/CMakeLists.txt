find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per area, so a change rebuilds little; ctest runs them all.
function(vsplan_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE vsplan_bench GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${VSPLAN_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VSPLAN_BINARY="$<TARGET_FILE:vsplan>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

vsplan_test(geometry_test)
vsplan_test(camera_test)
vsplan_test(robot_test)
vsplan_test(joint_path_test)
vsplan_test(scenario_test)
vsplan_test(potential_field_test)
vsplan_test(spline_test)
vsplan_test(certificate_test)
vsplan_test(timing_test)
vsplan_test(predictive_test)
vsplan_test(broyden_test)
vsplan_test(robust_loop_test)
vsplan_test(sim_test)
vsplan_test(rows_test)
vsplan_test(fidelity_test)
vsplan_test(unknown_target_test)
vsplan_test(conformance_test)
vsplan_test(alloc_test)
vsplan_test(cli_test)
add_dependencies(cli_test vsplan)
vsplan_test(estimators_test)
target_link_libraries(estimators_test PRIVATE vsplan_estimators)
# These two call estimators directly too (the pipeline reaches them through the module, issue 13).
target_link_libraries(sim_test PRIVATE vsplan_estimators)
target_link_libraries(unknown_target_test PRIVATE vsplan_estimators)
vsplan_test(nlopt_test)
target_link_libraries(nlopt_test PRIVATE vsplan_nlopt_planners)  # its trajectory model, tested directly
vsplan_test(ompl_test)
vsplan_test(options_test)
vsplan_test(module_test)
vsplan_test(bench_test)
vsplan_test(generate_test)
vsplan_test(csv_test)
vsplan_test(runner_test)
vsplan_test(docs_test)
vsplan_test(robot_fixture_test)
add_dependencies(bench_test vsplan)

# ---- BEGIN deps_test: OMPL, NLopt, Ceres and OpenCV each link and run ----
# One object library per dependency, so each library's (SYSTEM) include dirs reach only its own file.
add_executable(deps_test deps_test.cc)
foreach(_dep IN ITEMS "ompl;vsplan::ompl" "nlopt;vsplan::nlopt" "ceres;vsplan::ceres" "opencv;vsplan::opencv")
  list(GET _dep 0 _name)
  list(GET _dep 1 _target)
  add_library(deps_test_${_name} OBJECT deps_${_name}.cc)
  target_link_libraries(deps_test_${_name} PRIVATE ${_target})
  target_compile_options(deps_test_${_name} PRIVATE ${VSPLAN_WARNINGS})
  target_link_libraries(deps_test PRIVATE deps_test_${_name})
endforeach()
target_link_libraries(deps_test PRIVATE GTest::gtest GTest::gtest_main)
target_compile_options(deps_test PRIVATE ${VSPLAN_WARNINGS})
gtest_discover_tests(deps_test DISCOVERY_TIMEOUT 60)
# ---- END deps_test ----

# The out-of-tree plugin, built against an install of this build and loaded by the command line.
add_test(NAME plugin.BuildInstallAndLoad
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(plugin.BuildInstallAndLoad PROPERTIES TIMEOUT 300)

# Issue 14: core <- estimators <- planners/pipeline <- bench; planners include no estimator (core/scaled_scene.h).
add_test(NAME build.LayeringOfTheSources COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.sh ${PROJECT_SOURCE_DIR})

# Issue 13: vsplan loads no heavy library at start-up (they are in the modules, loaded on first use).
add_test(NAME build.VsplanLoadsNoHeavyLibraryAtStartUp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/startup_libraries_test.sh $<TARGET_FILE:vsplan>)

# Issue 10: no binary exports an Eigen template instance for libompl.so to bind to (CMakeLists.txt, visibility).
add_test(NAME build.NoEigenSymbolIsExported
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exported_symbols_test.sh $<TARGET_FILE:vsplan> $<TARGET_FILE:ompl_test>
          $<TARGET_FILE:conformance_test> $<TARGET_FILE:vsplan_ompl> $<TARGET_FILE:vsplan_nlopt>
          $<TARGET_FILE:vsplan_estimators_module>)

# ViSP's Viper 850 and Afma6 models as committed data (tests/visp_fixture/visp_robots.txt), compared with
# vsplan's by robot_fixture_test without ViSP. The generator is built only where ViSP is installed
# (libvisp-dev, not a dependency of vsplan); regenerate with: visp_robot_fixture > tests/visp_fixture/visp_robots.txt
set(_vsplan_cxx_flags "${CMAKE_CXX_FLAGS}")  # ViSP's config appends -fopenmp -fPIC to every target's flags
find_package(VISP QUIET COMPONENTS visp_core visp_robot)
set(CMAKE_CXX_FLAGS "${_vsplan_cxx_flags}")
if(VISP_FOUND)
  add_executable(visp_robot_fixture visp_fixture/visp_robot_fixture.cc)
  target_include_directories(visp_robot_fixture SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_link_libraries(visp_robot_fixture PRIVATE ${VISP_LIBRARIES})
  target_compile_options(visp_robot_fixture PRIVATE ${VSPLAN_WARNINGS})
endif()
# vsplan's classical IBVS step against ViSP's vpServo::computeControlLaw on the same inputs (bench/visp_compare.h).
set(_vsplan_cxx_flags "${CMAKE_CXX_FLAGS}")  # ViSP's config appends -fopenmp -fPIC to every target's flags
find_package(VISP QUIET COMPONENTS visp_core visp_visual_features visp_vs)
set(CMAKE_CXX_FLAGS "${_vsplan_cxx_flags}")
if(VISP_FOUND)
  vsplan_test(visp_control_test)
  target_include_directories(visp_control_test SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_link_libraries(visp_control_test PRIVATE ${VISP_LIBRARIES})
endif()
