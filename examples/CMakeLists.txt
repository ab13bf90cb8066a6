# skyplan's example, a standalone project built against the installed package:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<skyplan prefix> && cmake --build build-examples
cmake_minimum_required(VERSION 3.16)
project(skyplan_examples LANGUAGES CXX)
find_package(skyplan CONFIG REQUIRED)
add_executable(plan_octomap plan_octomap.cpp)
target_link_libraries(plan_octomap PRIVATE skyplan::skyplan)
