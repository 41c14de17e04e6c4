// SPDX-License-Identifier: MIT
// Forwarding header: the Eigen LU linear solver now lives in slosh/cvode/linear_solvers.hpp.
#pragma once

#include "slosh/cvode/linear_solvers.hpp"
#include "slosh/cvode/options.hpp"
