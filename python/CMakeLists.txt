# The skyplan Python module (docs/python.md): the package python/skyplan (pure Python) and its
# native part skyplan._skyplan (pybind11), assembled in <build>/python/skyplan so that
# `PYTHONPATH=build/python python3 -c "import skyplan"` works after the normal build; `pip install .`
# (pyproject.toml, scikit-build-core) installs the same files (install component "python").
#
# SKYPLAN_BUILD_PYTHON: AUTO (default: ON when pybind11 and Python 3's development files are
# found and skyplan is the top-level project, with a STATUS message when not), ON (required) or
# OFF. The interpreter is
# Debian's /usr/bin/python3 when it exists (its python3-numpy / -pytest / -dask are the ones the
# tests and the Dask example use); pass -DPython3_EXECUTABLE=... to choose another.
set(SKYPLAN_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python module: AUTO (when pybind11 and Python 3 dev are found), ON or OFF")
set_property(CACHE SKYPLAN_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(NOT SKYPLAN_BUILD_PYTHON)  # OFF, FALSE, 0, ...
  message(STATUS "skyplan: Python module off (SKYPLAN_BUILD_PYTHON=${SKYPLAN_BUILD_PYTHON})")
  return()
endif()
set(_py_required "")
if(NOT SKYPLAN_BUILD_PYTHON STREQUAL "AUTO")
  set(_py_required REQUIRED)
elseif(NOT _skyplan_top)
  message(STATUS "skyplan: Python module not built (skyplan is a subproject; -DSKYPLAN_BUILD_PYTHON=ON builds it)")
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE AND NOT SKBUILD AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module ${_py_required})
if(Python3_FOUND)
  # pybind11 >= 2.6 uses the FindPython3 result above (its "FindPython mode").
  find_package(pybind11 2.6 CONFIG ${_py_required})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "skyplan: Python module not built: needs Python 3 with its development files and "
                 "pybind11 (Debian: apt-get install python3-dev pybind11-dev; "
                 "scripts/install-deps.sh installs them); -DSKYPLAN_BUILD_PYTHON=OFF silences this")
  return()
endif()
message(STATUS "skyplan: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

set(_pkg_dir ${PROJECT_BINARY_DIR}/python/skyplan)
# NO_EXTRAS: no LTO pass over the static libraries at link time (a long serial link for no
# measurable gain: the search runs inside libskyplan).
pybind11_add_module(_skyplan MODULE NO_EXTRAS src/skyplan_py.cpp)
target_link_libraries(_skyplan PRIVATE skyplan::core skyplan::io skyplan_build_flags)
set_target_properties(_skyplan PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${_pkg_dir}
  CXX_VISIBILITY_PRESET hidden)

# The pure-Python files next to the native module, copied at build time (edits are picked up).
set(_py_files __init__.py __init__.pyi py.typed)
set(_py_outputs "")
foreach(f ${_py_files})
  add_custom_command(OUTPUT ${_pkg_dir}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/skyplan/${f} ${_pkg_dir}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/skyplan/${f}
    COMMENT "python/skyplan/${f}" VERBATIM)
  list(APPEND _py_outputs ${_pkg_dir}/${f})
endforeach()
add_custom_target(skyplan_python ALL DEPENDS ${_py_outputs} _skyplan)

# pip install . (scikit-build-core installs component "python" into the wheel's platlib; the
# wheel's package folder python/skyplan brings the .py files itself).
install(TARGETS _skyplan LIBRARY DESTINATION skyplan COMPONENT python EXCLUDE_FROM_ALL)

# python.pytest: the pytest suite (python/tests) against the built module, with the skyplan tool
# for the comparisons with `skyplan plan --json` and `skyplan batch`.
if(SKYPLAN_BUILD_TESTS)
  set(_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
              "SKYPLAN_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  if(TARGET skyplan_tool)
    list(APPEND _py_env "SKYPLAN_TOOL=$<TARGET_FILE:skyplan_tool>")
  endif()
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 300 LABELS python
                       ENVIRONMENT "${_py_env}")
endif()
