# README tests (test/docs/README.md): every code block of README.md is built or run, read from
# README.md when the test runs (an edited README is what gets tested).
find_package(Python3 COMPONENTS Interpreter QUIET)
set(_docs_python python3)
if(Python3_Interpreter_FOUND)
  set(_docs_python ${Python3_EXECUTABLE})
endif()
set(_docs_slow 1)
if(SKYPLAN_SANITIZE)
  set(_docs_slow 3)  # planbench's time budget, for the ASan+UBSan build's slower planners
endif()

# docs.readme_cpp: each ```cpp block, compiled against skyplan installed from this build (as the
# README says: find_package + skyplan::skyplan), run from the source folder; must print a path.
add_test(NAME docs.readme_cpp
  COMMAND ${_docs_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_cpp.py
    --readme ${PROJECT_SOURCE_DIR}/README.md
    --source ${PROJECT_SOURCE_DIR}
    --build ${PROJECT_BINARY_DIR}
    --work ${CMAKE_CURRENT_BINARY_DIR}/readme_cpp
    --cmake ${CMAKE_COMMAND}
    --generator ${CMAKE_GENERATOR}
    --cxx ${CMAKE_CXX_COMPILER}
    "--launcher=${CMAKE_CXX_COMPILER_LAUNCHER}"
    # An ASan/UBSan libskyplan.a needs the sanitizer runtimes in the program's link too.
    "--link-flags=$<$<BOOL:${SKYPLAN_SANITIZE}>:-fsanitize=address,undefined>")
set_tests_properties(docs.readme_cpp PROPERTIES TIMEOUT 300 LABELS docs
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

# docs.readme_commands: every command line of README.md's shell blocks, run for real (short
# budgets for the ones that take minutes; scripts/*.sh parsed only; see the script's docstring).
if(TARGET skyplan_tool AND TARGET planbench)
  set(_docs_viz_python /usr/bin/python3)
  if(SKYPLAN_VIZ_PYTHON)
    set(_docs_viz_python ${SKYPLAN_VIZ_PYTHON})
  endif()
  add_test(NAME docs.readme_commands
    COMMAND ${_docs_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_commands.py
      --readme ${PROJECT_SOURCE_DIR}/README.md
      --source ${PROJECT_SOURCE_DIR}
      --build ${PROJECT_BINARY_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/readme_commands
      --python ${_docs_viz_python}
      --slow-factor ${_docs_slow})
  set(_docs_env "PYTHONDONTWRITEBYTECODE=1")
  if(SKYPLAN_SANITIZE)
    # OMPL 1.5's LazyPRM leak, which the README's planbench command meets (lsan-ompl.supp).
    list(APPEND _docs_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-ompl.supp")
  endif()
  set_tests_properties(docs.readme_commands PROPERTIES TIMEOUT 900 LABELS docs
                       ENVIRONMENT "${_docs_env}")
endif()
