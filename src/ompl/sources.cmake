# Sources of the ompl area (paths relative to src/), skyplan::ompl.
list(APPEND SKYPLAN_OMPL_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/FclSegmentChecker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FclMotionValidator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/OctoMapValidityChecker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SafetyCostObjective.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FiniteSafetyCostObjective.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GridPlanner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FallbackGrid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/PathRepair.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ImprovedAStar.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GridAStar.cpp
  ${CMAKE_CURRENT_LIST_DIR}/UrbanSpace.cpp
)
