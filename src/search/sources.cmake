# Sources of the search area (paths relative to src/), part of skyplan::core.
list(APPEND SKYPLAN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/SearchTypes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SegmentTraversal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GridSearch.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Shortcut.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PathMetrics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PathRefinement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BatchPlanner.cpp
)
