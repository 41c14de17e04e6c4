// SPDX-License-Identifier: MIT
// Definitions of tanks/axisymmetric.hpp (the finite-element solver: mesh, assembly, static
// condensation, eigenproblem, equivalent model): included by the header in header-only mode, or
// compiled once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION (its sparse and dense solvers
// cost about 14 s of -O3 compilation in every translation unit that included them).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "slosh/core/errors.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/equivalent.hpp"
#include "slosh/tanks/geometry.hpp"

namespace slosh::tanks {

namespace detail {

/// Gauss-Legendre rule with n points on [0, 1] (Newton on P_n).
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    x[static_cast<std::size_t>(i)] = 0.5 * (1.0 - t);
    w[static_cast<std::size_t>(i)] = 1.0 / ((1.0 - t * t) * dp * dp);
  }
}

/// Gauss-Lobatto-Legendre nodes of order p (p + 1 points) on [0, 1].
inline std::vector<double> lobatto_nodes(int p) {
  std::vector<double> s(static_cast<std::size_t>(p + 1));
  s[0] = 0.0;
  s[static_cast<std::size_t>(p)] = 1.0;
  // interior nodes: roots of P_p'(t), Newton from Chebyshev-Gauss-Lobatto guesses
  for (int i = 1; i < p; ++i) {
    double t = -std::cos(std::numbers::pi * i / p);
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= p; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      // P_p' = p (t P_p - P_{p-1}) / (t^2 - 1); P_p'' from the Legendre equation
      const double d1 = p * (t * p1 - p0) / (t * t - 1.0);
      const double d2 = (2.0 * t * d1 - p * (p + 1.0) * p1) / (1.0 - t * t);
      const double dt = d1 / d2;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    s[static_cast<std::size_t>(i)] = 0.5 * (1.0 + t);
  }
  return s;
}

/// 1D Lagrange basis values N_a(s) and derivatives on the nodes `nodes`.
inline void lagrange(const std::vector<double>& nodes, double s, double* n, double* dn) {
  const std::size_t m = nodes.size();
  for (std::size_t a = 0; a < m; ++a) {
    double v = 1.0, d = 0.0;
    for (std::size_t b = 0; b < m; ++b) {
      if (b == a) continue;
      const double den = nodes[a] - nodes[b];
      double term = 1.0 / den;
      for (std::size_t c = 0; c < m; ++c)
        if (c != a && c != b) term *= (s - nodes[c]) / (nodes[a] - nodes[c]);
      d += term;
      v *= (s - nodes[b]) / den;
    }
    n[a] = v;
    dn[a] = d;
  }
}

/// A wetted wall piece: shape piece `piece` over the parameter range [t0, t1].
struct WetPiece {
  WallPiece piece;
  double t0 = 0.0, t1 = 1.0;
  std::int64_t elements = 1;
};

/// The structured mesh of the liquid's meridian domain (nodes (p nx + 1) x (p ny + 1)).
struct Mesh {
  int p = 0, nx = 0, ny = 0;
  std::vector<double> s;     // reference nodes on [0, 1]
  std::vector<double> r, z;  // node coordinates, index i + (p nx + 1) j
  [[nodiscard]] int cols() const { return p * nx + 1; }
  [[nodiscard]] int rows() const { return p * ny + 1; }
};

