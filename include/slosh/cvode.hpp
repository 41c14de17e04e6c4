// SPDX-License-Identifier: MIT
// Umbrella header for slosh with SUNDIALS CVODE (link slosh::cvode): models plus simulation.
#pragma once

#include "slosh/core/closed_loop.hpp"
#include "slosh/integrators/cvode.hpp"
#include "slosh/integrators/linear_solvers.hpp"
#include "slosh/integrators/observers.hpp"
#include "slosh/integrators/output_schedule.hpp"
#include "slosh/integrators/result.hpp"
#include "slosh/integrators/simulate.hpp"
#include "slosh/slosh.hpp"
