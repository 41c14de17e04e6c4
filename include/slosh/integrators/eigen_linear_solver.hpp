// SPDX-License-Identifier: MIT
// Forwarding header: the Eigen LU linear solver now lives in slosh/integrators/linear_solvers.hpp.
#pragma once

#include "slosh/integrators/linear_solvers.hpp"
