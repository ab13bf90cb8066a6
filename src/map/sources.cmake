# Sources of the map area (paths relative to src/), part of skyplan::core.
list(APPEND SKYPLAN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/VoxelGrid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SafetyBuffer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityGenerator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/UrbanMap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapFileUtil.cpp
  ${CMAKE_CURRENT_LIST_DIR}/DistanceField.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BoxDecomposition.cpp
)
