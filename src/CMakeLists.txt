# The skyplan library, as the package's components. Each area lists its own sources in
# <area>/sources.cmake, appended to its component's list, so that the map model, the readers, the
# map sources, the search core, the OMPL adapters and the benchmark tooling stay separate
# (test/layering checks which area may include which; each component links only those below it):
#   skyplan::core   config, map, search, trajectory: config files, the voxel grid and safety
#                   buffer, the grid search, the flyable trajectory (Eigen and Threads only)
#   skyplan::io     geo, io, city, source: a map's CRS and WGS84 (geo/GeoFrame.h), OctoMap /
#                   Moving AI readers, scene files, city models, the map sources (buildMap);
#                   core + OctoMap (nlohmann-json, PROJ privately)
#   skyplan::ompl   ompl: the OMPL planners, validity checker, FCL motion validator; io + OMPL, FCL
#   skyplan::bench  bench: planbench's config, registry, runner, Table 1, command line; ompl
#   skyplan::skyplan  all four (what the tools and most consumers link)
set(SKYPLAN_CORE_SOURCES "")
set(SKYPLAN_IO_SOURCES "")
set(SKYPLAN_OMPL_SOURCES "")
set(SKYPLAN_BENCH_SOURCES "")
foreach(area config map search trajectory geo io city source ompl bench)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}/sources.cmake)
endforeach()

# One static (by default), position-independent library per component; the private include
# folder (src/) holds each area's private headers (e.g. config/InputFile.h, read by config and
# map; map/MapFileUtil.h, read by io, city and source).
foreach(component core io ompl bench)
  string(TOUPPER ${component} _upper)
  add_library(skyplan_${component} ${SKYPLAN_${_upper}_SOURCES})
  add_library(skyplan::${component} ALIAS skyplan_${component})
  target_compile_features(skyplan_${component} PUBLIC cxx_std_17)
  set_target_properties(skyplan_${component} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        EXPORT_NAME ${component})
  target_include_directories(skyplan_${component} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(skyplan_${component} PRIVATE $<BUILD_INTERFACE:skyplan_build_flags>)
endforeach()

target_link_libraries(skyplan_core PUBLIC Eigen3::Eigen Threads::Threads)

target_link_libraries(skyplan_io
  PUBLIC skyplan_core octomap octomath
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:Boost::headers>)
target_include_directories(skyplan_io SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

target_link_libraries(skyplan_ompl
  PUBLIC skyplan_io fcl Boost::serialization Boost::filesystem Boost::system)
# OMPL 1.7+ exports ompl::ompl; 1.5/1.6 only set variables.
if(TARGET ompl::ompl)
  target_link_libraries(skyplan_ompl PUBLIC ompl::ompl)
else()
  target_include_directories(skyplan_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  target_link_libraries(skyplan_ompl PUBLIC ${OMPL_LIBRARIES})
endif()

# Boost.Program_options is public as before: the skyplan tool's commands parse with it too.
target_link_libraries(skyplan_bench PUBLIC skyplan_ompl Boost::program_options)

# The umbrella: every component, as the one skyplan target was.
add_library(skyplan INTERFACE)
add_library(skyplan::skyplan ALIAS skyplan)
target_link_libraries(skyplan INTERFACE skyplan_core skyplan_io skyplan_ompl skyplan_bench)
