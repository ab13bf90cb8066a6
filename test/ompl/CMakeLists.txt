# Tests of the OMPL adapters. Sampling planners run with short time limits (<= 1 s).
skyplan_add_test(test_ompl_fcl test_fcl_motion_validator.cpp)
skyplan_add_test(test_ompl_validity_objective test_validity_objective.cpp)
skyplan_add_test(test_ompl_planners test_grid_planners.cpp)
skyplan_add_test(test_ompl_city25 test_city25_simple_setup.cpp)
