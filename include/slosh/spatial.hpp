// SPDX-License-Identifier: MIT
// Umbrella header of the spatial (3-D) vehicle: space, elements, vehicle, planar special case,
// tanks, the AVUM case, control laws, linear analysis and closed-loop runs
// (docs/theory-spatial.md). Campaigns are apart, as in the plane: <slosh/spatial/campaign.hpp>.
#pragma once

#include "slosh/spatial/actuation.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/elements.hpp"
#include "slosh/spatial/gimbal.hpp"
#include "slosh/spatial/linear.hpp"
#include "slosh/spatial/lqr.hpp"
#include "slosh/spatial/lyapunov.hpp"
#include "slosh/spatial/pid.hpp"
#include "slosh/spatial/planar.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/presets.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/tanks.hpp"
#include "slosh/spatial/vehicle.hpp"
