# Tests of the OMPL adapters, linked to skyplan::ompl alone. Sampling planners run with short time
# limits (<= 1 s).
set(SKYPLAN_TEST_LINK skyplan::ompl)
skyplan_add_test(test_ompl_fcl test_fcl_motion_validator.cpp)
skyplan_add_test(test_ompl_validity_objective test_validity_objective.cpp)
skyplan_add_test(test_ompl_planners test_grid_planners.cpp)
skyplan_add_test(test_ompl_city25 test_city25_simple_setup.cpp)
# The skyplan plan / scen commands (run as a program) and the FCL sphere checker they use.
skyplan_add_test(test_search_cli test_search_cli.cpp)
if(TARGET skyplan_tool)
  add_dependencies(test_search_cli skyplan_tool)
endif()
# skyplan plan with coordinates: WGS84 outputs, --start-geo / --goal-geo, the bad forms.
skyplan_add_test(test_coords_cli test_coords_cli.cpp)
if(TARGET skyplan_tool)
  add_dependencies(test_coords_cli skyplan_tool)
endif()
# Geofences and the airspace band (data/city25_fenced.cfg) under skyplan's and OMPL's planners.
skyplan_add_test(test_geofence_ompl test_geofence_ompl.cpp)
target_link_libraries(test_geofence_ompl PRIVATE skyplan::io Boost::headers)
