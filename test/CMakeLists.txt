find_package(GTest REQUIRED)
include(GoogleTest)

# skyplan_add_test(NAME SOURCES...): a GoogleTest executable linked to skyplan, registered with
# ctest; the tests run with the project's data/ folder in SKYPLAN_DATA_DIR.
function(skyplan_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE skyplan::skyplan GTest::gtest_main
                        nlohmann_json::nlohmann_json skyplan_build_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/TestUtil.h
  target_compile_definitions(${name} PRIVATE
    SKYPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SKYPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "SKYPLAN_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endfunction()

foreach(area config map city source search ompl bench apps viz consumer fuzz hardening concurrency layering docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
