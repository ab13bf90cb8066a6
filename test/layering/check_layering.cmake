# Checks which area of the library may include which (cmake -P, run by ctest):
#   cmake -DROOT=<source tree> -P check_layering.cmake
# Each rule names an area's folders (src/<area>, include/skyplan/<area>) and the include paths
# they must not name, as a regular expression on the path written in #include "..." or <...>.
# "skyplan/city/X.h" (public) and "city/X.h" (private, src/) are the same area.
#
# The core (skyplan::core: config, map, search, trajectory) sees Eigen alone of the third-party
# libraries: none of its files includes octomap/, fcl/, ompl/, nlohmann/, boost/ or proj.h (its
# tests link skyplan::core alone, so the build refuses them too; this names the file and the
# line's path).
#
#   map     (grid, buffer, distance field, generator): nothing of io/, city/ or source/ (the
#           layers above it), nor of search/, ompl/, bench/.
#   search  (the grid search core): nothing of io/, ompl/ (skyplan's or OMPL's), city/, source/,
#           bench/, nor the map's generator or file helpers (CityGenerator.h, MapFileUtil.h): it
#           sees a grid, not how it was made.
#   trajectory (the flyable trajectory, skyplan::core): the rule of search, and it may use map/
#           and search/ (the segment walk); neither map/ nor search/ may include trajectory/.
#   config  (config files, atomic writes, the input file reader config/InputFile.h): nothing of
#           map/, io/, city/, source/, search/, ompl/, bench/ (the lowest area: map builds on it).
#   io      (OctoMap and Moving AI readers, scene files; skyplan::io): may use config/, map/ and
#           search/ (SceneFile.h uses UrbanMap and the search result types); nothing of city/,
#           source/, ompl/, bench/.
#   city    (CityJSON, GeoJSON, the city-model loader; skyplan::io): may use config/, map/;
#           nothing of io/, source/, search/, ompl/, bench/.
#   geo     (a map's CRS and the transform to WGS84; skyplan::io): PROJ and Eigen only, nothing
#           of skyplan's other areas (every area above the core may use it).
#   source  (config -> source kind -> reader -> grid -> buffer; skyplan::io): may use map/, io/
#           and city/; nothing of search/, ompl/, bench/.
if(NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source tree> -P check_layering.cmake")
endif()

set(_area "(skyplan/)?")
set(_core_third_party "^(octomap|fcl|ompl|nlohmann|boost)/|^proj\\.h$")
set(rule_map "^${_area}(geo|io|city|source|search|trajectory|ompl|bench)/|${_core_third_party}")
set(rule_search
    "^${_area}(geo|io|ompl|city|source|bench|trajectory)/|${_core_third_party}|^${_area}map/(CityGenerator|MapFileUtil)\\.h$")
set(rule_trajectory
    "^${_area}(geo|io|ompl|city|source|bench)/|${_core_third_party}|^${_area}map/(CityGenerator|MapFileUtil)\\.h$")
set(rule_config "^${_area}(map|geo|trajectory|io|city|source|search|ompl|bench)/|${_core_third_party}")
set(rule_io "^${_area}(city|source|ompl|bench)/|^fcl/")
set(rule_city "^${_area}(io|source|search|ompl|bench)/")
set(rule_source "^${_area}(search|ompl|bench)/")
set(rule_geo "^${_area}(config|map|search|io|city|source|ompl|bench)/|^(octomap|fcl|ompl|nlohmann|boost)/")

set(violations "")
set(checked 0)
foreach(area map search trajectory config geo io city source)
  set(files "")
  foreach(dir src/${area} include/skyplan/${area})
    if(IS_DIRECTORY ${ROOT}/${dir})
      file(GLOB_RECURSE found ${ROOT}/${dir}/*.h ${ROOT}/${dir}/*.hpp ${ROOT}/${dir}/*.cpp)
      list(APPEND files ${found})
    endif()
  endforeach()
  foreach(f ${files})
    math(EXPR checked "${checked} + 1")
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*$" "\\1" path "${line}")
      if(path MATCHES "${rule_${area}}")
        file(RELATIVE_PATH rel ${ROOT} ${f})
        list(APPEND violations "${rel}: the ${area} area includes ${path}")
      endif()
    endforeach()
  endforeach()
endforeach()

if(checked EQUAL 0)
  message(FATAL_ERROR "no source files found under ${ROOT}/src or ${ROOT}/include/skyplan")
endif()
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering broken (test/layering/check_layering.cmake lists the rules):\n  ${text}")
endif()
message(STATUS "layering holds: ${checked} files of map, search, trajectory, config, geo, io, city and source checked")
