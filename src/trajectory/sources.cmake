# Sources of the trajectory area (paths relative to src/), part of skyplan::core.
list(APPEND SKYPLAN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/Trajectory.cpp
)
