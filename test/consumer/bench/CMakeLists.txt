# skyplan::bench alone (with everything under it): found with COMPONENTS bench; the program lists
# planbench's planners and makes one on the probe space.
cmake_minimum_required(VERSION 3.16)
project(skyplan_consumer_bench LANGUAGES CXX)
find_package(skyplan CONFIG REQUIRED COMPONENTS bench)
add_executable(consumer_bench main.cpp)
target_link_libraries(consumer_bench PRIVATE skyplan::bench)
