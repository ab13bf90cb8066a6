# Tests of skyplan::io linked to it alone: the OctoMap and Moving AI readers, scene files, and the
# core's behaviour through the map sources (buildMap, parseMapConfig).
set(SKYPLAN_TEST_LINK skyplan::io)
skyplan_add_test(test_config_cities test_config_cities.cpp)
skyplan_add_test(test_moving_ai test_moving_ai.cpp)
skyplan_add_test(test_moving_ai_2d test_moving_ai_2d.cpp)
skyplan_add_test(test_octomap_io test_octomap_io.cpp)
skyplan_add_test(test_box_decomposition_maps test_box_decomposition_maps.cpp)
skyplan_add_test(test_urban_map test_urban_map.cpp)
skyplan_add_test(test_octomap_resample test_octomap_resample.cpp)
skyplan_add_test(test_movingai_scen test_movingai_scen.cpp)
skyplan_add_test(test_scene_file test_scene_file.cpp)
if(TARGET skyplan_tool)
  # skyplan probe / plan --snap: the binary, and its point queries (apps/skyplan/PointQuery.h).
  skyplan_add_test(test_cmd_probe test_cmd_probe.cpp)
  add_dependencies(test_cmd_probe skyplan_tool)
  target_include_directories(test_cmd_probe PRIVATE ${PROJECT_SOURCE_DIR}/apps/skyplan)
  target_compile_definitions(test_cmd_probe PRIVATE SKYPLAN_TOOL="$<TARGET_FILE:skyplan_tool>")
endif()
skyplan_add_test(test_movingai_2d test_movingai_2d.cpp)
if(TARGET skyplan_tool)
  add_dependencies(test_movingai_2d skyplan_tool)
endif()
skyplan_add_test(test_query_file test_query_file.cpp)
if(TARGET skyplan_tool)
  # skyplan batch, run as a program.
  skyplan_add_test(test_cmd_batch test_cmd_batch.cpp)
  add_dependencies(test_cmd_batch skyplan_tool)
endif()

# Mission exports (.plan, .waypoints, .geojson, .kml, .csv): their content in C++, and the files
# of export_mission_fixtures read back by real readers (pymavlink's mission loader, the geojson
# package, fastkml, json, csv) in test_mission_readers.py; the fixture test writes them first.
skyplan_add_test(test_mission_export test_mission_export.cpp)
if(TARGET skyplan_tool)
  # skyplan plan --export: the binary on a map without a CRS.
  skyplan_add_test(test_cmd_plan_export test_cmd_plan_export.cpp)
  add_dependencies(test_cmd_plan_export skyplan_tool)
  target_compile_definitions(test_cmd_plan_export PRIVATE SKYPLAN_TOOL="$<TARGET_FILE:skyplan_tool>")
endif()
add_executable(export_mission_fixtures export_mission_fixtures.cpp)
target_link_libraries(export_mission_fixtures PRIVATE skyplan::io nlohmann_json::nlohmann_json skyplan_build_flags)
target_include_directories(export_mission_fixtures PRIVATE ${PROJECT_SOURCE_DIR}/test)
set(_export_dir ${CMAKE_CURRENT_BINARY_DIR}/mission_exports)
add_test(NAME io.export_mission_fixtures COMMAND export_mission_fixtures ${_export_dir})
set_tests_properties(io.export_mission_fixtures PROPERTIES FIXTURES_SETUP mission_exports TIMEOUT 60)
# The first python3 that imports the readers (scripts/install-deps.sh installs them with pip);
# without one the test is still registered, so the missing readers show as a failure.
set(_export_candidates)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  list(APPEND _export_candidates ${Python3_EXECUTABLE})
endif()
find_program(_export_path_python python3)
if(_export_path_python)
  list(APPEND _export_candidates ${_export_path_python})
endif()
list(APPEND _export_candidates /usr/bin/python3)
set(SKYPLAN_EXPORT_PYTHON "" CACHE FILEPATH "python3 with pymavlink, geojson and fastkml for the export reader test")
if(NOT SKYPLAN_EXPORT_PYTHON)
  foreach(_py IN LISTS _export_candidates)
    if(EXISTS ${_py})
      execute_process(COMMAND ${_py} -c "import pymavlink.mavwp, geojson, fastkml"
                      RESULT_VARIABLE _export_rc OUTPUT_QUIET ERROR_QUIET)
      if(_export_rc EQUAL 0)
        set(SKYPLAN_EXPORT_PYTHON ${_py} CACHE FILEPATH
            "python3 with pymavlink, geojson and fastkml for the export reader test" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
set(_export_python ${SKYPLAN_EXPORT_PYTHON})
if(NOT _export_python)
  message(WARNING "mission export reader test: no python3 with pymavlink, geojson and fastkml "
                  "(scripts/install-deps.sh installs them with pip)")
  set(_export_python python3)
endif()
add_test(NAME io.mission_readers
         COMMAND ${_export_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_mission_readers.py ${_export_dir})
set_tests_properties(io.mission_readers PROPERTIES FIXTURES_REQUIRED mission_exports TIMEOUT 120
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
