# planviz tests: Python unittest suites run by ctest. They need a python3 with Debian's
# python3-matplotlib and python3-numpy; a pyenv or venv python3 ahead of /usr/bin on PATH often
# lacks them, so the first interpreter that can import both is used.
set(_viz_candidates)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  list(APPEND _viz_candidates ${Python3_EXECUTABLE})
endif()
list(APPEND _viz_candidates /usr/bin/python3)
set(SKYPLAN_VIZ_PYTHON "" CACHE FILEPATH "python3 with matplotlib and numpy for planviz tests")
if(NOT SKYPLAN_VIZ_PYTHON)
  foreach(_py IN LISTS _viz_candidates)
    if(EXISTS ${_py})
      execute_process(COMMAND ${_py} -c "import matplotlib, numpy"
                      RESULT_VARIABLE _viz_rc OUTPUT_QUIET ERROR_QUIET)
      if(_viz_rc EQUAL 0)
        set(SKYPLAN_VIZ_PYTHON ${_py} CACHE FILEPATH
            "python3 with matplotlib and numpy for planviz tests" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT SKYPLAN_VIZ_PYTHON)
  # Still register the tests, so the missing dependency shows as a failure, not a silent skip.
  message(WARNING "planviz tests: no python3 with matplotlib and numpy found "
                  "(install python3-matplotlib python3-numpy: scripts/install-deps.sh)")
  set(SKYPLAN_VIZ_PYTHON python3)
endif()

find_program(SKYPLAN_OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics
             HINTS /usr/bin DOC "OMPL's log-to-database converter (Debian package ompl-demos)")

# FromPlanbenchLog / FromPlanbenchScene render a short run of skyplan's own planbench; registered once that tool is a
# target (it must be built before ctest runs, or the test fails saying so).
set(_viz_suites SceneFigures BenchFigures NoSolvedRuns BadInputs UserFacing TrajectoryFigure)
set(_viz_planbench "")
foreach(_t planbench planbench_tool)
  if(TARGET ${_t} AND NOT _viz_planbench)
    set(_viz_planbench "$<TARGET_FILE:${_t}>")
    list(APPEND _viz_suites FromPlanbenchLog FromPlanbenchScene)
  endif()
endforeach()

foreach(_suite IN LISTS _viz_suites)
  add_test(NAME viz.${_suite}
           COMMAND ${SKYPLAN_VIZ_PYTHON} -m unittest -v test_planviz.${_suite}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(viz.${_suite} PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "PLANVIZ=${PROJECT_SOURCE_DIR}/apps/planviz/planviz;PLANVIZ_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out;OMPL_BENCHMARK_STATISTICS=${SKYPLAN_OMPL_BENCHMARK_STATISTICS};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;SKYPLAN_PLANBENCH=${_viz_planbench}")
endforeach()
