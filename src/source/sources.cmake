# Sources of the map-source layer (config -> source kind -> reader -> grid -> safety buffer),
# paths relative to src/. It uses the map and city areas; neither includes it.
list(APPEND SKYPLAN_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/MapSource.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapSourceConfig.cpp
)
