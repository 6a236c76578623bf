# An out-of-tree planner built against the installed vsplan:
#   cmake -S examples/planner_plugin -B build-plugin -DCMAKE_PREFIX_PATH=/path/to/vsplan/install
#   cmake --build build-plugin
#   vsplan --plugin build-plugin/libvsplan_example_planner.so list planners
cmake_minimum_required(VERSION 3.16)
project(vsplan_example_planner LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(vsplan 0.1 REQUIRED)
add_library(vsplan_example_planner MODULE slerp_planner.cc)
target_link_libraries(vsplan_example_planner PRIVATE vsplan::vsplan_core)
set_target_properties(vsplan_example_planner PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
target_compile_options(vsplan_example_planner PRIVATE -Wall -Wextra)
