// SPDX-License-Identifier: MIT
// The compiled core (core.hpp) for slosh.PendulumVehicle: any number of pendulums.
#include "core_vehicle.hpp"

SLOSH_PYTHON_CORE_INSTANCES(slosh::python::PendulumV)
