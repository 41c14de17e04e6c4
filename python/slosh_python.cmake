# Finds what the Python bindings (python/, issue #16) need and sets SLOSH_PYTHON_AVAILABLE:
# Python 3 (Interpreter, Development.Module, NumPy) and pybind11 >= 2.10 (Debian: python3-dev
# python3-numpy pybind11-dev). Included by the top-level CMakeLists.txt before the option
# SLOSH_BUILD_PYTHON, whose default is ON when slosh is the top-level project and this succeeds.
set(SLOSH_PYTHON_AVAILABLE OFF)
if((NOT SLOSH_IS_TOP_LEVEL AND NOT SLOSH_BUILD_PYTHON)
   OR (DEFINED CACHE{SLOSH_BUILD_PYTHON} AND NOT SLOSH_BUILD_PYTHON))
  return()  # a consumer's add_subdirectory(), or switched off: do not look for Python
endif()
# The first python3 on PATH may be an interpreter without NumPy (a pyenv or virtualenv shim):
# then prefer the system interpreter, which has Debian's python3-numpy. An explicit
# -DPython3_EXECUTABLE=... always wins.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED CACHE{Python3_EXECUTABLE})
  find_program(_slosh_path_python3 NAMES python3 NO_CACHE)
  if(_slosh_path_python3)
    execute_process(COMMAND "${_slosh_path_python3}" -c "import numpy"
                    RESULT_VARIABLE _slosh_numpy_rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT _slosh_numpy_rc EQUAL 0 AND EXISTS /usr/bin/python3
       AND NOT _slosh_path_python3 STREQUAL "/usr/bin/python3")
      execute_process(COMMAND /usr/bin/python3 -c "import numpy"
                      RESULT_VARIABLE _slosh_numpy_rc OUTPUT_QUIET ERROR_QUIET)
      if(_slosh_numpy_rc EQUAL 0)
        message(STATUS "slosh: ${_slosh_path_python3} has no NumPy; using /usr/bin/python3 for "
                       "the Python bindings (set Python3_EXECUTABLE to choose another)")
        set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter")
      endif()
    endif()
  endif()
endif()
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  # pybind11's config looks for Python itself unless Python3 was found first (done above);
  # it must not be looked for without it (its fallback, FindPythonInterp, fails hard).
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND)
    set(SLOSH_PYTHON_AVAILABLE ON)
  endif()
endif()
if(NOT SLOSH_PYTHON_AVAILABLE)
  message(STATUS "slosh: Python bindings not available (need Python 3 with its headers and "
                 "NumPy, and pybind11 >= 2.10: apt-get install python3-dev python3-numpy "
                 "pybind11-dev)")
endif()
