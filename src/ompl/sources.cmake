# Sources of the ompl area (paths relative to src/).
list(APPEND SKYPLAN_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/FclSegmentChecker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FclMotionValidator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/OctoMapValidityChecker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SafetyCostObjective.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FiniteSafetyCostObjective.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GridPlanner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/UrbanSpace.cpp
)
