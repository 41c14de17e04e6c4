# SPDX-License-Identifier: MIT
# ctest python.install: `cmake --install` of the Python package's build directory
# (<build>/python) into a fresh prefix, then `import slosh` from
# <prefix>/<SLOSH_PYTHON_INSTALL_DIR> alone (docs/python.md, "Install").
# cmake -DBUILD_DIR=... -DPREFIX=... -DPYTHON=... -DPYDIR=... -P install_check.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
if(IS_ABSOLUTE "${PYDIR}")
  set(site "${PYDIR}")
else()
  set(site "${PREFIX}/${PYDIR}")
endif()
if(NOT EXISTS "${site}/slosh/__init__.py")
  message(FATAL_ERROR "no slosh package under ${site}")
endif()
# Run from the prefix, with nothing but the installed package on the path.
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env --unset=PYTHONPATH "PYTHONPATH=${site}" PYTHONNOUSERSITE=1
          "${PYTHON}" -c "import slosh, os; p = slosh.presets.pendulum_table_4_1(); v = slosh.make_vehicle(p.parameters); tr = slosh.simulate(v, slosh.FixedInputs(), p.x0, 1.0, count=2); assert len(tr) == 3; assert os.path.realpath(slosh.__file__).startswith(os.path.realpath('${site}')), slosh.__file__; print('installed slosh', slosh.__version__, 'from', os.path.dirname(slosh.__file__))"
  WORKING_DIRECTORY "${PREFIX}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import of the installed slosh failed (${rc})")
endif()
