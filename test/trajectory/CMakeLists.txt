# Tests of the trajectory (skyplan::core alone; the skyplan plan --trajectory test is in test/ompl).
set(SKYPLAN_TEST_LINK skyplan::core)
skyplan_add_test(test_trajectory test_trajectory.cpp)
