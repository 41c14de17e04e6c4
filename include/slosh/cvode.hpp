// SPDX-License-Identifier: MIT
// Umbrella header for slosh with SUNDIALS CVODE (link slosh::cvode): models plus simulation.
#pragma once

#include "slosh/cvode/callbacks.hpp"
#include "slosh/cvode/linear_solvers.hpp"
#include "slosh/cvode/options.hpp"
#include "slosh/cvode/statistics.hpp"
#include "slosh/cvode/stepper.hpp"
#include "slosh/cvode/sundials.hpp"
#include "slosh/integrators/csv_writer.hpp"
#include "slosh/integrators/simulate.hpp"
#include "slosh/ode/closed_loop.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/policy.hpp"
#include "slosh/ode/problem.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/ode/rk4.hpp"
#include "slosh/ode/stepper.hpp"
#include "slosh/slosh.hpp"
