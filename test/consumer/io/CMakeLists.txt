# skyplan::io alone (with the core under it): found with COMPONENTS io, so OMPL and FCL are not
# looked for; the program reads the repository's OctoMap and Moving AI files.
cmake_minimum_required(VERSION 3.16)
project(skyplan_consumer_io LANGUAGES CXX)
find_package(skyplan CONFIG REQUIRED COMPONENTS io)
foreach(pkg ompl OMPL fcl)
  if(${pkg}_FOUND)
    message(FATAL_ERROR "find_package(skyplan COMPONENTS io) looked for ${pkg}")
  endif()
endforeach()
add_executable(consumer_io main.cpp)
target_link_libraries(consumer_io PRIVATE skyplan::io)
