// SPDX-License-Identifier: MIT
// Forwarding header: the closed loop (ClosedLoop, EventFunction) now lives in
// slosh/ode/closed_loop.hpp, the SUNDIALS-free ODE room.
#pragma once

#include "slosh/ode/closed_loop.hpp"
