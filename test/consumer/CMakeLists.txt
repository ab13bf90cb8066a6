# Packaging test: install skyplan into a prefix inside the build tree, then configure, build and
# run projects that use it only through find_package(skyplan CONFIG): project/ and examples/
# link the umbrella skyplan::skyplan, core/ io/ ompl/ bench/ each link one component alone, found
# with find_package(skyplan COMPONENTS <it>) (core/ also checks that nothing but Eigen and
# Threads was looked for).
set(_prefix ${PROJECT_BINARY_DIR}/consumer-prefix)
set(_projects ${CMAKE_CURRENT_SOURCE_DIR}/project)
foreach(component core io ompl bench)
  list(APPEND _projects ${CMAKE_CURRENT_SOURCE_DIR}/${component})
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  list(APPEND _projects ${PROJECT_SOURCE_DIR}/examples)
endif()
add_test(NAME consumer_package
  COMMAND ${CMAKE_COMMAND}
    -DSKYPLAN_BUILD=${PROJECT_BINARY_DIR}
    -DPREFIX=${_prefix}
    "-DPROJECTS=${_projects}"
    -DDATA_DIR=${PROJECT_SOURCE_DIR}/data
    -DGENERATOR=${CMAKE_GENERATOR}
    # An ASan/UBSan libskyplan.a needs the sanitizer runtimes in the consumer's link too.
    "-DCONSUMER_LINK_FLAGS=$<$<BOOL:${SKYPLAN_SANITIZE}>:-fsanitize=address,undefined>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer_package PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
