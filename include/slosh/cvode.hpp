// SPDX-License-Identifier: MIT
// Umbrella header for slosh with SUNDIALS CVODE (link slosh::cvode): models plus simulation.
#pragma once

#include "slosh/integrators/cvode.hpp"
#include "slosh/integrators/observers.hpp"
#include "slosh/integrators/simulate.hpp"
#include "slosh/slosh.hpp"
