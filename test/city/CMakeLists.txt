# Tests of the city area (CityJSON, GeoJSON, surface model, city maps), linked to skyplan::io.
set(SKYPLAN_TEST_LINK skyplan::io)
set(_city_tests test_city_json test_city_map test_geojson test_conservative_raster
  test_city_checks)
foreach(t ${_city_tests})
  skyplan_add_test(${t} ${t}.cpp)
  target_compile_definitions(${t} PRIVATE
    SKYPLAN_CITY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
# test_city_checks also runs `skyplan map` to see the messages a user gets.
if(TARGET skyplan_tool)
  add_dependencies(test_city_checks skyplan_tool)
  target_compile_definitions(test_city_checks PRIVATE SKYPLAN_TOOL="$<TARGET_FILE:skyplan_tool>")
endif()
# test_conservative_raster checks the raster against Boost.Geometry (header-only).
target_link_libraries(test_conservative_raster PRIVATE Boost::headers)
