# Sources of the io area (paths relative to src/), part of skyplan::io: the OctoMap and Moving AI
# readers and writers, the scene files (JSON) of planned paths, and the mission exports.
list(APPEND SKYPLAN_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/MissionExport.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MovingAiIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/OctoMapIO.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SceneFile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/QueryFile.cpp
)
