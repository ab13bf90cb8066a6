set(SKYPLAN_TEST_LINK skyplan::core)
skyplan_add_test(test_config_file test_config_file.cpp)
skyplan_add_test(test_atomic_file test_atomic_file.cpp)
skyplan_add_test(test_numbers test_numbers.cpp)
