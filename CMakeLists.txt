cmake_minimum_required(VERSION 3.16)
project(skyplan VERSION 0.1.0 LANGUAGES CXX)

# Tests, apps and benchmarks are on by default only when skyplan is the top-level project.
set(_skyplan_top OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_skyplan_top ON)
endif()
option(SKYPLAN_BUILD_TESTS "Build skyplan's tests" ${_skyplan_top})
option(SKYPLAN_BUILD_APPS "Build the skyplan, planbench tools and benchmarks" ${_skyplan_top})
option(SKYPLAN_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKYPLAN_WERROR "Treat compiler warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options serialization filesystem system)
find_package(nlohmann_json 3.2 REQUIRED)

# Warnings and sanitizers are applied per target through this interface library (no global flags).
add_library(skyplan_build_flags INTERFACE)
target_compile_options(skyplan_build_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>
  $<$<AND:$<BOOL:${SKYPLAN_WERROR}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)
if(SKYPLAN_SANITIZE)
  target_compile_options(skyplan_build_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(skyplan_build_flags INTERFACE -fsanitize=address,undefined)
endif()
# libFuzzer targets (test/fuzz, clang only): everything gets coverage + ASan/UBSan; the targets
# link -fsanitize=fuzzer (scripts/fuzz.sh). Without it they build as plain replay programs.
option(SKYPLAN_FUZZ "Build the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined)" OFF)
if(SKYPLAN_FUZZ)
  target_compile_options(skyplan_build_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(skyplan_build_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)

if(SKYPLAN_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(SKYPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# The Python module (python/CMakeLists.txt): SKYPLAN_BUILD_PYTHON=AUTO|ON|OFF, AUTO by default
# (built when pybind11 and Python 3's development files are found).
add_subdirectory(python)

# ---- Installation and the exported CMake package ----
install(DIRECTORY include/skyplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS skyplan skyplan_core skyplan_io skyplan_ompl skyplan_bench EXPORT skyplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT skyplanTargets NAMESPACE skyplan::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skyplan)
configure_package_config_file(cmake/skyplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/skyplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skyplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/skyplanConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/skyplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/skyplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skyplan)
