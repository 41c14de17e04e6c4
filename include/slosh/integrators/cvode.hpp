// SPDX-License-Identifier: MIT
// Forwarding header: the CVODE wrapper is now the CVODE room, slosh/cvode/ (options.hpp,
// stepper.hpp, linear_solvers.hpp, callbacks.hpp, statistics.hpp, sundials.hpp), and its problem
// concepts, output schedules, drivers and results are in the ODE room, slosh/ode/.
#pragma once

#include "slosh/cvode/linear_solvers.hpp"
#include "slosh/cvode/options.hpp"
#include "slosh/cvode/stepper.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/problem.hpp"
#include "slosh/ode/result.hpp"
