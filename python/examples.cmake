# The Python forms of the C++ examples (examples/python/*.py): each runs its C++ program (built
# in this tree) and fails unless its numbers equal the program's summary rows. Included by
# python/CMakeLists.txt (which defines _slosh_py_env).
#
# The reproduction programs (examples/python/reproduction_common.py): the ideal-plant runs and
# the designs must equal the C++ numbers to 1e-12 relative (bit-identical), the physical-plant
# runs agree to the integrator's accuracy (the module's vehicles have a dynamic number of
# modes). Their summary rows come from slosh.campaign.compute_metrics (needs nlohmann-json).
if(nlohmann_json_FOUND)
  foreach(_case two_mass four_mass)
    if(TARGET ${_case}_lyapunov)
      add_test(NAME python.example.${_case}_lyapunov
               COMMAND "${Python3_EXECUTABLE}"
                       "${PROJECT_SOURCE_DIR}/examples/python/mass_spring_lyapunov.py"
                       --case ${_case} --controller all --tuning all
                       --out "${CMAKE_CURRENT_BINARY_DIR}/example_${_case}_lyapunov"
                       --cpp $<TARGET_FILE:${_case}_lyapunov>)
      set_tests_properties(python.example.${_case}_lyapunov PROPERTIES
                           ENVIRONMENT "${_slosh_py_env}" LABELS python TIMEOUT 60)
    endif()
  endforeach()
  if(TARGET mass_spring_lqr)
    add_test(NAME python.example.mass_spring_lqr
             COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/mass_spring_lqr.py"
                     --controller all --out "${CMAKE_CURRENT_BINARY_DIR}/example_mass_spring_lqr"
                     --cpp $<TARGET_FILE:mass_spring_lqr>)
    set_tests_properties(python.example.mass_spring_lqr PROPERTIES ENVIRONMENT "${_slosh_py_env}"
                         LABELS python TIMEOUT 60)
  endif()
  if(TARGET pendulum_lyapunov)
    add_test(NAME python.example.pendulum_lyapunov
             COMMAND "${Python3_EXECUTABLE}"
                     "${PROJECT_SOURCE_DIR}/examples/python/pendulum_lyapunov.py" --controller all
                     --out "${CMAKE_CURRENT_BINARY_DIR}/example_pendulum_lyapunov"
                     --cpp $<TARGET_FILE:pendulum_lyapunov>)
    set_tests_properties(python.example.pendulum_lyapunov PROPERTIES
                         ENVIRONMENT "${_slosh_py_env}" LABELS python TIMEOUT 60)
  endif()
endif()
# Tank geometry to slosh parameters (slosh.tanks): every JSON number of tank_modes --json to
# 1e-12 relative and its sweep CSVs as text.
if(TARGET tank_modes)
  add_test(NAME python.example.tank_modes
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/tank_modes.py"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/example_tank_modes"
                   --cpp $<TARGET_FILE:tank_modes>)
  set_tests_properties(python.example.tank_modes PROPERTIES ENVIRONMENT "${_slosh_py_env}"
                       LABELS python TIMEOUT 60)
endif()
# The 3-D AVUM burn (slosh.spatial): the full 660 s burn's three runs, every sample of them, the
# summary rows and the PD/LQR/PID margins rows must equal spatial_avum's to 1e-12 relative.
if(TARGET spatial_avum)
  add_test(NAME python.example.spatial_avum
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/python/spatial_avum.py"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/example_spatial_avum"
                   --cpp $<TARGET_FILE:spatial_avum>)
  set_tests_properties(python.example.spatial_avum PROPERTIES ENVIRONMENT "${_slosh_py_env}"
                       LABELS python TIMEOUT 60)
endif()
