// SPDX-License-Identifier: MIT
// Umbrella header for the Eigen-only part of slosh (models, linearization).
#pragma once

#include "slosh/control/actuation.hpp"
#include "slosh/control/lyapunov.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/parameters.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/models/vehicle.hpp"
