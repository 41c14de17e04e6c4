// SPDX-License-Identifier: MIT
// The compiled core (core.hpp) for slosh.MassSpringVehicle: any number of mass-spring modes.
#include "core_vehicle.hpp"

SLOSH_PYTHON_CORE_INSTANCES(slosh::python::MassSpringV)
