# Sources of the config area (paths relative to src/).
list(APPEND SKYPLAN_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/ConfigFile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AtomicFile.cpp
)
