# Sources of the city area (CityJSON, GeoJSON), paths relative to src/, part of skyplan::io.
list(APPEND SKYPLAN_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/CityIo.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityJson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GeoJson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceModel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityModelLoader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityModelChecks.cpp
)
