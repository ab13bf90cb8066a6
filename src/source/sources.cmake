# Sources of the map-source layer (config -> source kind -> reader -> grid -> safety buffer),
# paths relative to src/, part of skyplan::io. It uses map, io and city; none of them includes it.
list(APPEND SKYPLAN_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/MapSource.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapSourceConfig.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapGeo.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MapMission.cpp
  ${CMAKE_CURRENT_LIST_DIR}/Geofence.cpp
)
