# Tank geometry to equivalent mechanical models (include/slosh/tanks, docs/tanks.md).
slosh_add_test(tank_modes_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tank_modes_test.cpp)
# Propellant depletion over the burn (include/slosh/tanks/depletion.hpp, docs/theory.md section 9).
slosh_add_test(depletion_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/depletion_test.cpp LIBS slosh::cvode)
