# libFuzzer targets (configured with -DVSPLAN_FUZZ=ON and clang; scripts/fuzz.sh builds and runs them).
# The suite loader without the rest of bench/ (no CLI, runner or writers).
add_library(vsplan_fuzz_suite STATIC ${PROJECT_SOURCE_DIR}/bench/suite.cc ${PROJECT_SOURCE_DIR}/bench/generate.cc)
target_link_libraries(vsplan_fuzz_suite PUBLIC vsplan_planners PRIVATE yaml-cpp)
target_compile_options(vsplan_fuzz_suite PRIVATE ${VSPLAN_WARNINGS})

foreach(_name IN ITEMS scenario set suite)
  add_executable(fuzz_${_name} fuzz_${_name}.cc)
  target_link_libraries(fuzz_${_name} PRIVATE vsplan_core)
  target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${_name} PRIVATE ${VSPLAN_WARNINGS})
  target_compile_definitions(fuzz_${_name} PRIVATE VSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(fuzz_suite PRIVATE vsplan_fuzz_suite)
