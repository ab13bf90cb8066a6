# Sources of the city area (CityJSON, GeoJSON), paths relative to src/, part of skyplan::io.
list(APPEND SKYPLAN_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/CityIo.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityJson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GeoJson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceModel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityModelLoader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityModelChecks.cpp
)

# PROJ (Debian libproj-dev) projects GeoJSON longitude/latitude to metres. It is a private
# dependency of skyplan_io; the link is added once the skyplan_io target exists (this file is
# included before add_library), and the installed package finds PROJ again for skyplan::io
# (cmake/skyplanConfig.cmake.in).
find_package(PROJ CONFIG REQUIRED)
cmake_language(DEFER CALL target_link_libraries skyplan_io PRIVATE PROJ::proj)
