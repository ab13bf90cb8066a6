# skyplan::ompl alone (with io and core under it): found with COMPONENTS ompl; the program plans
# with skyplan::ImprovedAStar inside OMPL's SimpleSetup on data/city05.cfg.
cmake_minimum_required(VERSION 3.16)
project(skyplan_consumer_ompl LANGUAGES CXX)
find_package(skyplan CONFIG REQUIRED COMPONENTS ompl)
add_executable(consumer_ompl main.cpp)
target_link_libraries(consumer_ompl PRIVATE skyplan::ompl)
