# Checks which area of the library may include which (cmake -P, run by ctest):
#   cmake -DROOT=<source tree> -P check_layering.cmake
# Each rule names an area's folders (src/<area>, include/skyplan/<area>) and the include paths
# they must not name, as a regular expression on the path written in #include "..." or <...>.
# "skyplan/city/X.h" (public) and "city/X.h" (private, src/) are the same area.
#
#   map     (grid, buffer, voxel-file readers, generator): nothing of city/ or source/ (the layers
#           above it), nor of search/, ompl/, bench/.
#   city    (CityJSON, GeoJSON, the city-model loader): may use map/; nothing of source/,
#           search/, ompl/, bench/.
#   source  (config -> source kind -> reader -> grid -> buffer): may use map/ and city/;
#           nothing of search/, ompl/, bench/.
#   search  (the grid search core): nothing of ompl/ (skyplan's or OMPL's), octomap/, city/,
#           source/, bench/, nor the map readers (OctoMapIO.h, MovingAiIO.h, CityGenerator.h,
#           MapFileUtil.h): it sees a grid, not how it was made. (SceneFile.h uses the UrbanMap
#           type, so UrbanMap.h is allowed.)
#   config  (config files, atomic writes): nothing of city/, source/, search/, ompl/, bench/.
#           (ConfigFile.cpp reads files through map/MapFileUtil.h, so map/ is allowed.)
if(NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source tree> -P check_layering.cmake")
endif()

set(_area "(skyplan/)?")
set(rule_map "^${_area}(city|source|search|ompl|bench)/")
set(rule_city "^${_area}(source|search|ompl|bench)/")
set(rule_source "^${_area}(search|ompl|bench)/")
set(rule_search
    "^${_area}(ompl|city|source|bench)/|^octomap/|^${_area}map/(OctoMapIO|MovingAiIO|CityGenerator|MapFileUtil)\\.h$")
set(rule_config "^${_area}(city|source|search|ompl|bench)/")

set(violations "")
set(checked 0)
foreach(area map city source search config)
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
message(STATUS "layering holds: ${checked} files of map, city, source, search and config checked")
