// SPDX-License-Identifier: MIT
// Former name of control/lyapunov_laws.hpp (the Lyapunov control laws); kept for existing code.
#pragma once

/// @file
/// Deprecated path: include slosh/control/lyapunov_laws.hpp. (The matrix Lyapunov equation,
/// solve_lyapunov(), lives in control/riccati.hpp.)
#include "slosh/control/lyapunov_laws.hpp"
