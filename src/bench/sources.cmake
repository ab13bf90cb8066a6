# Sources of the bench area (paths relative to src/): planbench's config model, planner
# registry, benchmark runner, the paper's Table 1 and the command line; skyplan::bench.
list(APPEND SKYPLAN_BENCH_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/PlannerRegistry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BenchmarkConfig.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PaperTable.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BenchmarkRunner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PlanbenchCli.cpp
)
