// SPDX-License-Identifier: MIT
// Forwarding header: the output schedules now live in slosh/ode/output_schedule.hpp, and
// integrate_times() with the stepper concept ScheduledStepper in slosh/ode/integrate.hpp and
// slosh/ode/stepper.hpp (none of them needs SUNDIALS).
#pragma once

#include "slosh/ode/integrate.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/ode/stepper.hpp"
