// SPDX-License-Identifier: MIT
// Header-only (default) or separately compiled numerics: the SLOSH_DECL linkage macro.
#pragma once

/// @file
/// slosh is header-only by default. The heavy non-template numerics (CARE, Lyapunov
/// equation, PBH and controllability tests, LQR, the tank's frequency response and modal
/// analysis, and the linear models of the two library tanks) can instead be compiled once, in
/// the style of
/// Asio's separate compilation: define `SLOSH_SEPARATE_COMPILATION` in every translation unit
/// and compile `<slosh/src.hpp>` in exactly one of them (or link the CMake target
/// `slosh::compiled`, which does both). Templates (models, policies, closed loops) stay in
/// the headers either way.

#if defined(SLOSH_SEPARATE_COMPILATION)
/// Separate compilation: functions are declared in the headers and defined once by src.hpp.
#define SLOSH_DECL
#else
/// Header-only mode (the default): every definition is an inline function in the headers.
#define SLOSH_HEADER_ONLY 1
#define SLOSH_DECL inline
#endif