/// Splits the wetted wall into elements and decides nx, ny (no node coordinates yet). Counts in
/// 64 bits: with any int options they stay below max_wall_factor * surface_elements + the number
/// of pieces < 2^63.
inline std::vector<WetPiece> plan_wall(const TankShape& shape, double h, const FeOptions& o,
                                       std::int64_t& nx, std::int64_t& ny) {
  std::vector<WetPiece> wet;
  for (const auto& pc : shape.pieces()) {
    if (pc.flat()) {
      if (pc.z0 < h) wet.push_back({pc, 0.0, 1.0, 1});
      continue;
    }
    if (pc.z_begin() >= h) break;
    const double t1 = pc.z_end() <= h ? 1.0 : pc.parameter_at_height(h);
    if (t1 > 0.0) wet.push_back({pc, 0.0, t1, 1});
  }
  const double rf = shape.radius_at(h);
  double total = 0.0;
  for (const auto& w : wet) total += w.piece.length(w.t0, w.t1);
  double hs = rf / o.surface_elements;
  const double cap = static_cast<double>(o.max_wall_factor) * o.surface_elements;
  if (total / hs > cap) hs = total / cap;
  std::int64_t nw = 0;
  std::vector<std::int64_t> junction;  // cumulative element count at the end of each piece
  for (auto& w : wet) {
    w.elements = std::max<std::int64_t>(1, std::llround(w.piece.length(w.t0, w.t1) / hs));
    nw += w.elements;
    junction.push_back(nw);
  }
  if (nw < 2) {
    wet.back().elements += 2 - nw;
    nw = 2;
    junction.back() = nw;
  }
  nx = std::llround(static_cast<double>(nw) * rf / (rf + h));
  nx = std::clamp<std::int64_t>(nx, 1, nw - 1);
  // Snap the bottom/side split to a corner of the wall (e.g. the cylinder's bottom edge).
  std::int64_t best = -1;
  for (std::size_t k = 0; k + 1 < wet.size(); ++k) {
    const auto& a = wet[k];
    const auto& b = wet[k + 1];
    const double e = 1e-6;
    const MeridianPoint a1 = a.piece.at(a.t1), a0 = a.piece.at(a.t1 - e * (a.t1 - a.t0));
    const MeridianPoint b0 = b.piece.at(b.t0), b1 = b.piece.at(b.t0 + e * (b.t1 - b.t0));
    const double ta = std::atan2(a1.z - a0.z, a1.r - a0.r);
    const double tb = std::atan2(b1.z - b0.z, b1.r - b0.r);
    const double kink = std::abs(std::remainder(tb - ta, 2.0 * std::numbers::pi));
    const std::int64_t c = junction[k];
    if (kink > 0.3 && c >= 1 && c <= nw - 1 &&
        std::abs(c - nx) <= std::max<std::int64_t>(1, nw / 4) &&
        (best < 0 || std::abs(c - nx) < std::abs(best - nx)))
      best = c;
  }
  if (best > 0) nx = best;
  ny = nw - nx;
  return wet;
}

/// Builds the node coordinates: the wall (bottom edge then side edge), the axis, the free
/// surface, and the interior by discrete transfinite (Coons) interpolation. For a mesh that
/// mesh_size() accepted (its counts fit in int).
inline Mesh build_mesh(const TankShape& shape, double h, const FeOptions& o) {
  Mesh m;
  m.p = o.order;
  std::int64_t nx = 0, ny = 0;
  const std::vector<WetPiece> wet = plan_wall(shape, h, o, nx, ny);
  m.nx = static_cast<int>(nx);
  m.ny = static_cast<int>(ny);
  m.s = lobatto_nodes(m.p);
  const int p = m.p;
  std::vector<MeridianPoint> wall;
  wall.push_back(wet.front().piece.at(wet.front().t0));
  for (const auto& w : wet)
    for (int e = 0; e < w.elements; ++e)
      for (int a = 1; a <= p; ++a) {
        const double t = w.t0 + (w.t1 - w.t0) * (e + m.s[static_cast<std::size_t>(a)]) / w.elements;
        wall.push_back(w.piece.at(t));
      }
  const double rf = shape.radius_at(h);
  wall.back() = {h, rf};
  wall.front() = {0.0, 0.0};
  const int nc = m.cols(), nr = m.rows();
  auto frac = [&](int i, int n) {  // parameter of global node i along an edge of n elements
    const int e = std::min(i / p, n - 1);
    return (e + m.s[static_cast<std::size_t>(i - p * e)]) / n;
  };
  m.r.assign(static_cast<std::size_t>(nc * nr), 0.0);
  m.z.assign(static_cast<std::size_t>(nc * nr), 0.0);
  const MeridianPoint p00 = wall.front(), p10 = wall[static_cast<std::size_t>(nc - 1)];
  const MeridianPoint p01{h, 0.0}, p11{h, rf};
  for (int j = 0; j < nr; ++j) {
    const double v = frac(j, m.ny);
    const MeridianPoint left{h * v, 0.0};
    const MeridianPoint right = wall[static_cast<std::size_t>(nc - 1 + j)];
    for (int i = 0; i < nc; ++i) {
      const double u = frac(i, m.nx);
      const MeridianPoint bottom = wall[static_cast<std::size_t>(i)];
      const MeridianPoint top{h, rf * u};
      const double r =
          (1 - u) * left.r + u * right.r + (1 - v) * bottom.r + v * top.r -
          ((1 - u) * (1 - v) * p00.r + u * (1 - v) * p10.r + (1 - u) * v * p01.r + u * v * p11.r);
      const double z =
          (1 - u) * left.z + u * right.z + (1 - v) * bottom.z + v * top.z -
          ((1 - u) * (1 - v) * p00.z + u * (1 - v) * p10.z + (1 - u) * v * p01.z + u * v * p11.z);
      const auto k = static_cast<std::size_t>(i + nc * j);
      m.r[k] = (i == 0) ? 0.0 : r;
      m.z[k] = (j == nr - 1) ? h : z;
    }
  }
  return m;
}

