// SPDX-License-Identifier: MIT
// Forwarding header, former path of slosh/integrators/tank_time_response.hpp (deprecated: kept
// one minor version, CHANGELOG "Deprecated"; a header cannot be marked [[deprecated]]). Include
// slosh/integrators/tank_time_response.hpp, or slosh/excitation/time_domain.hpp for the
// SUNDIALS-free part (simulate_tank() with Rk4Options, the harmonic fits).
#pragma once

#include "slosh/integrators/tank_time_response.hpp"
