set(SKYPLAN_TEST_LINK skyplan::io)
skyplan_add_test(test_map_source test_map_source.cpp)
skyplan_add_test(test_map_geo test_map_geo.cpp)
skyplan_add_test(test_map_coords test_map_coords.cpp)
skyplan_add_test(test_geofence test_geofence.cpp)
target_link_libraries(test_geofence PRIVATE Boost::headers)  # the exact prism checks