inline void validate_options(const FeOptions& o) {
  if (o.order < 1 || o.order > 8) throw_invalid("FeOptions.order", o.order, "must be in 1..8");
  if (o.surface_elements < 1)
    throw_invalid("FeOptions.surface_elements", o.surface_elements, "must be >= 1");
  if (o.max_wall_factor < 2)
    throw_invalid("FeOptions.max_wall_factor", o.max_wall_factor, "must be >= 2");
}

}  // namespace detail

SLOSH_DECL MeshSize mesh_size(const TankShape& shape, double fill_height,
                              const FeOptions& options) {
  detail::validate_options(options);
  shape.validate_fill_height(fill_height);
  std::int64_t nx = 0, ny = 0;
  detail::plan_wall(shape, fill_height, options, nx, ny);
  // The estimate in floating point (the products of the counts may exceed 64 bits): doubles of
  // K_IF and X (ni x nf), of the free-surface matrices (K_FF, S, its transpose sum, M,
  // K_IF^T X, the eigenvectors and the solver's copies: 8 nf x nf), the assembly triplets (16
  // bytes, (p + 1)^4 per element) and the node coordinates.
  const double p = options.order, fx = static_cast<double>(nx), fy = static_cast<double>(ny);
  const double nf = p * fx, ni = p * fx * p * fy;
  const double bytes = 8.0 * (2.0 * ni * nf + 8.0 * nf * nf) +
                       16.0 * fx * fy * std::pow(p + 1.0, 4) +
                       16.0 * (p * fx + 1.0) * (p * fy + 1.0);
  const double gib = bytes / (1024.0 * 1024.0 * 1024.0);
  if (!(gib <= kFeMaxMemoryGiB)) {
    char what[512];
    std::snprintf(what, sizeof what,
                  "gives a mesh of %.4g x %.4g elements of order %d (%.4g unknowns, %.4g on the "
                  "free surface) that needs about %.3g GiB, more than the bound of %g GiB "
                  "(tanks::kFeMaxMemoryGiB; dense K_IF and X: 2 x %.4g x %.4g doubles); lower "
                  "FeOptions.surface_elements or FeOptions.order",
                  fx, fy, options.order, ni + nf, nf, gib, kFeMaxMemoryGiB, ni, nf);
    throw_invalid("FeOptions.surface_elements", options.surface_elements, what);
  }
  MeshSize s;
  s.elements_r = nx;
  s.elements_z = ny;
  s.order = options.order;
  s.surface_dofs = options.order * nx;
  s.total_dofs = (options.order * nx) * (options.order * ny + 1);
  s.memory_bytes = static_cast<std::int64_t>(bytes);
  return s;
}

