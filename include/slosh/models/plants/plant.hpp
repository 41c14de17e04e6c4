// SPDX-License-Identifier: MIT
// The Plant concept: what ClosedLoop and simulate() integrate (defined in core/plant.hpp, so that
// the ODE room and linearize() can constrain on it).
#pragma once

#include "slosh/core/plant.hpp"
