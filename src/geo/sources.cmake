# Sources of the geo area (a map's CRS and the transform to WGS84), part of skyplan::io.
list(APPEND SKYPLAN_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/GeoFrame.cpp
)

# PROJ (Debian libproj-dev) does the transforms (GeoFrame) and projects GeoJSON longitude/latitude
# to metres (city/GeoJson.cpp). It is a private dependency of skyplan_io; the link is added once
# the skyplan_io target exists (this file is included before add_library), and the installed
# package finds PROJ again for skyplan::io (cmake/skyplanConfig.cmake.in).
find_package(PROJ CONFIG REQUIRED)
cmake_language(DEFER CALL target_link_libraries skyplan_io PRIVATE PROJ::proj)