SLOSH_DECL EquivalentModel axisymmetric_model(const TankShape& shape, double fill_height,
                                              double acceleration, double density, int n_modes,
                                              const FeOptions& options) {
  detail::validate_liquid(acceleration, density, n_modes);
  const MeshSize size = mesh_size(shape, fill_height, options);
  if (4 * std::int64_t{n_modes} > size.surface_dofs)
    throw_invalid("n_modes", n_modes,
                  std::string("must be <= ")
                      .append(std::to_string(size.surface_dofs / 4))
                      .append(", a quarter of the mesh's free-surface degrees of freedom (raise "
                              "FeOptions.surface_elements or FeOptions.order)"));

  const double h = fill_height, pi = std::numbers::pi;
  const LiquidGeometry geo = shape.liquid(h);
  const double zc = geo.centroid;
  const detail::Mesh mesh = detail::build_mesh(shape, h, options);
  const int p = mesh.p, nc = mesh.cols(), nr = mesh.rows();
  const int nf = p * mesh.nx;            // free-surface unknowns (i = 1..p nx, j = top)
  const int ni = (nc - 1) * (nr - 1);    // interior + wall unknowns
  auto dof = [&](int i, int j) -> int {  // -1 on the axis
    if (i == 0) return -1;
    if (j == nr - 1) return ni + (i - 1);
    return (i - 1) + (nc - 1) * j;
  };

  std::vector<double> qx, qw;
  detail::gauss_legendre(p + 2, qx, qw);
  const int nq = static_cast<int>(qx.size());
  const int np = p + 1;
  std::vector<double> bn(static_cast<std::size_t>(np * nq)), bd(bn.size());
  for (int q = 0; q < nq; ++q)
    detail::lagrange(mesh.s, qx[static_cast<std::size_t>(q)], &bn[static_cast<std::size_t>(q * np)],
                     &bd[static_cast<std::size_t>(q * np)]);
  auto N = [&](int a, int q) { return bn[static_cast<std::size_t>(q * np + a)]; };
  auto D = [&](int a, int q) { return bd[static_cast<std::size_t>(q * np + a)]; };

  // --- stiffness K over the non-axis nodes -----------------------------------------------------
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(mesh.nx * mesh.ny) * np * np * np * np);
  const int nl = np * np;
  Eigen::MatrixXd ke(nl, nl);
  std::vector<int> gid(static_cast<std::size_t>(nl));
  std::vector<double> xr(static_cast<std::size_t>(nl)), xz(static_cast<std::size_t>(nl));
  Eigen::VectorXd nv(nl), gr(nl), gz(nl), ns(nl), nt(nl);
  for (int ey = 0; ey < mesh.ny; ++ey) {
    for (int ex = 0; ex < mesh.nx; ++ex) {
      for (int c = 0; c < np; ++c)
        for (int a = 0; a < np; ++a) {
          const int i = p * ex + a, j = p * ey + c;
          const auto k = static_cast<std::size_t>(a + np * c);
          gid[k] = dof(i, j);
          xr[k] = mesh.r[static_cast<std::size_t>(i + nc * j)];
          xz[k] = mesh.z[static_cast<std::size_t>(i + nc * j)];
        }
      ke.setZero();
      for (int qy = 0; qy < nq; ++qy)
        for (int qx_ = 0; qx_ < nq; ++qx_) {
          double r = 0, z = 0, rs = 0, rt = 0, zs = 0, zt = 0;
          for (int c = 0; c < np; ++c)
            for (int a = 0; a < np; ++a) {
              const int k = a + np * c;
              nv[k] = N(a, qx_) * N(c, qy);
              ns[k] = D(a, qx_) * N(c, qy);
              nt[k] = N(a, qx_) * D(c, qy);
              const auto ku = static_cast<std::size_t>(k);
              r += nv[k] * xr[ku];
              z += nv[k] * xz[ku];
              rs += ns[k] * xr[ku];
              rt += nt[k] * xr[ku];
              zs += ns[k] * xz[ku];
              zt += nt[k] * xz[ku];
            }
          (void)z;
          const double det = rs * zt - rt * zs;
          if (!(det > 0.0) || !(r > 0.0))
            throw NumericalError(
                "tanks::axisymmetric_model: the mapped mesh folds (non-positive Jacobian); the "
                "wall profile is too irregular for the transfinite map at this fill");
          gr = (zt * ns - zs * nt) / det;
          gz = (-rt * ns + rs * nt) / det;
          const double wq =
              pi * qw[static_cast<std::size_t>(qx_)] * qw[static_cast<std::size_t>(qy)] * r * det;
          ke.noalias() +=
              wq * (gr * gr.transpose() + gz * gz.transpose() + (nv * nv.transpose()) / (r * r));
        }
      for (int a = 0; a < nl; ++a) {
        if (gid[static_cast<std::size_t>(a)] < 0) continue;
        for (int b = 0; b < nl; ++b)
          if (gid[static_cast<std::size_t>(b)] >= 0)
            trip.emplace_back(gid[static_cast<std::size_t>(a)], gid[static_cast<std::size_t>(b)],
                              ke(a, b));
      }
    }
  }
  Eigen::SparseMatrix<double> K(ni + nf, ni + nf);
  K.setFromTriplets(trip.begin(), trip.end());

  // --- free-surface mass M (1D, weight r) and the nodal r on F ---------------------------------
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nf, nf);
  Eigen::VectorXd rF(nf);
  for (int i = 1; i < nc; ++i) rF[i - 1] = mesh.r[static_cast<std::size_t>(i + nc * (nr - 1))];
  // --- wall loads w = pi int N n_r r ds, gw = pi int N ((z - zc) n_r - r n_z) r ds -----------
  Eigen::VectorXd w = Eigen::VectorXd::Zero(ni + nf), gw = Eigen::VectorXd::Zero(ni + nf);
  auto edge = [&](auto node_of, int elements, bool surface) {
    for (int e = 0; e < elements; ++e) {
      for (int q = 0; q < nq; ++q) {
        double r = 0, z = 0, rs = 0, zs = 0;
        for (int a = 0; a < np; ++a) {
          const auto k = static_cast<std::size_t>(node_of(p * e + a));
          r += N(a, q) * mesh.r[k];
          z += N(a, q) * mesh.z[k];
          rs += D(a, q) * mesh.r[k];
          zs += D(a, q) * mesh.z[k];
        }
        const double wq = pi * qw[static_cast<std::size_t>(q)] * r;
        for (int a = 0; a < np; ++a) {
          const int ia = node_of(p * e + a);
          const int ga = dof(ia % nc, ia / nc);
          if (ga < 0) continue;
          if (surface) {
            for (int b = 0; b < np; ++b) {
              const int ib = node_of(p * e + b);
              const int gb = dof(ib % nc, ib / nc);
              if (gb >= 0) M(ga - ni, gb - ni) += wq * N(a, q) * N(b, q) * rs;
            }
          } else {
            w[ga] += wq * N(a, q) * zs;
            gw[ga] += wq * N(a, q) * ((z - zc) * zs + r * rs);
          }
        }
      }
    }
  };
  edge([&](int i) { return i + nc * (nr - 1); }, mesh.nx, true);
  edge([&](int i) { return i; }, mesh.nx, false);
  edge([&](int j) { return (nc - 1) + nc * j; }, mesh.ny, false);

  // --- static condensation onto the free surface -------------------------------------------------
  const Eigen::SparseMatrix<double> kii = K.topLeftCorner(ni, ni);
  const Eigen::MatrixXd kif = Eigen::MatrixXd(K.topRightCorner(ni, nf));
  const Eigen::MatrixXd kff = Eigen::MatrixXd(K.bottomRightCorner(nf, nf));
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldl(kii);
  if (ldl.info() != Eigen::Success)
    throw NumericalError("tanks::axisymmetric_model: the stiffness factorization failed");
  const Eigen::MatrixXd X = ldl.solve(kif);
  Eigen::MatrixXd S = kff - kif.transpose() * X;
  S = 0.5 * (S + S.transpose()).eval();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(S, M);
  if (ges.info() != Eigen::Success)
    throw NumericalError("tanks::axisymmetric_model: the condensed eigenproblem failed");
  const Eigen::VectorXd& lam = ges.eigenvalues();
  const Eigen::MatrixXd& U = ges.eigenvectors();  // U^T M U = 1

  const Eigen::VectorXd wI = w.head(ni), gI = gw.head(ni);
  const Eigen::VectorXd gtil = gw.tail(nf) - X.transpose() * gI;  // G_n = U^T gtil
  const Eigen::VectorXd mr = M * rF;
  const Eigen::VectorXd Y = U.transpose() * mr;  // Y_n = int_F y phi_n dS
  const Eigen::VectorXd G = U.transpose() * gtil;

  EquivalentModel e;
  e.method = "finite elements";
  e.fill_height = h;
  e.free_surface_radius = geo.free_surface_radius;
  e.acceleration = acceleration;
  e.density = density;
  e.liquid_mass = density * geo.volume;
  e.liquid_centroid = zc;
  e.frozen_inertia = density * geo.pitch_moment_about_centroid;
  for (int n = 0; n < nf; ++n) {
    SloshModeProperties md;
    md.lambda = lam[n];
    md.omega = std::sqrt(acceleration * md.lambda);
    md.mass = density * md.lambda * Y[n] * Y[n];
    md.pendulum_length = 1.0 / md.lambda;
    md.hinge_position = zc + G[n] / (md.lambda * Y[n]);
    md.position = md.hinge_position - md.pendulum_length;
    e.all_modes_mass += md.mass;
    // m_n z_n = rho (lambda Y^2 zc + G Y - Y^2): finite even where Y_n ~ 0 (spurious modes)
    e.all_modes_moment += density * (md.lambda * Y[n] * Y[n] * zc + G[n] * Y[n] - Y[n] * Y[n]);
    e.all_modes_length_moment += density * Y[n] * Y[n];
    if (n < n_modes) e.modes.push_back(md);
  }
  // Damping data of the retained modes (docs/tanks.md, "Damping"): the wave height at the wall
  // per unit modal displacement, lambda_n Y_n phi_n(R(h)), and the boundary-layer factor, the
  // wall integral of the squared tangential gradient of the mode's full nodal potential
  // (interior -X u) over twice its energy lambda_n (U^T M U = 1).
  {
    Eigen::VectorXd phi(ni + nf);
    for (int n = 0; n < n_modes; ++n) {
      phi.head(ni) = -X * U.col(n);
      phi.tail(nf) = U.col(n);
      double wall = 0.0;
      auto wall_edge = [&](auto node_of, int elements) {
        for (int el = 0; el < elements; ++el)
          for (int q = 0; q < nq; ++q) {
            double r = 0, rs = 0, zs = 0, f = 0, fs = 0;
            for (int a = 0; a < np; ++a) {
              const int ia = node_of(p * el + a);
              const auto k = static_cast<std::size_t>(ia);
              const int ga = dof(ia % nc, ia / nc);
              const double v = ga < 0 ? 0.0 : phi[ga];
              r += N(a, q) * mesh.r[k];
              rs += D(a, q) * mesh.r[k];
              zs += D(a, q) * mesh.z[k];
              f += N(a, q) * v;
              fs += D(a, q) * v;
            }
            const double js = std::hypot(rs, zs);  // ds / dt
            // pi int ((dPhi/ds)^2 + Phi^2 / r^2) r ds
            wall +=
                pi * qw[static_cast<std::size_t>(q)] * r * (fs * fs / js + f * f / (r * r) * js);
          }
      };
      wall_edge([&](int i) { return i; }, mesh.nx);
      wall_edge([&](int j) { return (nc - 1) + nc * j; }, mesh.ny);
      auto& md = e.modes[static_cast<std::size_t>(n)];
      md.boundary_layer_factor = wall / (2.0 * lam[n]);
      md.wave_height_ratio = std::abs(lam[n] * Y[n] * U(nf - 1, n));
    }
  }
  // Impulsive part: phi = 0 on F, d phi/dn = n_y (mass) or g (rotation) on the wall.
  const Eigen::VectorXd wd = ldl.solve(wI), chi = ldl.solve(gI);
  e.impulsive.mass = density * wI.dot(wd);
  const double d_imp = density * gI.dot(wd) / e.impulsive.mass;
  e.impulsive.position = zc + d_imp;
  const double j_imp = density * gI.dot(chi);
  e.impulsive.inertia = j_imp - e.impulsive.mass * d_imp * d_imp;
  // Rigid-lid rotation potential (Neumann: g on the wall, -y on F), condensed:
  // J = J_imp + rho gtil^T S^{-1} (gtil - M r_F).
  const Eigen::VectorXd psiF = S.ldlt().solve(gtil - mr);
  e.rotation_inertia = j_imp + density * gtil.dot(psiF);
  detail::complete_fixed_part(e);
  detail::check_model_finite(e, "tanks::axisymmetric_model");
  return e;
}

}  // namespace slosh::tanks
