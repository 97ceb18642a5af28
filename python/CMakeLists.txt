# The Python module `ppfc` (docs/python.md): pybind11 bindings of the libraries below
# apps/ (kinematics, nlp and the solvers, the OCP, the controller, scenarios, the closed
# loop and campaigns) plus a small pure-Python layer (python/ppfc/: Dask campaigns).
#
# The interpreter: Python_EXECUTABLE when given, else Debian's /usr/bin/python3 (where
# Debian's python3-numpy, python3-pytest and python3-distributed live) before whatever
# `python3` is first on PATH (a pyenv or venv interpreter may lack numpy).
#
# Off in sanitizer builds (PPFC_SANITIZE): an ASan-instrumented extension module cannot
# be loaded into the uninstrumented interpreter (the ASan runtime must come first), so
# the ASan tree (scripts/build.sh asan) builds and tests no Python.
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED PYTHON_EXECUTABLE)
  find_program(_ppfc_python3 NAMES python3 HINTS /usr/bin NO_DEFAULT_PATH)
  if(NOT _ppfc_python3)
    find_program(_ppfc_python3 NAMES python3)
  endif()
  if(_ppfc_python3)
    set(Python_EXECUTABLE ${_ppfc_python3})
  endif()
elseif(DEFINED PYTHON_EXECUTABLE AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE ${PYTHON_EXECUTABLE})
endif()
find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET HINTS /usr/lib/cmake/pybind11)
endif()
if(Python_FOUND AND pybind11_FOUND AND NOT PPFC_SANITIZE AND TARGET ppfc_plot)
  set(_ppfc_python_default ON)
else()
  set(_ppfc_python_default OFF)
endif()
option(PPFC_BUILD_PYTHON "Build the Python module ppfc (pybind11; off under sanitizers)"
  ${_ppfc_python_default})
if(NOT PPFC_BUILD_PYTHON)
  message(STATUS "ppfc Python module: off")
  return()
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "PPFC_BUILD_PYTHON needs Python 3 (Development.Module) and pybind11 "
    "(Debian: python3-dev pybind11-dev)")
endif()
if(NOT TARGET ppfc_plot)
  message(FATAL_ERROR "PPFC_BUILD_PYTHON needs PPFC_BUILD_APPS (simulate(out=...) writes "
    "the plots of apps/plot; the tests compare with the ppfc program)")
endif()
if(PPFC_SANITIZE)
  message(FATAL_ERROR "PPFC_BUILD_PYTHON: the module cannot load into an uninstrumented "
    "interpreter; build it without PPFC_SANITIZE")
endif()
message(STATUS "ppfc Python module: ${Python_EXECUTABLE} (${Python_VERSION})")

# The package folder in the build tree: build/python/ppfc/{__init__.py,_ppfc*.so}, so
# PYTHONPATH=build/python imports it as installed.
# NO_EXTRAS: no link-time optimisation (minutes of serial link time on a 2-core machine);
# the hot code is in the ppfc libraries, built as for every other program.
pybind11_add_module(ppfc_python MODULE NO_EXTRAS
  src/module.cpp src/kinematics.cpp src/nlp.cpp src/expr.cpp src/opti.cpp src/scenario.cpp src/simulate.cpp
  src/control.cpp src/campaign.cpp)
set_target_properties(ppfc_python PROPERTIES OUTPUT_NAME _ppfc
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ppfc)
target_link_libraries(ppfc_python PRIVATE ppfc::sim ppfc::solvers ppfc_plot
  nlohmann_json::nlohmann_json ppfc_warnings)
set(_ppfc_py_sources __init__.py _campaign.py _expr.py _opti.py)
foreach(f ${_ppfc_py_sources})
  configure_file(ppfc/${f} ${CMAKE_CURRENT_BINARY_DIR}/ppfc/${f} COPYONLY)
endforeach()

# Installed into the interpreter's site-packages layout under the prefix
# (<prefix>/lib/python3.X/site-packages), or PPFC_PYTHON_INSTALL_DIR.
set(PPFC_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
  CACHE STRING "Where cmake --install puts the ppfc package (relative: under the prefix)")
install(TARGETS ppfc_python LIBRARY DESTINATION ${PPFC_PYTHON_INSTALL_DIR}/ppfc COMPONENT python)
list(TRANSFORM _ppfc_py_sources PREPEND ppfc/)
install(FILES ${_ppfc_py_sources} DESTINATION ${PPFC_PYTHON_INSTALL_DIR}/ppfc COMPONENT python)

# pytest under ctest (Release tree). Labelled `python`: ctest -L python runs them alone.
if(PPFC_BUILD_TESTS)
  # ensurepip, setuptools, wheel: test_pip_install's venv and `pip install .`.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest, ensurepip, setuptools, wheel"
    RESULT_VARIABLE _ppfc_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(_ppfc_pytest_missing)
    message(FATAL_ERROR "${Python_EXECUTABLE} lacks numpy, pytest, venv, setuptools or wheel "
      "(Debian: python3-numpy python3-pytest python3-venv python3-setuptools python3-wheel; "
      "scripts/install-deps.sh), or configure with -DPPFC_BUILD_PYTHON=OFF")
  endif()
  file(GLOB _ppfc_py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${_ppfc_py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PPFC_CLI=$<TARGET_FILE:ppfc_cli>;PPFC_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;PPFC_BUILD_DIR=${PROJECT_BINARY_DIR};PPFC_PYTHON_INSTALL_DIR=${PPFC_PYTHON_INSTALL_DIR};PPFC_CMAKE=${CMAKE_COMMAND}")
  endforeach()
endif()
