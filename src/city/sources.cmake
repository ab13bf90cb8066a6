# Sources of the city area (CityJSON, GeoJSON), paths relative to src/.
list(APPEND SKYPLAN_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/CityIo.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityJson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/GeoJson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/SurfaceModel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityModelLoader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/CityModelChecks.cpp
)

# PROJ (Debian libproj-dev) projects GeoJSON longitude/latitude to metres. It is a private
# dependency of the library; the link is added once the skyplan target exists (this file is
# included before add_library), and the installed package finds PROJ again
# (cmake/skyplanConfig.cmake.in).
find_package(PROJ CONFIG REQUIRED)
cmake_language(DEFER CALL target_link_libraries skyplan PRIVATE PROJ::proj)
