// SPDX-License-Identifier: MIT
// Forwarding header: CVODE's dense linear solvers now live in slosh/cvode/linear_solvers.hpp
// (the choice, CvodeLinearSolver, in slosh/cvode/options.hpp).
#pragma once

#include "slosh/cvode/linear_solvers.hpp"
#include "slosh/cvode/options.hpp"
