# SPDX-License-Identifier: MIT
# ctest cases of the reproduction programs; included by examples/CMakeLists.txt when SLOSH_BUILD_TESTS.
#
# Each program runs once into a fresh directory (test example.<prog>.run, a fixture), then
# example_check reads its CSV files (tests example.<prog>.check.*). Bad command lines must fail
# with a message and create nothing (example.<prog>.bad.*). All runs use the default 660 s
# horizon: every run takes well under a second, so the checks see the whole burn.

add_executable(example_check tests/example_check.cpp)
target_link_libraries(example_check PRIVATE CLI11::CLI11 slosh_warnings)

set(SLOSH_EXAMPLE_TEST_DIR "${CMAKE_CURRENT_BINARY_DIR}/example-tests")
set(_gimbal_rad 0.0872664626)  # 5 deg plus 3e-12
set(_ms_cols "t,v_x,v_z,theta,theta_dot")
set(_cmd "delta_cmd,M_cmd,saturated,infeasible")  # slosh::CsvWriter, after delta and M

# slosh_example_run(<prog> [ARGS ...] [EXPECT files...]): fixture example.<prog>.
function(slosh_example_run prog)
  cmake_parse_arguments(R "" "PATTERN" "ARGS;EXPECT" ${ARGN})
  add_test(NAME example.${prog}.run
           COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:${prog}> -DOUT=${SLOSH_EXAMPLE_TEST_DIR}/${prog}
                   "-DARGS=${R_ARGS}" "-DEXPECT=${R_EXPECT}" "-DPATTERN=${R_PATTERN}"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/run_example.cmake")
  set_tests_properties(example.${prog}.run PROPERTIES FIXTURES_SETUP example.${prog} TIMEOUT 120)
endfunction()

# slosh_example_check(<prog> <name> <csv> checker-args...): needs the fixture.
function(slosh_example_check prog name csv)
  add_test(NAME example.${prog}.check.${name}
           COMMAND example_check "${SLOSH_EXAMPLE_TEST_DIR}/${prog}/${csv}" ${ARGN})
  set_tests_properties(example.${prog}.check.${name} PROPERTIES FIXTURES_REQUIRED example.${prog})
endfunction()

# slosh_example_bad(<prog> <name> <regex> args...): the command line must be rejected cleanly.
function(slosh_example_bad prog name pattern)
  add_test(NAME example.${prog}.bad.${name}
           COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:${prog}>
                   -DOUT=${SLOSH_EXAMPLE_TEST_DIR}/bad-${prog}-${name} "-DARGS=${ARGN}" "-DPATTERN=${pattern}"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/expect_failure.cmake")
endfunction()

# --- two inner masses: thesis gains (ideal), limited tuning, printed law -----------------------
slosh_example_run(two_mass_lyapunov ARGS --no-plots
                  EXPECT two_mass_lyapunov_thesis.csv two_mass_lyapunov_limited.csv
                         two_mass_lyapunov_printed.csv summary_two_mass_lyapunov.csv
                  PATTERN "What each run achieves")
slosh_example_check(two_mass_lyapunov thesis two_mass_lyapunov_thesis.csv
  --columns "${_ms_cols},s_1,s_2,s_1_dot,s_2_dot,delta,M,${_cmd},u1,u2,sin_required,V,V_dot,slosh_out_of_bounds"
  --final-near t=660:1e-9 --final-abs v_z=1e-6 --final-abs theta=1e-6
  --peak-min infeasible=1 --peak-min s_1=1 --peak-min slosh_out_of_bounds=1 --max V_dot=1e-8)
slosh_example_check(two_mass_lyapunov limited two_mass_lyapunov_limited.csv
  --columns "${_ms_cols},s_1,s_2,s_1_dot,s_2_dot,delta,M,${_cmd},u1,u2,sin_required,V,V_dot,slosh_out_of_bounds"
  --final-near t=660:1e-9 --max-abs delta=${_gimbal_rad} --max-abs M=300.000001
  --max-abs s_1=0.5 --max-abs s_2=0.5 --max infeasible=0 --max slosh_out_of_bounds=0
  # the physics of the limited gimbal: theta is brought back, v_z is not removed within the burn
  --final-abs theta=0.005 --final-min-abs v_z=10)
slosh_example_check(two_mass_lyapunov printed two_mass_lyapunov_printed.csv
  --final-near theta=1.5707963268:1e-6 --max t=1)
slosh_example_check(two_mass_lyapunov summary summary_two_mass_lyapunov.csv
  --where run=two_mass_lyapunov_limited --max saturated_s=10 --max infeasible_s=0 --max peak_delta_deg=5.0000001)
slosh_example_bad(two_mass_lyapunov unknown_option "no-such-option" --no-such-option)
slosh_example_bad(two_mass_lyapunov t_end_not_a_number "t-end" --t-end abc)
slosh_example_bad(two_mass_lyapunov t_end_negative "t-end" --t-end -1)
slosh_example_bad(two_mass_lyapunov gimbal_zero "gimbal-limit" --gimbal-limit 0)
slosh_example_bad(two_mass_lyapunov bad_controller "controller" --controller lqr)
slosh_example_bad(two_mass_lyapunov bad_tuning "tuning" --tuning thesis,fast)
slosh_example_bad(two_mass_lyapunov gains_count "limited-gains" --limited-gains 1,2,3)
slosh_example_bad(two_mass_lyapunov dt_beyond_t_end "dt" --t-end 1 --dt 2)
slosh_example_bad(two_mass_lyapunov atol_zero "atol: value 0 must be > 0" --atol 0)
add_test(NAME example.two_mass_lyapunov.help COMMAND two_mass_lyapunov --help)
set_tests_properties(example.two_mass_lyapunov.help PROPERTIES PASS_REGULAR_EXPRESSION "--gimbal-limit")

# --- four inner masses ---------------------------------------------------------------------------
slosh_example_run(four_mass_lyapunov ARGS --no-plots
                  EXPECT four_mass_lyapunov_thesis.csv four_mass_lyapunov_limited.csv)
slosh_example_check(four_mass_lyapunov thesis four_mass_lyapunov_thesis.csv
  --columns "${_ms_cols},s_1,s_2,s_3,s_4,s_1_dot,s_2_dot,s_3_dot,s_4_dot,delta,M,${_cmd},u1,u2,sin_required,V,V_dot,slosh_out_of_bounds"
  --final-abs v_z=1e-6 --final-abs theta=1e-6 --peak-min infeasible=1 --peak-min slosh_out_of_bounds=1)
slosh_example_check(four_mass_lyapunov limited four_mass_lyapunov_limited.csv
  --max-abs delta=${_gimbal_rad} --max-abs M=300.000001 --max infeasible=0 --max slosh_out_of_bounds=0
  --final-abs theta=0.005)
slosh_example_bad(four_mass_lyapunov rtol_zero "rtol" --rtol 0)

# --- mass-spring LQR: thesis (3.33) uncontrollable, weak mode, our design flown ------------------
slosh_example_run(mass_spring_lqr ARGS --no-plots
                  EXPECT two_mass_lqr_ours.csv two_mass_lqr_ours_design.csv summary_mass_spring_lqr.csv
                  PATTERN "fails, as in the thesis")
slosh_example_check(mass_spring_lqr design two_mass_lqr_ours_design.csv
  --key-near thesis_lqr_failed=1:0 --key-near thesis_uncontrollable=1:0 --key-max thesis_kalman_rank=5
  --key-near proper1_weak=1:0 --key-min proper1_slowest_time_constant_s=1e5
  --key-max ours_slowest_pole_0=-0.0015 --key-max ours_slowest_pole_3=-0.0015)
slosh_example_check(mass_spring_lqr flown two_mass_lqr_ours.csv
  --columns "${_ms_cols},s_1,s_2,s_1_dot,s_2_dot,delta,M,${_cmd},slosh_out_of_bounds"
  --final-near t=660:1e-9 --max-abs delta=${_gimbal_rad} --max-abs M=300.000001
  --max-abs s_1=0.5 --max-abs s_2=0.5 --final-abs v_z=5 --final-abs theta=1e-3 --max infeasible=0)
slosh_example_bad(mass_spring_lqr bad_controller "controller" --controller lyapunov)
slosh_example_bad(mass_spring_lqr moment_negative "moment-limit" --moment-limit -5)

# --- pendulum LQR (section 4.2.1) ---------------------------------------------------------------
set(_pend_expect pendulum_lqr_thesis.csv pendulum_lqr_thesis_design.csv)
set(_pend_args "")
find_program(SLOSH_GNUPLOT gnuplot)
if(SLOSH_GNUPLOT)  # the plots are part of this run when gnuplot is installed
  list(APPEND _pend_expect pendulum_lqr_theta.png pendulum_lqr_psi_1.png pendulum_lqr_delta.png)
else()
  set(_pend_args --no-plots)
endif()
slosh_example_run(pendulum_lqr ARGS ${_pend_args} EXPECT ${_pend_expect})
slosh_example_check(pendulum_lqr design pendulum_lqr_thesis_design.csv
  --key-max pole_max_diff_to_printed=1e-4 --key-max K_rounded_max_diff_to_printed=5e-4
  --key-near K_1_1=0.3153:5e-4 --key-near K_1_2=1.2211:5e-4 --key-near K_1_3=-0.3495:5e-4
  --key-near K_1_4=-0.2697:5e-4 --key-near A_2_4=0.0002468:1e-7 --key-near B_2_1=0.7629:1e-4
  --key-max settling_theta_s=30 --key-max settling_psi_s=30 --key-max care_relative_residual=1e-12)
slosh_example_check(pendulum_lqr flown pendulum_lqr_thesis.csv
  --columns "${_ms_cols},psi_1,psi_1_dot,delta,M,${_cmd},slosh_out_of_bounds"
  --final-near t=660:1e-9 --max-abs theta@60=1e-6 --max-abs psi_1@60=1e-6
  --max-abs delta=${_gimbal_rad} --max saturated=0 --final-near v_z=0.8:0.2)
slosh_example_bad(pendulum_lqr slosh_bound_nan "slosh-bound" --slosh-bound nan)

# --- pendulum Lyapunov (section 4.2.2) ----------------------------------------------------------
slosh_example_run(pendulum_lyapunov ARGS --no-plots
                  EXPECT pendulum_lyapunov_thesis_ideal.csv pendulum_lyapunov_thesis_limited.csv)
slosh_example_check(pendulum_lyapunov ideal pendulum_lyapunov_thesis_ideal.csv
  --columns "${_ms_cols},psi_1,psi_1_dot,delta,M,${_cmd},u1,u2,sin_required,V,V_dot,slosh_out_of_bounds"
  --max V_dot=1e-8 --final-abs theta=1e-3 --final-abs psi_1=1e-2 --max infeasible=0)
slosh_example_check(pendulum_lyapunov limited pendulum_lyapunov_thesis_limited.csv
  --max-abs delta=${_gimbal_rad} --max-abs M=300.000001 --final-abs theta=1e-3 --final-abs psi_1=1e-2
  --max infeasible=0 --max slosh_out_of_bounds=0)
slosh_example_bad(pendulum_lyapunov bad_plant "plant" --plant real)

# --- PNG headings: each names the thesis figure it reproduces (docs/reproduction.md) -----------
if(SLOSH_GNUPLOT)
  function(slosh_plot_headings case)
    add_test(NAME example.plot_headings.${case}
             COMMAND "${CMAKE_COMMAND}" "-DGNUPLOT=${SLOSH_GNUPLOT}"
                     "-DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/plots/${case}.gp" "-DEXPECT=${ARGN}"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/plot_headings_check.cmake")
  endfunction()
  slosh_plot_headings(two_mass
    "two_mass_lyapunov_theta.png=3.3" "two_mass_lyapunov_v_x.png=3.4" "two_mass_lyapunov_v_z.png=3.5"
    "two_mass_lyapunov_s_1.png=3.6" "two_mass_lyapunov_s_2.png=3.7" "two_mass_lyapunov_delta.png=3.8"
    "two_mass_lyapunov_M.png=3.9" "two_mass_lyapunov_V.png=3.2")
  slosh_plot_headings(four_mass
    "four_mass_lyapunov_theta.png=3.10" "four_mass_lyapunov_v_x.png=3.11"
    "four_mass_lyapunov_v_z.png=3.12" "four_mass_lyapunov_s_1.png=3.13"
    "four_mass_lyapunov_s_2.png=3.14" "four_mass_lyapunov_s_3.png=3.15"
    "four_mass_lyapunov_s_4.png=3.16" "four_mass_lyapunov_delta.png=3.17"
    "four_mass_lyapunov_M.png=3.18")
  slosh_plot_headings(mass_spring_lqr
    "two_mass_lqr_ours_theta.png=none" "two_mass_lqr_ours_v_x.png=none"
    "two_mass_lqr_ours_v_z.png=none" "two_mass_lqr_ours_s_1.png=none"
    "two_mass_lqr_ours_s_2.png=none" "two_mass_lqr_ours_delta.png=none" "two_mass_lqr_ours_M.png=none")
  slosh_plot_headings(pendulum_lqr
    "pendulum_lqr_theta.png=none" "pendulum_lqr_v_x.png=4.2" "pendulum_lqr_v_z.png=none"
    "pendulum_lqr_psi_1.png=none" "pendulum_lqr_delta.png=none" "pendulum_lqr_M.png=none")
  slosh_plot_headings(pendulum_lyapunov
    "pendulum_lyapunov_theta.png=none" "pendulum_lyapunov_v_x.png=4.2"
    "pendulum_lyapunov_v_z.png=none" "pendulum_lyapunov_psi_1.png=none"
    "pendulum_lyapunov_delta.png=none" "pendulum_lyapunov_M.png=none" "pendulum_lyapunov_V.png=none")
endif()

# --- propellant depletion (issue #14): tanks whose first mode matches Tables 3.1 / 4.1 at t = 0 ---
set(_dep_expect depletion_two_mass_lyapunov_constant.csv depletion_two_mass_lyapunov_depleting.csv
                depletion_two_mass_lyapunov_scheduled.csv depletion_pendulum_lqr_constant.csv
                depletion_pendulum_lqr_depleting.csv depletion_results.csv summary_depletion.csv
                depletion_pendulum_lqr_depleting.csv.meta.json)
set(_dep_pngs depletion_two_mass_lyapunov_frequency.png depletion_two_mass_lyapunov_slosh_mass.png
              depletion_two_mass_lyapunov_mass.png depletion_two_mass_lyapunov_response.png
              depletion_pendulum_lqr_frequency.png depletion_pendulum_lqr_slosh_mass.png
              depletion_pendulum_lqr_mass.png depletion_pendulum_lqr_response.png)
set(_dep_args "")
if(SLOSH_GNUPLOT)  # the plots are part of this run when gnuplot is installed
  list(APPEND _dep_expect ${_dep_pngs})
else()
  set(_dep_args --no-plots)
endif()
slosh_example_run(depletion ARGS ${_dep_args} EXPECT ${_dep_expect}
                  PATTERN "depletion_pendulum_lqr_depleting: burn-out at t = ")
# Every value of a run finite (example_check fails a predicate on NaN): |x| <= 1e12 on each column
# (but delta_cmd, NaN by design at samples where no real gimbal angle realizes the command).
function(slosh_depletion_finite out)
  set(args "")
  foreach(c IN LISTS ARGN)
    list(APPEND args --max-abs ${c}=1e12)
  endforeach()
  set(${out} ${args} PARENT_SCOPE)
endfunction()
set(_dep_derived "fill_height,total_mass,mass_centre,pitch_inertia,a_x,slosh_out_of_bounds")
set(_dep_ms_cols "${_ms_cols},s_1,s_2,s_1_dot,s_2_dot,propellant_mass,delta,M,${_cmd},u1,u2,sin_required,V,V_dot,omega_1,omega_2,m_1,m_2,${_dep_derived}")
set(_dep_pd_cols "${_ms_cols},psi_1,psi_1_dot,propellant_mass,delta,M,${_cmd},omega_1,m_1,${_dep_derived}")
string(REPLACE "," ";" _l "${_dep_ms_cols}")
list(REMOVE_ITEM _l delta_cmd)  # NaN by design where no real gimbal angle gives the command
slosh_depletion_finite(_dep_ms_finite ${_l})
string(REPLACE "," ";" _l "${_dep_pd_cols}")
slosh_depletion_finite(_dep_pd_finite ${_l})
# The derived tanks match the tables at t = 0; the burn-out time is the analytic
# (m_F0 - residual) / q to 1e-6; the table's fuel does not last the 660 s burn (I_sp = 315 s);
# nothing non-finite in any run.
slosh_example_check(depletion results depletion_results.csv
  --key-near two_mass_m_F0_kg=406.5:1e-9 --key-near two_mass_m_1_derived=195:1e-9
  --key-near two_mass_omega_1_derived=2.45367333207:1e-9 --key-near two_mass_L_1_derived=-0.145:1e-12
  --key-near two_mass_q_kg_s=0.793112610094:1e-9 --key-near two_mass_burnout_analytic_s=502.28680635:1e-6
  --key-near pendulum_m_1_derived=100:1e-9 --key-near pendulum_length_derived_m=0.2:1e-12
  --key-near pendulum_hinge_derived_m=0:1e-12 --key-max pendulum_total_mass_rel_diff=1e-12
  --key-max pendulum_mass_centre_diff_m=1e-12
  --key-near two_mass_scheduled_burned_out=1:0 --key-max two_mass_scheduled_burnout_rel_error=1e-6
  --key-near pendulum_depleting_burned_out=1:0 --key-max pendulum_depleting_burnout_rel_error=1e-6
  --key-near two_mass_constant_t_reached_s=660:1e-9 --key-near pendulum_constant_t_reached_s=660:1e-9
  --key-near two_mass_lasts_660=0:0 --key-near pendulum_lasts_660=0:0
  --key-max two_mass_nonfinite=0 --key-max pendulum_nonfinite=0
  --key-max two_mass_constant_energy_residual=1e-5 --key-max two_mass_depleting_energy_residual=1e-5
  --key-max two_mass_scheduled_energy_residual=1e-5 --key-max pendulum_depleting_energy_residual=1e-5)
slosh_example_check(depletion two_mass_constant depletion_two_mass_lyapunov_constant.csv
  --columns "${_dep_ms_cols}" ${_dep_ms_finite}
  --final-near t=660:1e-9 --min propellant_mass=406.5 --max propellant_mass=406.5
  --max-abs delta=${_gimbal_rad} --max-abs M=300.000001 --max slosh_out_of_bounds=0 --final-abs theta=0.005)
# The constant-mass controller (input map of the t = 0 vehicle) loses the attitude at about 447 s.
slosh_example_check(depletion two_mass_depleting depletion_two_mass_lyapunov_depleting.csv
  --columns "${_dep_ms_cols}" ${_dep_ms_finite}
  --final-near theta=1.5707963268:1e-6 --final-near t=447:20 --min propellant_mass=8.1299
  --max-abs delta=${_gimbal_rad} --max-abs M=300.000001)
# The depletion-aware input map flies to burn-out: propellant down to the 2 % residual, never below.
slosh_example_check(depletion two_mass_scheduled depletion_two_mass_lyapunov_scheduled.csv
  --columns "${_dep_ms_cols}" ${_dep_ms_finite}
  --final-near t=502.28680635:1e-6 --final-near propellant_mass=8.13:1e-9 --min propellant_mass=8.1299
  --max-abs delta=${_gimbal_rad} --max slosh_out_of_bounds=0 --final-abs theta=0.005
  --final-near omega_1=0.5432:1e-3)
slosh_example_check(depletion pendulum_constant depletion_pendulum_lqr_constant.csv
  --columns "${_dep_pd_cols}" ${_dep_pd_finite}
  --final-near t=660:1e-9 --max-abs theta@60=1e-6 --max-abs psi_1@60=1e-6 --max-abs delta=${_gimbal_rad})
slosh_example_check(depletion pendulum_depleting depletion_pendulum_lqr_depleting.csv
  --columns "${_dep_pd_cols}" ${_dep_pd_finite}
  --final-near t=304.54258920:1e-6 --final-near propellant_mass=4.62752275:1e-7
  --min propellant_mass=4.6275 --max-abs theta@60=1e-6 --max-abs psi_1@60=1e-6
  --max-abs delta=${_gimbal_rad} --final-near a_x=4.86:1e-2)
slosh_example_check(depletion summary summary_depletion.csv
  --where run=depletion_pendulum_lqr_depleting --max peak_delta_deg=5.0000001 --max infeasible_s=0)
slosh_example_bad(depletion isp_negative "--isp: value -1 must be > 0" --isp -1)
slosh_example_bad(depletion isp_not_a_number "--isp" --isp abc)
slosh_example_bad(depletion residual_too_large "residual-fraction" --residual-fraction 0.9)
slosh_example_bad(depletion h_over_r "pendulum-h-over-r" --pendulum-h-over-r 0.1)
slosh_example_bad(depletion bad_case "case" --case four_mass)
add_test(NAME example.depletion.help COMMAND depletion --help)
set_tests_properties(example.depletion.help PROPERTIES PASS_REGULAR_EXPRESSION "--isp")
if(SLOSH_GNUPLOT)
  set(_dep_headings "")
  foreach(png IN LISTS _dep_pngs)
    list(APPEND _dep_headings "${png}=none")
  endforeach()
  slosh_plot_headings(depletion ${_dep_headings})
endif()

# --- the collected summary ----------------------------------------------------------------------
add_test(NAME example.reproduce_summary
         COMMAND reproduce_summary "${SLOSH_EXAMPLE_TEST_DIR}/two_mass_lyapunov")
set_tests_properties(example.reproduce_summary PROPERTIES
  FIXTURES_REQUIRED example.two_mass_lyapunov PASS_REGULAR_EXPRESSION "two_mass_lyapunov_limited"
  FIXTURES_SETUP example.summary_page)
# summary.md links the comparison with the thesis and explains every column of the table.
set(_page "${SLOSH_EXAMPLE_TEST_DIR}/two_mass_lyapunov/summary.md")
add_test(NAME example.reproduce_summary.page
         COMMAND sh -c "grep -q 'docs/reproduction.md](' '${_page}' && grep -q '^| energy res. | energy-balance residual' '${_page}' && grep -q '^| infeas. \\[s\\] |' '${_page}'")
set_tests_properties(example.reproduce_summary.page PROPERTIES FIXTURES_REQUIRED example.summary_page)

# docs/reproduction.md, section 3: the generated summary table against a fresh run of every
# program (the runs above, default options), within the tolerances stated there.
add_test(NAME doc.reproduction_summary
         COMMAND reproduce_summary "${SLOSH_EXAMPLE_TEST_DIR}" --recursive
                 --check-doc "${PROJECT_SOURCE_DIR}/docs/reproduction.md")
set_tests_properties(doc.reproduction_summary PROPERTIES FIXTURES_REQUIRED
  "example.two_mass_lyapunov;example.four_mass_lyapunov;example.mass_spring_lqr;example.pendulum_lqr;example.pendulum_lyapunov;example.depletion")

# --- spatial_avum: a 3-D AVUM-like burn (beyond the thesis) ---------------------------------------
# Its own directory, not under SLOSH_EXAMPLE_TEST_DIR: doc.reproduction_summary collects every
# summary_*.csv there with the planar programs' columns, and summary_spatial_avum.csv has its own.
set(_sp_dir "${CMAKE_CURRENT_BINARY_DIR}/spatial_avum_check")
set(_sp_expect spatial_avum_open_loop.csv spatial_avum_closed_loop.csv spatial_avum_lqr.csv
               summary_spatial_avum.csv margins_spatial_avum.csv)
set(_sp_args "")
if(SLOSH_GNUPLOT)  # the plots are part of this run when gnuplot is installed
  list(APPEND _sp_expect spatial_avum_attitude.png spatial_avum_gimbal.png spatial_avum_bobs.png
                         spatial_avum_energy.png)
else()
  set(_sp_args --no-plots)
endif()
add_test(NAME example.spatial_avum.run
         COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:spatial_avum> -DOUT=${_sp_dir}
                 "-DARGS=${_sp_args}" "-DEXPECT=${_sp_expect}" "-DPATTERN=BEYOND THE THESIS"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/run_example.cmake")
set_tests_properties(example.spatial_avum.run PROPERTIES FIXTURES_SETUP example.spatial_avum TIMEOUT 60)
function(slosh_spatial_check name csv)
  add_test(NAME example.spatial_avum.check.${name} COMMAND example_check "${_sp_dir}/${csv}" ${ARGN})
  set_tests_properties(example.spatial_avum.check.${name} PROPERTIES FIXTURES_REQUIRED example.spatial_avum)
endfunction()
# The closed loop removes the attitude errors and the roll rate within the gimbal's cone; the
# open loop does not (its axis cones by tens of degrees: the roll rate about a non-principal
# axis); both runs resolved (energy balance) with the quaternion kept on the unit sphere.
slosh_spatial_check(closed_loop summary_spatial_avum.csv --where run=spatial_avum_closed_loop
  --final-near t_reached_s=660:1e-9 --max final_pitch_abs_deg=0.1 --max final_yaw_abs_deg=0.1
  --max final_axis_error_deg=0.1 --max final_w_x_abs_rad_s=1e-3
  --max max_gimbal_deflection_deg=5.000000001 --max energy_residual_rel=1e-6
  --max max_quaternion_norm_error=1e-6 --max max_swing_1_deg=5.000001)
# The LQR with the slosh states does the same inside the cone, its first fuel mode swinging a
# little more (it trades slosh for pointing); every loop of both laws, broken at one channel or at
# all of them at once, keeps a disk margin above 1 at rest and with the roll rate. The PID of the
# same bandwidth pays for its integral with margin (docs/reproduction.md section 9): its disk
# margins stay above 0.9 (0.94 at rest: its gimbal loops are conditionally stable, a gain
# reduction by about 6 destabilizes them).
slosh_spatial_check(lqr summary_spatial_avum.csv --where run=spatial_avum_lqr
  --final-near t_reached_s=660:1e-9 --max final_axis_error_deg=0.1 --max final_w_x_abs_rad_s=1e-3
  --max max_gimbal_deflection_deg=5.000000001 --max energy_residual_rel=1e-6
  --max max_quaternion_norm_error=1e-6 --max max_swing_1_deg=6)
slosh_spatial_check(margins_pd margins_spatial_avum.csv --where law=pd --min-rows 8
  --min disk_alpha=1.0)
slosh_spatial_check(margins_lqr margins_spatial_avum.csv --where law=lqr --min-rows 8
  --min disk_alpha=1.0)
slosh_spatial_check(margins_pid margins_spatial_avum.csv --where law=pid --min-rows 8
  --min disk_alpha=0.9 --max disk_alpha=2.0)
slosh_spatial_check(open_loop summary_spatial_avum.csv --where run=spatial_avum_open_loop
  --final-near t_reached_s=660:1e-9 --min final_axis_error_deg=1 --min final_w_x_abs_rad_s=0.01
  --max max_gimbal_deflection_deg=0 --max energy_residual_rel=1e-6)
set(_sp_cols "t,v_x,v_y,v_z,w_x,w_y,w_z,q_w,q_x,q_y,q_z,psi_1,phi_1,psi_2,phi_2,s_z_3,s_y_3,s_z_4,s_y_4")
string(APPEND _sp_cols ",psi_1_dot,phi_1_dot,psi_2_dot,phi_2_dot,s_z_3_dot,s_y_3_dot,s_z_4_dot,s_y_4_dot")
string(APPEND _sp_cols ",roll,pitch,yaw,delta_p,delta_y,M_x,M_y,M_z")
string(APPEND _sp_cols ",lat_y_1,lat_z_1,lat_y_2,lat_z_2,lat_y_3,lat_z_3,lat_y_4,lat_z_4,energy_residual")
slosh_spatial_check(closed_loop_csv spatial_avum_closed_loop.csv --columns "${_sp_cols}"
  --min-rows 2000 --final-near t=660:1e-9 --max-abs delta_p=${_gimbal_rad} --max-abs delta_y=${_gimbal_rad}
  --max-abs pitch@120=1e-4 --max-abs yaw@120=1e-4 --max-abs M_y=0 --max-abs M_z=0)
# --- swirl: a spherical pendulum tank excited laterally (beyond the thesis) --------------------
# The program's sweep (steps of 0.005, 60 periods each): far from resonance the response is
# planar and the small-amplitude one of the excitation room's planar pendulum tank (within
# 3 %); sweeping up, the bob circles the axis in a band above resonance (swirl index near 1),
# which no planar model can show; sweeping down it stays planar at 1.03 (hysteresis).
set(_sw_dir "${CMAKE_CURRENT_BINARY_DIR}/swirl_check")
add_test(NAME example.swirl.run
         COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:swirl> -DOUT=${_sw_dir}
                 "-DARGS=--no-plots" "-DEXPECT=swirl_sweep.csv"
                 "-DPATTERN=swirl band" -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/run_example.cmake")
set_tests_properties(example.swirl.run PROPERTIES FIXTURES_SETUP example.swirl TIMEOUT 120)
function(slosh_swirl_check name)
  add_test(NAME example.swirl.check.${name} COMMAND example_check "${_sw_dir}/swirl_sweep.csv" ${ARGN})
  set_tests_properties(example.swirl.check.${name} PROPERTIES FIXTURES_REQUIRED example.swirl)
endfunction()
slosh_swirl_check(planar_below --where omega_ratio=0.9 --max-abs swirl_index=0.01
  --min amp_y_over_linear=0.97 --max amp_y_over_linear=1.03)
slosh_swirl_check(planar_above --where omega_ratio=1.1 --max-abs swirl_index=0.01
  --min amp_y_over_linear=0.97 --max amp_y_over_linear=1.03)
slosh_swirl_check(swirl_up --where point=up@1.02 --min swirl_index=0.9)
slosh_swirl_check(planar_down_at_1.03 --where point=down@1.03 --max-abs swirl_index=0.01)
slosh_example_bad(swirl measured_ge_periods "measured" --periods 5 --measured 5)
slosh_example_bad(spatial_avum omega_zero "omega" --omega 0)
slosh_example_bad(spatial_avum fuel_tank "fuel-tank" --fuel-tank cube)
slosh_example_bad(spatial_avum dt_beyond_t_end "dt" --t-end 1 --dt 2)
add_test(NAME example.spatial_avum.help COMMAND $<TARGET_FILE:spatial_avum> --help)
set_tests_properties(example.spatial_avum.help PROPERTIES PASS_REGULAR_EXPRESSION "BEYOND THE THESIS")
# --vehicle: the 3-D AVUM-like vehicle described in JSON (examples/spatial/avum_3d.json: a
# spherical fuel tank by finite elements, an off-axis cylindrical oxidizer tank) flies both runs
# to the end; a file with a bad field is refused, naming it, before anything is written.
add_test(NAME example.spatial_avum.vehicle_file
         COMMAND $<TARGET_FILE:spatial_avum> --vehicle "${PROJECT_SOURCE_DIR}/examples/spatial/avum_3d.json"
                 --no-plots --dt 5 --out "${CMAKE_CURRENT_BINARY_DIR}/spatial_avum_json")
set_tests_properties(example.spatial_avum.vehicle_file PROPERTIES
  PASS_REGULAR_EXPRESSION "avum_3d.json \\(2 tanks, 3 elements.*spatial_avum_closed_loop +660")
add_test(NAME example.spatial_avum.bad_vehicle_file
         COMMAND $<TARGET_FILE:spatial_avum> --vehicle "${CMAKE_CURRENT_SOURCE_DIR}/tests/bad_vehicle.json"
                 --no-plots --out "${CMAKE_CURRENT_BINARY_DIR}/spatial_avum_bad_json")
set_tests_properties(example.spatial_avum.bad_vehicle_file PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_vehicle.json: tanks\\[0\\]\\.elements\\[0\\]\\.a = -0\\.3: must be > 0")
