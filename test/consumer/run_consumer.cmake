# Installs skyplan from SKYPLAN_BUILD into PREFIX, then builds and runs each project in PROJECTS
# against the installed package. Each project must build a program `consumer_check` or a set of
# programs listed in its `run_checks.cmake`; here the convention is: the target named after the
# folder's CONSUMER_RUN variable is run with DATA_DIR as its argument.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

file(REMOVE_RECURSE ${PREFIX})
run(${CMAKE_COMMAND} --install ${SKYPLAN_BUILD} --prefix ${PREFIX})
foreach(project ${PROJECTS})
  get_filename_component(name ${project} NAME)
  set(bdir ${SKYPLAN_BUILD}/consumer-build-${name})
  file(REMOVE_RECURSE ${bdir})
  run(${CMAKE_COMMAND} -S ${project} -B ${bdir} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
      -DCMAKE_PREFIX_PATH=${PREFIX} "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_LINK_FLAGS}")
  run(${CMAKE_COMMAND} --build ${bdir})
  if(EXISTS ${project}/consumer_test.cmake)
    include(${project}/consumer_test.cmake)
  endif()
endforeach()
