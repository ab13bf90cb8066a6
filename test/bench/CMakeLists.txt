skyplan_add_test(test_bench_config test_bench_config.cpp)
skyplan_add_test(test_paper_table test_paper_table.cpp)
skyplan_add_test(test_benchmark_runner test_benchmark_runner.cpp)
skyplan_add_test(test_planbench_cli test_planbench_cli.cpp)
if(TARGET skyplan_tool)
  # A start on an obstacle's face: the same message from skyplan plan and planbench.
  add_dependencies(test_planbench_cli skyplan_tool)
  target_compile_definitions(test_planbench_cli PRIVATE SKYPLAN_TOOL="$<TARGET_FILE:skyplan_tool>")
endif()
