# Python bindings: the module slosh (pybind11; docs/python.md, issue #16). Added by the top-level
# CMakeLists.txt when SLOSH_BUILD_PYTHON is ON (python/slosh_python.cmake found Python 3 with
# NumPy and pybind11).
#
# The build tree holds an importable package: PYTHONPATH=<build>/python, `import slosh`.
# Vehicles are bound with any number of modes (N = Eigen::Dynamic) and double scalars; each
# vehicle kind's automatic-differentiation closed loop is compiled in its own translation unit
# so the units build in parallel. The CARE/LQR numerics and the fixed-N closed loops of the
# private reference runs come precompiled from slosh_instances (slosh::compiled inside).
if(NOT SLOSH_WITH_CVODE)
  message(FATAL_ERROR "SLOSH_BUILD_PYTHON needs SLOSH_WITH_CVODE=ON (simulate() is bound)")
endif()

# A static library linked into a shared module must be position independent.
set_target_properties(slosh_instances PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(_slosh_py_package "${CMAKE_CURRENT_BINARY_DIR}/slosh")

# The compiled core (src/core.hpp): closed loops, automatic differentiation and the tank solver
# behind plain functions, without pybind11; one unit per vehicle kind, and core_commanded.cpp:
# the two-mass commanded-acceleration loop's RHS and Jacobian for benchmarks/python/bench_lsoda.py.
add_library(slosh_python_core OBJECT
  src/core_mass_spring.cpp src/core_pendulum.cpp src/core_callable.cpp src/core_tanks.cpp
  src/core_commanded.cpp)
set_target_properties(slosh_python_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(slosh_python_core PRIVATE slosh::compiled slosh::cvode slosh_warnings)
# The tank solver (sparse Cholesky, eigensolvers) runs as fast at -O2 and compiles faster.
set_source_files_properties(src/core_tanks.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<CONFIG:Release>:-O2>")

# The binding units (pybind11, with src/common.hpp as a precompiled header). NO_EXTRAS: no
# link-time optimization (it would compile the module a second time at link) and no stripping.
pybind11_add_module(slosh_python MODULE NO_EXTRAS
  src/module.cpp src/errors.cpp src/models.cpp src/integration.cpp src/control.cpp
  src/analysis.cpp src/vehicles.cpp src/python_policy.cpp src/tanks.cpp src/reference.cpp)
set_target_properties(slosh_python PROPERTIES
  OUTPUT_NAME _slosh
  LIBRARY_OUTPUT_DIRECTORY "${_slosh_py_package}"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_precompile_headers(slosh_python PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src/common.hpp")
# The binding code is not where the time goes: -O1 compiles it about 30 % faster than -O3. The
# loop that calls a Python policy stays at -O3. (The core's objects come first on the link
# line, so the linker keeps their -O3 copies of the library's inline functions.)
target_compile_options(slosh_python PRIVATE "$<$<CONFIG:Release>:-O1>")
set_source_files_properties(src/python_policy.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<CONFIG:Release>:-O3>")
target_link_libraries(slosh_python PRIVATE slosh_python_core slosh_instances slosh::cvode
                      slosh_warnings)

# The pure-Python part of the package, copied next to the module whenever it changes.
set(_slosh_py_sources "${CMAKE_CURRENT_SOURCE_DIR}/slosh/__init__.py")
add_custom_command(OUTPUT "${_slosh_py_package}/__init__.py"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different ${_slosh_py_sources} "${_slosh_py_package}/"
  DEPENDS ${_slosh_py_sources}
  COMMENT "Python package slosh in ${_slosh_py_package}"
  VERBATIM)
add_custom_target(slosh_python_package ALL DEPENDS "${_slosh_py_package}/__init__.py")
add_dependencies(slosh_python slosh_python_package)

# --- Install: <prefix>/<SLOSH_PYTHON_INSTALL_DIR>/slosh/ -----------------------------------------
set(SLOSH_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Install directory of the Python package slosh, relative to CMAKE_INSTALL_PREFIX (or absolute); put it on PYTHONPATH unless it is on sys.path already (docs/python.md)")
if(SLOSH_INSTALL)
  install(TARGETS slosh_python LIBRARY DESTINATION "${SLOSH_PYTHON_INSTALL_DIR}/slosh")
  install(FILES ${_slosh_py_sources} DESTINATION "${SLOSH_PYTHON_INSTALL_DIR}/slosh")
endif()

# --- Tests (ctest): the pytest suite, the example, the benchmark's smoke run ---------------------
# Python packages the tests need (pytest, matplotlib) are checked once, at configure time.
function(_slosh_python_has module out)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import ${module}"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()
set(_slosh_py_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg")
_slosh_python_has(pytest _slosh_has_pytest)
if(_slosh_has_pytest)
  add_test(NAME python.pytest
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${PROJECT_SOURCE_DIR}/tests/python")
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${_slosh_py_env}" LABELS python
                       TIMEOUT 600)
else()
  message(STATUS "slosh: pytest not found for ${Python3_EXECUTABLE}: python.pytest not "
                 "registered (apt-get install python3-pytest)")
endif()
_slosh_python_has(matplotlib _slosh_has_matplotlib)
if(_slosh_has_matplotlib)
  add_test(NAME python.example.pendulum_lqr
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/pendulum_lqr.py"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/example_pendulum_lqr" --check)
  set_tests_properties(python.example.pendulum_lqr PROPERTIES ENVIRONMENT "${_slosh_py_env}"
                       LABELS python TIMEOUT 300)
else()
  message(STATUS "slosh: matplotlib not found for ${Python3_EXECUTABLE}: "
                 "python.example.pendulum_lqr not registered (apt-get install python3-matplotlib)")
endif()
if(SLOSH_INSTALL)
  # The install rules of this directory only (`cmake --install <build>/python`): the package,
  # nothing else, and no race with the consumer tests' install of the whole build tree.
  add_test(NAME python.install
           COMMAND "${CMAKE_COMMAND}" -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
                   -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_check
                   -DPYTHON=${Python3_EXECUTABLE} -DPYDIR=${SLOSH_PYTHON_INSTALL_DIR}
                   -P "${PROJECT_SOURCE_DIR}/tests/python/install_check.cmake")
  set_tests_properties(python.install PROPERTIES LABELS python TIMEOUT 120)
endif()
add_test(NAME python.benchmark.smoke
         COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/benchmarks/python/bench_python.py"
                 --smoke)
set_tests_properties(python.benchmark.smoke PROPERTIES ENVIRONMENT "${_slosh_py_env}"
                     LABELS python TIMEOUT 300)
# scipy's LSODA against the library on the two-mass burn (benchmarks/python/bench_lsoda.py,
# docs/benchmarks.md 0.6): one loose run each, about 1 s; skipped when the interpreter has no
# scipy (the script exits 77).
add_test(NAME python.benchmark.lsoda_smoke
         COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/benchmarks/python/bench_lsoda.py"
                 --smoke)
set_tests_properties(python.benchmark.lsoda_smoke PROPERTIES ENVIRONMENT "${_slosh_py_env}"
                     LABELS python TIMEOUT 60 SKIP_RETURN_CODE 77)
