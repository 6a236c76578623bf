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
vsplan_test(scenario_test)
vsplan_test(potential_field_test)
vsplan_test(spline_test)
vsplan_test(sim_test)
vsplan_test(cli_test)
add_dependencies(cli_test vsplan)
