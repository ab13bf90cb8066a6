# Layering of the library's areas (check_layering.cmake lists the rules): the real tree must
# hold them, and a fixture whose map area includes the city loader and whose search area includes
# OMPL must be refused.
add_test(NAME layering.includes
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
add_test(NAME layering.catches_bounce
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering.catches_bounce PROPERTIES
  PASS_REGULAR_EXPRESSION "src/map/Bounce.cpp: the map area includes skyplan/city/CityModelLoader.h")
add_test(NAME layering.catches_core_third_party
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering.catches_core_third_party PROPERTIES
  PASS_REGULAR_EXPRESSION "src/search/UsesOmpl.cpp: the search area includes ompl/base/SpaceInformation.h")
