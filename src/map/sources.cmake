# Sources of the map area (paths relative to src/).
list(APPEND SKYPLAN_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/VoxelGrid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SafetyBuffer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityGenerator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/UrbanMap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapFileUtil.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MovingAiIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/DistanceField.cpp
  ${CMAKE_CURRENT_LIST_DIR}/OctoMapIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/BoxDecomposition.cpp
)
