# Sources of the bench area (paths relative to src/): planbench's config model, planner
# registry, benchmark runner (with its problem, crash guard, run events, log, progress line,
# saved paths, simplifier, statistics and summary), the paper's Table 1 and the command line;
# skyplan::bench.
list(APPEND SKYPLAN_BENCH_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/PlannerRegistry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BenchmarkConfig.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PaperTable.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BenchmarkRunner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BenchProblem.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GuardedPlanner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PlannerArenaLog.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ProgressLine.cpp
  ${CMAKE_CURRENT_LIST_DIR}/RunEvents.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SavedPaths.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Simplify.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Statistics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Summary.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PlanbenchCli.cpp
)
