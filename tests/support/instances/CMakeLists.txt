# slosh_instances: what the project's tests, examples and benchmarks would otherwise compile in
# every translation unit -- slosh::compiled (the CARE/LQR/controllability numerics) and the
# explicit instantiations of the recurring closed loops (closed_loops.hpp). Build-time device
# of this project only: never installed or exported.
add_library(slosh_instances STATIC
  closed_loops_physical.cpp closed_loops_actuated.cpp closed_loops_ideal.cpp
  closed_loops_campaign.cpp closed_loops_spatial.cpp)
target_include_directories(slosh_instances PUBLIC "${PROJECT_SOURCE_DIR}/tests/support")
target_link_libraries(slosh_instances PUBLIC slosh::compiled slosh::cvode PRIVATE slosh_warnings)
