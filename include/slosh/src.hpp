// SPDX-License-Identifier: MIT
// The separately compiled part of slosh: include in exactly one translation unit.
#pragma once

/// @file
/// With `SLOSH_SEPARATE_COMPILATION` defined in every translation unit of a program, compile
/// this header in exactly one of them (a .cpp holding only `#include <slosh/src.hpp>`), or link
/// the CMake target `slosh::compiled`. See slosh/core/config.hpp.

#if !defined(SLOSH_SEPARATE_COMPILATION)
#error "slosh/src.hpp is only for SLOSH_SEPARATE_COMPILATION builds (see slosh/core/config.hpp)"
#endif

#include "slosh/analysis/impl/loop_analysis.ipp"
#include "slosh/control/impl/controllability.ipp"
#include "slosh/control/impl/lqr.ipp"
#include "slosh/control/impl/riccati.ipp"
#include "slosh/excitation/impl/frequency_response.ipp"
#include "slosh/spatial/impl/linear.ipp"
#include "slosh/spatial/impl/lqr.ipp"
#include "slosh/tanks/impl/axisymmetric.ipp"
