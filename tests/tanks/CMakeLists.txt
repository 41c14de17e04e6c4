# Tank geometry to equivalent mechanical models (include/slosh/tanks, docs/tanks.md).
slosh_add_test(tank_modes_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tank_modes_test.cpp)
# Propellant depletion over the burn (include/slosh/tanks/depletion.hpp, docs/theory.md section 9).
slosh_add_test(depletion_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/depletion_test.cpp LIBS slosh::cvode)
# Absurd input refused up front: non-finite arguments, plausibility bounds, mesh sizes (issue #26).
slosh_add_test(tank_input_bounds_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tank_input_bounds_test.cpp)

# tank_modes refuses absurd input up front, naming the option (issue #26); each case must end
# within seconds (before: --modes 1000000000 ran until killed).
if(SLOSH_BUILD_EXAMPLES)
  set(_tmb_dir "${CMAKE_CURRENT_BINARY_DIR}/tank_modes_bounds")
  function(slosh_tank_modes_bound name status pattern)
    cmake_parse_arguments(T "" "" "ARGS;ABSENT" ${ARGN})
    add_test(NAME tanks.tank_modes.${name}
             COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:tank_modes> "-DARGS=${T_ARGS}"
                     -DSTATUS=${status} "-DPATTERN=${pattern}" "-DABSENT=${T_ABSENT}"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/tank_modes_cli_check.cmake")
    set_tests_properties(tanks.tank_modes.${name} PROPERTIES TIMEOUT 20)
  endfunction()
  # Before: "--modes = 3: must be <= <nonsense>, a quarter of ..." (a 32-bit overflow).
  slosh_tank_modes_bound(fe_elements_huge 1
    "--fe-elements = 2147483647: gives a mesh .* needs about .* GiB, more than the bound of 8 GiB.*lower --fe-elements or --fe-order"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --fe-elements 2147483647)
  slosh_tank_modes_bound(fe_elements_40000 1 "--fe-elements = 40000: .*GiB"
    ARGS --shape capsule --radius 1 --fill-fraction 0.5 --fe-elements 40000)
  # Before: ran until killed (one-fill and sweep).
  slosh_tank_modes_bound(modes_huge_closed 1 "--modes = 1e\\+09: must be <= 1000 for the closed form"
    ARGS --shape cylinder --radius 1 --fill-fraction 0.5 --modes 1000000000)
  slosh_tank_modes_bound(modes_huge_sweep 1 "--modes = 1e\\+09: must be <= 1000"
    ARGS --shape cylinder --radius 1 --sweep-fill 3 --modes 1000000000 --out "${_tmb_dir}/sweep"
    ABSENT "${_tmb_dir}/sweep")
  slosh_tank_modes_bound(modes_huge_fe 1 "--modes = 1e\\+09: must be <= [0-9]+, a quarter"
    ARGS --shape sphere --radius 1 --fill-fraction 0.5 --modes 1000000000)
  slosh_tank_modes_bound(help_names_the_bounds 0 "at most 1000.*8 GiB" ARGS --help)
  # Before: m_F = inf and a NaN inertia, exit status 0.
  slosh_tank_modes_bound(radius_huge 1 "--radius = 1e\\+300: is implausible: .*\\[1e-6 m, 1000 m\\]"
    ARGS --shape cylinder --radius 1e300 --fill-fraction 0.5)
  slosh_tank_modes_bound(radius_tiny 1 "--radius = 1e-300: is implausible: .*\\[1e-6 m, 1000 m\\]"
    ARGS --shape sphere --radius 1e-300 --fill-fraction 0.5)
  slosh_tank_modes_bound(length_huge 1 "--length = 1e\\+300: is implausible"
    ARGS --shape capsule --radius 1 --length 1e300 --fill-fraction 0.5)
endif()
