# Concurrent queries on one shared map (also run under ThreadSanitizer by scripts/tsan.sh).
skyplan_add_test(test_concurrency test_concurrency.cpp)
