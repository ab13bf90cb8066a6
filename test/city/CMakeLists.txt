# Tests of the city area (CityJSON, GeoJSON, surface model, city maps).
set(_city_tests test_city_json test_city_map test_geojson test_conservative_raster)
foreach(t ${_city_tests})
  skyplan_add_test(${t} ${t}.cpp)
  target_compile_definitions(${t} PRIVATE
    SKYPLAN_CITY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
