// SPDX-License-Identifier: MIT
// Umbrella header for the Eigen-only part of slosh (models, linearization).
#pragma once

#include "slosh/control/actuation.hpp"
#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/core/closed_loop.hpp"
#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/fuel.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/parameters.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/plants/commanded_acceleration.hpp"
#include "slosh/models/plants/plant.hpp"
#include "slosh/models/plants/rate_limited_gimbal.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/models/vehicle.hpp"
