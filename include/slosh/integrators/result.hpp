// SPDX-License-Identifier: MIT
// Forwarding header: Trajectory, IntegrationError, IntegrationFailure, IntegratorStats (formerly
// CvodeStats) and RootEvent (formerly CvodeRootEvent) now live in slosh/ode/result.hpp.
#pragma once

#include "slosh/ode/result.hpp"
