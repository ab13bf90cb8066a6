# Tests of the search core: skyplan::core alone (scene files and Moving AI scenarios are in
# test/io, the skyplan plan / scen command tests in test/ompl).
set(SKYPLAN_TEST_LINK skyplan::core)
skyplan_add_test(test_segment_traversal test_segment_traversal.cpp)
skyplan_add_test(test_grid_search test_grid_search.cpp)
skyplan_add_test(test_path_refinement test_path_refinement.cpp)
skyplan_add_test(test_batch_planner test_batch_planner.cpp)
