find_package(GTest REQUIRED)
include(GoogleTest)

# skyplan_add_test(NAME [LINK COMPONENT] SOURCES...): a GoogleTest executable linked to one
# skyplan component (LINK, else the folder's SKYPLAN_TEST_LINK, else the umbrella
# skyplan::skyplan), registered with ctest; the tests run with the project's data/ folder in
# SKYPLAN_DATA_DIR. The core's tests (config/, map/, search/) link skyplan::core alone, so a core
# test or core file that uses io, OMPL or bench code does not build.
function(skyplan_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 _sat "" "LINK" "")
  set(_link skyplan::skyplan)
  if(_sat_LINK)
    set(_link ${_sat_LINK})
  elseif(SKYPLAN_TEST_LINK)
    set(_link ${SKYPLAN_TEST_LINK})
  endif()
  add_executable(${name} ${_sat_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${_link} GTest::gtest_main
                        nlohmann_json::nlohmann_json skyplan_build_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)  # common/TestUtil.h
  target_compile_definitions(${name} PRIVATE
    SKYPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SKYPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "SKYPLAN_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endfunction()

foreach(area config map geo city source search trajectory io ompl bench apps viz consumer fuzz hardening concurrency layering docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
