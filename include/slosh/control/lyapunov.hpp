// SPDX-License-Identifier: MIT
// Former name of control/lyapunov_laws.hpp (the Lyapunov control laws): a forwarding header,
// deprecated and kept one minor version (CHANGELOG "Deprecated"; a header cannot be marked
// [[deprecated]]).
#pragma once

/// @file
/// Deprecated path: include slosh/control/lyapunov_laws.hpp. (The matrix Lyapunov equation,
/// solve_lyapunov(), lives in control/riccati.hpp.)
#include "slosh/control/lyapunov_laws.hpp"
