# Sources of the config area (paths relative to src/), part of skyplan::core.
list(APPEND SKYPLAN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/ConfigFile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AtomicFile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/InputFile.cpp
)
