# Tests of the geo area (a map's CRS and the WGS84 transform), linked to skyplan::io alone.
set(SKYPLAN_TEST_LINK skyplan::io)
skyplan_add_test(test_geo_frame test_geo_frame.cpp)
