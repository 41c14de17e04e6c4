// SPDX-License-Identifier: MIT
// Finite-element lateral (m = 1) sloshing of an axisymmetric tank (docs/tanks.md, "finite
// elements"): isoparametric Lagrange quadrilaterals of order p on a transfinite (Coons) map of
// the liquid's meridian domain, static condensation onto the free surface, and the equivalent
// mechanical model of the modes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/tanks/equivalent.hpp"
#include "slosh/tanks/geometry.hpp"

namespace slosh::tanks {

/// Mesh controls of the finite-element solver.
struct FeOptions {
  int order = 4;              ///< polynomial order p of the quadrilaterals, 1..8
  int surface_elements = 12;  ///< elements across the free-surface radius R(h), >= 1
  /// Cap on the number of elements along the wetted wall, as a multiple of surface_elements
  /// (limits the cost of very deep fills and of nearly full closed tanks), >= 2.
  int max_wall_factor = 12;
};

/// The most memory the finite-element solver may need for one fill [GiB]: its dense matrices
/// (K_IF and X = K_II^-1 K_IF, each interior x free-surface unknowns, and the free-surface
/// matrices of the eigenproblem) and the assembly's triplets. A mesh beyond it is refused before
/// anything is allocated (docs/tanks.md, "Plausibility bounds").
inline constexpr double kFeMaxMemoryGiB = 8.0;

/// Size of the mesh the solver builds for a fill (cheap; no assembly). Counts in 64 bits.
struct MeshSize {
  std::int64_t elements_r = 0;    ///< elements along the bottom/free-surface direction
  std::int64_t elements_z = 0;    ///< elements along the axis/side-wall direction
  int order = 0;                  ///< polynomial order p
  std::int64_t surface_dofs = 0;  ///< free-surface degrees of freedom p * elements_r
  std::int64_t total_dofs = 0;    ///< unknowns after removing the axis (Phi = 0 there for m = 1)
  /// Estimated peak memory of the solver's dense matrices and assembly [bytes] (at most
  /// kFeMaxMemoryGiB GiB: mesh_size() refuses larger meshes).
  std::int64_t memory_bytes = 0;
};

/// The mesh size the solver will use for a fill height h [m] (validates the options, the fill
/// height and the memory the mesh needs: std::invalid_argument naming
/// FeOptions.surface_elements, with the estimate in GiB, beyond kFeMaxMemoryGiB).
SLOSH_DECL MeshSize mesh_size(const TankShape& shape, double fill_height,
                              const FeOptions& options = {});

/// Equivalent model of the liquid in an axisymmetric tank by finite elements: fill height h [m]
/// above the tank bottom, axial acceleration a [m/s^2], density rho [kg/m^3], the lowest
/// n_modes lateral modes (at most a quarter of the free-surface degrees of freedom).
///
/// Solves  int_D (Phi_r^2 + Phi_z^2 + Phi^2/r^2) r dr dz = lambda int_F Phi^2 r dr  (Phi = 0 on
/// the axis) condensed onto the free surface, S u = lambda M u, and evaluates the modal masses,
/// heights, the rotation coefficient and the impulsive (all-mode) limits (docs/tanks.md).
/// Throws std::invalid_argument on bad input before any computation.
SLOSH_DECL EquivalentModel axisymmetric_model(const TankShape& shape, double fill_height,
                                              double acceleration, double density, int n_modes,
                                              const FeOptions& options = {});

}  // namespace slosh::tanks

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/tanks/impl/axisymmetric.ipp"
#endif
