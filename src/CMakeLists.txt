# The skyplan library. Each area lists its own sources in <area>/sources.cmake, so that the map
# model, the city readers, the map sources, the search core, the OMPL adapters and the benchmark
# tooling stay separate (test/layering checks which area may include which).
set(SKYPLAN_SOURCES "")
foreach(area config map city source search ompl bench)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}/sources.cmake)
endforeach()

add_library(skyplan ${SKYPLAN_SOURCES})
add_library(skyplan::skyplan ALIAS skyplan)
target_compile_features(skyplan PUBLIC cxx_std_17)
set_target_properties(skyplan PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(skyplan PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skyplan
  PUBLIC Eigen3::Eigen fcl octomap octomath Threads::Threads
         Boost::program_options Boost::serialization Boost::filesystem Boost::system
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:skyplan_build_flags>)
# OMPL 1.7+ exports ompl::ompl; 1.5/1.6 only set variables.
if(TARGET ompl::ompl)
  target_link_libraries(skyplan PUBLIC ompl::ompl)
else()
  target_include_directories(skyplan SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  target_link_libraries(skyplan PUBLIC ${OMPL_LIBRARIES})
endif()
target_include_directories(skyplan SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
