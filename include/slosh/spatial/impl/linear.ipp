// SPDX-License-Identifier: MIT
// Definitions of spatial/linear.hpp: included by the header in header-only mode, or compiled
// once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "slosh/analysis/impl/loop_analysis.ipp"
#include "slosh/core/dual.hpp"
#include "slosh/spatial/linear.hpp"

namespace slosh::spatial {

namespace detail {
inline const char* const kChannelNames[kChannels] = {"delta_p", "delta_y", "M_x", "M_y", "M_z"};
inline const char* const kChannelUnits[kChannels] = {"rad", "rad", "N m", "N m", "N m"};

inline std::vector<Signal> channel_signals(const char* suffix) {
  std::vector<Signal> s;
  for (int i = 0; i < kChannels; ++i)
    s.push_back({std::string(kChannelNames[i]) + suffix, kChannelUnits[i]});
  return s;
}

inline std::string attitude_error_unit(const std::string& name) {
  const bool rate = name.ends_with("_dot");
  const std::string base = rate ? name.substr(0, name.size() - 4) : name;
  std::string u;
  if (base == "v_x" || base == "v_y" || base == "v_z") return "m/s";
  if (base == "w_x" || base == "w_y" || base == "w_z") return "rad/s";
  if (base.starts_with("theta_") || base.starts_with("psi_") || base.starts_with("phi_")) u = "rad";
  if (base.starts_with("s_")) u = "m";
  if (base == "delta_p_gimbal" || base == "delta_y_gimbal") u = "rad";
  if (base == "z_y" || base == "z_z" || base == "z_x") u = "rad s";
  if (u.empty()) return "";
  return rate ? u + "/s" : u;
}

/// The exponential of a small body rotation theta as a quaternion, exp(theta / 2).
inline Eigen::Vector4d rotation_quaternion(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a == 0.0) return Eigen::Vector4d(1, 0, 0, 0);
  const double s = std::sin(0.5 * a) / a;
  return Eigen::Vector4d(std::cos(0.5 * a), s * theta(0), s * theta(1), s * theta(2));
}

inline void check_loop_at_actuators(const StateSpace& br, const char* who) {
  br.validate();
  if (br.inputs.size() != kChannels || br.outputs.size() != kChannels ||
      br.inputs[0].name != "delta_p_in") {
    throw std::invalid_argument(
        std::string(who) + ": the model has " + std::to_string(br.inputs.size()) + " inputs and " +
        std::to_string(br.outputs.size()) +
        " outputs; it must be a spatial::loop_at_actuator_state_space() (inputs delta_p_in .. "
        "M_z_in, outputs delta_p .. M_z)");
  }
}

inline Eigen::Index channel_index(Channel c, const char* who) {
  const int i = static_cast<int>(c);
  if (i < 0 || i >= kChannels)
    throw_invalid(std::string(who) + ".channel", i, "must be a spatial::Channel (0 .. 4)");
  return i;
}

/// sigma_max(D M D^-1) minimized over positive diagonal D (log-convex: a descent on log d with
/// backtracking, from D = I); returns the bound and leaves the final singular vectors in u, v.
inline double mu_upper(const Eigen::MatrixXcd& M, Eigen::VectorXcd& u, Eigen::VectorXcd& v) {
  const Eigen::Index m = M.rows();
  Eigen::VectorXd ld = Eigen::VectorXd::Zero(m);
  auto scaled = [&](const Eigen::VectorXd& l) {
    Eigen::MatrixXcd N(m, m);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j) N(i, j) = M(i, j) * std::exp(l(i) - l(j));
    return N;
  };
  auto sigma = [&](const Eigen::VectorXd& l, Eigen::VectorXcd* uu, Eigen::VectorXcd* vv) {
    // The instantiation controllability.ipp uses (one per program: compile time).
    Eigen::JacobiSVD<Eigen::MatrixXcd, Eigen::NoQRPreconditioner> svd(
        scaled(l), Eigen::ComputeFullU | Eigen::ComputeFullV);
    if (uu) *uu = svd.matrixU().col(0);
    if (vv) *vv = svd.matrixV().col(0);
    return svd.singularValues()(0);
  };
  double s = sigma(ld, &u, &v);
  if (m == 1 || s == 0.0) return s;
  double step = 1.0;
  for (int it = 0; it < 200 && step > 1e-12; ++it) {
    Eigen::VectorXd g(m);
    for (Eigen::Index i = 0; i < m; ++i) g(i) = std::norm(u(i)) - std::norm(v(i));
    if (g.norm() < 1e-13) break;
    bool improved = false;
    for (; step > 1e-12; step *= 0.5) {
      const Eigen::VectorXd trial = ld - step * g;
      Eigen::VectorXcd ut, vt;
      const double st = sigma(trial, &ut, &vt);
      if (st < s * (1.0 - 1e-14)) {
        // A decrease below 1e-10 relative ends the descent: the bound is then tight to that
        // (it stays an upper bound of mu whatever D is).
        improved = st < s * (1.0 - 1e-10);
        ld = trial;
        s = st;
        u = ut;
        v = vt;
        step *= 2.0;
        break;
      }
    }
    if (!improved) break;
  }
  return s;
}

/// The spectral radius of a complex matrix and (optionally) an eigenvalue of that modulus. The
/// real matrix [Re A, -Im A; Im A, Re A] has the eigenvalues of A and their conjugates, so the
/// real EigenSolver the library already compiles gives the radius; of a conjugate pair (mu,
/// conj(mu)) the eigenvalue of A is the one at which A - mu I is (numerically) singular.
inline double spectral_radius(const Eigen::MatrixXcd& A, std::complex<double>* lambda = nullptr) {
  const Eigen::Index m = A.rows();
  Eigen::MatrixXd E(2 * m, 2 * m);
  E << A.real(), -A.imag(), A.imag(), A.real();
  const Eigen::EigenSolver<Eigen::MatrixXd> es(E, false);
  double r = 0.0;
  std::complex<double> best = 0.0;
  for (Eigen::Index i = 0; i < 2 * m; ++i)
    if (std::abs(es.eigenvalues()(i)) > r)
      r = std::abs(es.eigenvalues()(i)), best = es.eigenvalues()(i);
  if (lambda) {
    const auto smallest_sv = [&](std::complex<double> mu) {
      Eigen::MatrixXcd S = A;
      S.diagonal().array() -= mu;
      const Eigen::JacobiSVD<Eigen::MatrixXcd, Eigen::NoQRPreconditioner> svd(S);
      return svd.singularValues()(m - 1);
    };
    *lambda = smallest_sv(best) <= smallest_sv(std::conj(best)) ? best : std::conj(best);
  }
  return r;
}

/// max over diagonal unitary U of rho(M U) (a lower bound of mu), by coordinate ascent on the
/// phases from the singular vectors' phases; the maximizing phases in `phase`.
inline double mu_lower(const Eigen::MatrixXcd& M, const Eigen::VectorXcd& u,
                       const Eigen::VectorXcd& v, Eigen::VectorXd& phase) {
  const Eigen::Index m = M.rows();
  phase.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) phase(i) = std::arg(v(i)) - std::arg(u(i));
  auto rho = [&](const Eigen::VectorXd& ph) {
    Eigen::MatrixXcd MU = M;
    for (Eigen::Index j = 0; j < m; ++j) MU.col(j) *= std::polar(1.0, ph(j));
    return spectral_radius(MU);
  };
  double best = rho(phase);
  constexpr double pi = std::numbers::pi;
  for (int sweep = 0; sweep < 4; ++sweep) {
    const double before = best;
    for (Eigen::Index i = 0; i < m; ++i) {
      Eigen::VectorXd ph = phase;
      double bi = phase(i);
      for (int k = 0; k < 24; ++k) {  // coarse scan
        ph(i) = phase(i) + 2.0 * pi * k / 24.0;
        const double r = rho(ph);
        if (r > best) best = r, bi = ph(i);
      }
      double lo = bi - pi / 12.0, hi = bi + pi / 12.0;  // golden section around the best
      const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
      for (int k = 0; k < 40; ++k) {
        const double a = hi - gr * (hi - lo), b = lo + gr * (hi - lo);
        ph(i) = a;
        const double ra = rho(ph);
        ph(i) = b;
        const double rb = rho(ph);
        if (ra > rb) {
          hi = b;
        } else {
          lo = a;
        }
      }
      ph(i) = 0.5 * (lo + hi);
      const double r = rho(ph);
      if (r > best) best = r, bi = ph(i);
      phase(i) = bi;
    }
    if (best <= before * (1.0 + 1e-12)) break;
  }
  return best;
}
}  // namespace detail

SLOSH_DECL std::string channel_name(Channel c) {
  return detail::kChannelNames[detail::channel_index(c, "channel_name")];
}

SLOSH_DECL std::vector<std::string> attitude_error_names(const Vehicle& vehicle) {
  std::vector<std::string> names = {"v_x", "v_y",     "v_z",     "w_x",    "w_y",
                                    "w_z", "theta_x", "theta_y", "theta_z"};
  const std::vector<std::string> all = vehicle.state_names();
  names.insert(names.end(), all.begin() + Spatial::kRigidStates, all.end());
  return names;
}

SLOSH_DECL Eigen::VectorXd state_of_attitude_error(const Eigen::VectorXd& x0,
                                                   const Eigen::VectorXd& z) {
  if (x0.size() < Spatial::kRigidStates || z.size() != x0.size() - 1)
    throw_invalid("state_of_attitude_error: z.size()", static_cast<double>(z.size()),
                  "must be x0.size() - 1 = " + std::to_string(x0.size() - 1));
  Eigen::VectorXd x(x0.size());
  x.head<6>() = z.head<6>();
  const Eigen::Vector4d q0 = x0.segment<4>(Spatial::kQ) / x0.segment<4>(Spatial::kQ).norm();
  x.segment<4>(Spatial::kQ) =
      quaternion_product(q0, detail::rotation_quaternion(Eigen::Vector3d(z.segment<3>(6))));
  x.tail(x0.size() - Spatial::kRigidStates) = z.tail(z.size() - 9);
  return x;
}

SLOSH_DECL Eigen::VectorXd attitude_error_of_state(const Eigen::VectorXd& x0) {
  if (x0.size() < Spatial::kRigidStates)
    throw_invalid("attitude_error_of_state: x0.size()", static_cast<double>(x0.size()),
                  "must be >= 10 (a spatial state)");
  Eigen::VectorXd z(x0.size() - 1);
  z.head<6>() = x0.head<6>();
  z.segment<3>(6).setZero();
  z.tail(x0.size() - Spatial::kRigidStates) = x0.tail(x0.size() - Spatial::kRigidStates);
  return z;
}

SLOSH_DECL StateSpace open_loop_state_space(const Vehicle& vehicle, const Eigen::VectorXd& x0,
                                            const Inputs<double>& u0) {
  vehicle.check_state(x0, "x0");
  require_finite("u0.delta_p", u0.delta_p);
  require_finite("u0.delta_y", u0.delta_y);
  for (int i = 0; i < 3; ++i) require_finite("u0.M[" + std::to_string(i) + "]", u0.M(i));
  const Eigen::Index n = x0.size(), ns = n - Spatial::kRigidStates;  // slosh states
  const Eigen::Index nz = n - 1;
  // Free variables: v, w (6), the slosh states (ns), the inputs (5); Jacobian 8 columns a pass.
  const Eigen::Index nf = 6 + ns + kChannels;
  auto x_index = [&](Eigen::Index f) { return f < 6 ? f : Spatial::kRigidStates + (f - 6); };
  using D8 = Dual<8>;
  Eigen::MatrixXd J(6 + ns, nf);  // rows: the rates of v, w and the slosh states
  Eigen::Matrix<D8, Eigen::Dynamic, 1> xd(n), fd(n);
  for (Eigen::Index first = 0; first < nf; first += 8) {
    for (Eigen::Index i = 0; i < n; ++i) xd(i) = D8(x0(i));
    Inputs<D8> ud;
    ud.delta_p = D8(u0.delta_p);
    ud.delta_y = D8(u0.delta_y);
    for (int i = 0; i < 3; ++i) ud.M(i) = D8(u0.M(i));
    const Eigen::Index last = std::min(nf, first + 8);
    for (Eigen::Index f = first; f < last; ++f) {
      const int dir = static_cast<int>(f - first);
      if (f < 6 + ns) {
        xd(x_index(f)) = D8::variable(x0(x_index(f)), dir);
      } else {
        const int c = static_cast<int>(f - 6 - ns);
        D8* slot = c == 0 ? &ud.delta_p : c == 1 ? &ud.delta_y : &ud.M(c - 2);
        *slot = D8::variable(slot->value(), dir);
      }
    }
    vehicle.derivative(xd, ud, fd);
    for (Eigen::Index r = 0; r < 6 + ns; ++r) {
      const D8& y = fd(x_index(r));
      for (Eigen::Index f = first; f < last; ++f) J(r, f) = y.derivatives()(f - first);
    }
  }
  // z = [v, w, theta, slosh]: z index of free variable f (f < 6 + ns).
  auto z_index = [&](Eigen::Index f) { return f < 6 ? f : f + 3; };
  StateSpace ss;
  ss.kind = "open loop (spatial, attitude-error coordinates)";
  ss.A = Eigen::MatrixXd::Zero(nz, nz);
  ss.B = Eigen::MatrixXd::Zero(nz, kChannels);
  for (Eigen::Index r = 0; r < 6 + ns; ++r) {
    for (Eigen::Index f = 0; f < 6 + ns; ++f) ss.A(z_index(r), z_index(f)) = J(r, f);
    ss.B.row(z_index(r)) = J.row(r).tail(kChannels);
  }
  // d theta / dt = dw - w0 x theta.
  const Eigen::Vector3d w0 = x0.segment<3>(Spatial::kW);
  ss.A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity();
  ss.A.block<3, 3>(6, 6) = -detail::cross_matrix(w0);
  ss.C = Eigen::MatrixXd::Identity(nz, nz);
  ss.D = Eigen::MatrixXd::Zero(nz, kChannels);
  for (const std::string& s : attitude_error_names(vehicle))
    ss.states.push_back({s, detail::attitude_error_unit(s)});
  ss.inputs = detail::channel_signals("");
  ss.outputs = ss.states;
  ss.x0 = x0;
  const Eigen::Matrix<double, kChannels, 1> uv = input_vector(u0);
  for (int i = 0; i < kChannels; ++i) ss.u0_named.emplace_back(detail::kChannelNames[i], uv(i));
  return ss;
}

namespace detail {
SLOSH_DECL StateSpace loop_at_actuators(const Vehicle& vehicle, const Eigen::VectorXd& x0,
                                        const Inputs<double>& u0, const Eigen::MatrixXd& K,
                                        double t0) {
  return with_policy_gain(spatial::open_loop_state_space(vehicle, x0, u0), K, t0);
}

SLOSH_DECL StateSpace plant_open_loop(const std::vector<std::string>& state_names,
                                      const std::vector<bool>& keep, const Eigen::VectorXd& x0,
                                      const Inputs<double>& u0, Eigen::MatrixXd J, double t0) {
  const Eigen::Index nz = x0.size() - 1;
  if (static_cast<Eigen::Index>(state_names.size()) != x0.size() ||
      static_cast<Eigen::Index>(keep.size()) != nz || J.rows() != nz || J.cols() != nz + kChannels)
    throw std::invalid_argument(
        "spatial::detail::plant_open_loop: sizes must agree with x0.size() = " +
        std::to_string(x0.size()) + ": state_names " + std::to_string(state_names.size()) +
        " (must be x0.size()), keep " + std::to_string(keep.size()) + " (x0.size() - 1), J " +
        std::to_string(J.rows()) + " x " + std::to_string(J.cols()) +
        " (x0.size() - 1 by x0.size() + 4)");
  // d theta / dt = dw - w0 x theta.
  const Eigen::Vector3d w0 = x0.segment<3>(Spatial::kW);
  J.block(6, 0, 3, J.cols()).setZero();
  J.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(6, 6) = -cross_matrix(w0);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < nz; ++i)
    if (keep[static_cast<std::size_t>(i)]) kept.push_back(i);
  const Eigen::Index nk = static_cast<Eigen::Index>(kept.size());
  StateSpace ss;
  ss.kind = "open loop (spatial plant, attitude-error coordinates)";
  ss.A.resize(nk, nk);
  ss.B.resize(nk, kChannels);
  for (Eigen::Index r = 0; r < nk; ++r) {
    for (Eigen::Index c = 0; c < nk; ++c) ss.A(r, c) = J(kept[r], kept[c]);
    ss.B.row(r) = J.row(kept[r]).tail(kChannels);
  }
  ss.C = Eigen::MatrixXd::Identity(nk, nk);
  ss.D = Eigen::MatrixXd::Zero(nk, kChannels);
  std::vector<std::string> z_names = {"v_x", "v_y",     "v_z",     "w_x",    "w_y",
                                      "w_z", "theta_x", "theta_y", "theta_z"};
  z_names.insert(z_names.end(), state_names.begin() + Spatial::kRigidStates, state_names.end());
  for (Eigen::Index i : kept) {
    const std::string& s = z_names[static_cast<std::size_t>(i)];
    ss.states.push_back({s, attitude_error_unit(s)});
  }
  ss.inputs = channel_signals("");
  ss.outputs = ss.states;
  ss.x0 = x0;
  ss.t0 = t0;
  const Eigen::Matrix<double, kChannels, 1> uv = input_vector(u0);
  for (int i = 0; i < kChannels; ++i) ss.u0_named.emplace_back(kChannelNames[i], uv(i));
  if (!ss.A.allFinite() || !ss.B.allFinite())
    throw NumericalError(
        "spatial::open_loop_state_space: the plant's Jacobian is not finite at t0 = " +
        slosh::detail::format_value(t0) + " s");
  return ss;
}

SLOSH_DECL StateSpace with_policy_gain(StateSpace ss, const Eigen::MatrixXd& K, double t0) {
  if (K.rows() != kChannels || K.cols() != ss.A.rows())
    throw std::invalid_argument("spatial::loop_at_actuator_state_space: the policy gain is " +
                                std::to_string(K.rows()) + " x " + std::to_string(K.cols()) +
                                ", must be 5 x " + std::to_string(ss.A.rows()));
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    for (Eigen::Index j = 0; j < K.cols(); ++j)
      if (!std::isfinite(K(i, j)))
        throw NumericalError("spatial::loop_at_actuator_state_space: the policy's gain d " +
                             std::string(kChannelNames[i]) + " / d " +
                             ss.states[static_cast<std::size_t>(j)].name +
                             " is not finite at t0 = " + slosh::detail::format_value(t0) + " s");
  ss.kind = "loop broken at the actuator inputs (spatial)";
  ss.C = K;
  ss.D = Eigen::MatrixXd::Zero(kChannels, kChannels);
  ss.inputs = channel_signals("_in");
  ss.outputs = channel_signals("");
  ss.t0 = t0;
  return ss;
}
}  // namespace detail

SLOSH_DECL StateSpace closed_loop_state_space(const StateSpace& br) {
  detail::check_loop_at_actuators(br, "spatial::closed_loop_state_space");
  StateSpace ss = br;
  const Eigen::MatrixXd K = br.C;
  const Eigen::Index n = br.A.rows();
  ss.kind = "closed loop (spatial, attitude-error coordinates)";
  ss.A = br.A + br.B * K;
  ss.C.resize(n + kChannels, n);
  ss.C << Eigen::MatrixXd::Identity(n, n), K;
  ss.D.resize(n + kChannels, kChannels);
  ss.D << Eigen::MatrixXd::Zero(n, kChannels), Eigen::MatrixXd::Identity(kChannels, kChannels);
  ss.inputs = detail::channel_signals("_ext");
  ss.outputs = br.states;
  for (const Signal& s : detail::channel_signals("")) ss.outputs.push_back(s);
  return ss;
}

SLOSH_DECL StateSpace loop_transfer(const StateSpace& br, Channel channel) {
  detail::check_loop_at_actuators(br, "spatial::loop_transfer");
  const Eigen::Index c = detail::channel_index(channel, "spatial::loop_transfer");
  StateSpace L;
  L.kind = "loop transfer at " + std::string(detail::kChannelNames[c]) +
           " (negative feedback), the other channels closed";
  L.A = br.A;
  for (Eigen::Index o = 0; o < kChannels; ++o)
    if (o != c) L.A += br.B.col(o) * br.C.row(o);
  L.B = br.B.col(c);
  L.C = -br.C.row(c);
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.states = br.states;
  L.inputs = {br.inputs[static_cast<std::size_t>(c)]};
  L.outputs = {{std::string("minus_").append(br.outputs[static_cast<std::size_t>(c)].name),
                br.outputs[static_cast<std::size_t>(c)].unit}};
  L.x0 = br.x0;
  L.u0_named = br.u0_named;
  L.t0 = br.t0;
  return L;
}

SLOSH_DECL std::vector<ChannelMargins> channel_margins(const StateSpace& br,
                                                       const MarginOptions& options) {
  detail::check_loop_at_actuators(br, "spatial::channel_margins");
  std::vector<ChannelMargins> out;
  for (int c = 0; c < kChannels; ++c) {
    if (br.C.row(c).cwiseAbs().maxCoeff() == 0.0) continue;  // the policy does not use it
    out.push_back({static_cast<Channel>(c),
                   loop_margins(loop_transfer(br, static_cast<Channel>(c)), options)});
  }
  return out;
}

SLOSH_DECL DiskMarginMimo disk_margin_mimo(const StateSpace& br, std::vector<Channel> channels,
                                           const MarginOptions& options) {
  detail::check_loop_at_actuators(br, "spatial::disk_margin_mimo");
  require_positive("MarginOptions.omega_min", options.omega_min);
  require_finite("MarginOptions.omega_max", options.omega_max);
  if (!(options.omega_max > options.omega_min))
    throw_invalid("MarginOptions.omega_max", options.omega_max, "must be > omega_min");
  if (options.points < 2) throw_invalid("MarginOptions.points", options.points, "must be >= 2");
  if (channels.empty()) {
    for (int c = 0; c < kChannels; ++c)
      if (br.C.row(c).cwiseAbs().maxCoeff() != 0.0) channels.push_back(static_cast<Channel>(c));
  }
  std::vector<bool> broken(kChannels, false);
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Eigen::Index c = detail::channel_index(channels[i], "spatial::disk_margin_mimo");
    if (broken[static_cast<std::size_t>(c)])
      throw_invalid("disk_margin_mimo.channels[" + std::to_string(i) + "]", static_cast<double>(c),
                    "must not repeat a channel");
    broken[static_cast<std::size_t>(c)] = true;
  }
  DiskMarginMimo r;
  r.channels = channels;
  if (channels.empty()) {
    r.undefined_reason = "the policy uses no channel (K = 0)";
    return r;
  }
  const auto m = static_cast<Eigen::Index>(channels.size());
  StateSpace
      G;  // the loop broken at the chosen channels, the others closed: G = K_b (sI - A)^-1 B_b
  G.A = br.A;
  for (Eigen::Index o = 0; o < kChannels; ++o)
    if (!broken[static_cast<std::size_t>(o)]) G.A += br.B.col(o) * br.C.row(o);
  G.B.resize(br.A.rows(), m);
  G.C.resize(m, br.A.rows());
  for (Eigen::Index i = 0; i < m; ++i) {
    G.B.col(i) = br.B.col(static_cast<Eigen::Index>(channels[static_cast<std::size_t>(i)]));
    G.C.row(i) = br.C.row(static_cast<Eigen::Index>(channels[static_cast<std::size_t>(i)]));
  }
  G.D = Eigen::MatrixXd::Zero(m, m);
  G.states = br.states;
  for (Eigen::Index i = 0; i < m; ++i) {
    G.inputs.push_back(br.inputs[static_cast<std::size_t>(channels[static_cast<std::size_t>(i)])]);
    G.outputs.push_back(
        br.outputs[static_cast<std::size_t>(channels[static_cast<std::size_t>(i)])]);
  }
  // The nominal closed loop.
  {
    const Eigen::MatrixXd Acl = G.A + G.B * G.C;
    const Eigen::VectorXcd ev = slosh::detail::isolated_eigenvalues(Acl);
    const double norm = Acl.cwiseAbs().colwise().sum().maxCoeff();
    for (Eigen::Index i = 0; i < ev.size(); ++i)
      if (slosh::detail::unstable_beyond_rounding(ev, i, norm)) {
        r.undefined_reason = "the closed loop is unstable (a pole at " +
                             slosh::detail::format_value(ev(i).real()) + " + " +
                             slosh::detail::format_value(ev(i).imag()) + " j 1/s): no disk margin";
        return r;
      }
  }
  const std::vector<double> grid =
      log_frequency_grid(options.omega_min, options.omega_max, options.points);
  const slosh::detail::HessenbergResponse response(G);
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(m, m);
  // M(j omega) = S - I / 2, S = (I + L)^-1, L = -G.
  auto M_at = [&](double w) -> Eigen::MatrixXcd {
    return (I - response.at(w)).partialPivLu().inverse() - 0.5 * I;
  };
  std::vector<double> upper(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    Eigen::VectorXcd u, v;
    upper[k] = detail::mu_upper(M_at(grid[k]), u, v);
  }
  // The largest local maxima of the upper bound (five at most), each refined between its grid
  // neighbours by golden section on log omega; the lower bound is sought there.
  std::vector<std::size_t> peaks;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const bool left = k == 0 || upper[k] >= upper[k - 1];
    const bool right = k + 1 == grid.size() || upper[k] >= upper[k + 1];
    if (left && right) peaks.push_back(k);
  }
  std::sort(peaks.begin(), peaks.end(),
            [&](std::size_t a, std::size_t b) { return upper[a] > upper[b]; });
  if (peaks.size() > 5) peaks.resize(5);
  double top = 0.0, best = 0.0;
  for (const std::size_t k : peaks) {
    auto mu_at = [&](double w) {
      Eigen::VectorXcd u, v;
      return detail::mu_upper(M_at(w), u, v);
    };
    double a = std::log(grid[k > 0 ? k - 1 : 0]),
           b = std::log(grid[std::min(k + 1, grid.size() - 1)]);
    const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 60 && b - a > 1e-13; ++it) {
      const double c1 = b - gr * (b - a), c2 = a + gr * (b - a);
      if (mu_at(std::exp(c1)) > mu_at(std::exp(c2))) {
        b = c2;
      } else {
        a = c1;
      }
    }
    double w = std::exp(0.5 * (a + b));
    if (!(mu_at(w) > upper[k])) w = grid[k];
    const Eigen::MatrixXcd Mw = M_at(w);
    Eigen::VectorXcd u, v;
    const double up = detail::mu_upper(Mw, u, v);
    if (up > top) {
      top = up;
      r.omega = w;
    }
    Eigen::VectorXd phase;
    const double lo = detail::mu_lower(Mw, u, v, phase);
    if (lo > best) {
      best = lo;
      Eigen::MatrixXcd MU = Mw;
      for (Eigen::Index j = 0; j < m; ++j) MU.col(j) *= std::polar(1.0, phase(j));
      std::complex<double> lambda;
      detail::spectral_radius(MU, &lambda);
      r.worst_delta.assign(static_cast<std::size_t>(m), {});
      for (Eigen::Index j = 0; j < m; ++j)
        r.worst_delta[static_cast<std::size_t>(j)] = std::polar(1.0, phase(j)) / lambda;
      r.alpha_upper = 1.0 / lo;
      r.worst_omega = w;
    }
  }
  r.defined = true;
  r.alpha_lower = top > 0.0 ? 1.0 / top : std::numeric_limits<double>::infinity();
  if (best == 0.0) r.alpha_upper = std::numeric_limits<double>::infinity();
  const double a = r.alpha_lower;
  if (a < 2.0) {
    r.gain_low = (2.0 - a) / (2.0 + a);
    r.gain_high = (2.0 + a) / (2.0 - a);
  } else {
    r.gain_low = 0.0;
    r.gain_high = std::numeric_limits<double>::infinity();
  }
  r.phase_deg = 2.0 * std::atan(a / 2.0) * 180.0 / std::numbers::pi;
  return r;
}

SLOSH_DECL std::vector<SpatialPole> label_poles(const StateSpace& cl) {
  cl.validate();
  const Eigen::Index n = cl.A.rows();
  std::vector<SpatialPole> out;
  if (n == 0) return out;
  // Each state's group ("rigid pitch", ..., "slosh n") and whether it is a slosh element's
  // pitch-plane coordinate.
  std::vector<std::string> group(static_cast<std::size_t>(n));
  std::vector<int> plane(static_cast<std::size_t>(n), 0);  // +1 pitch, -1 yaw, 0 neither
  for (Eigen::Index i = 0; i < n; ++i) {
    std::string name = cl.states[static_cast<std::size_t>(i)].name;
    if (name.ends_with("_dot")) name.resize(name.size() - 4);
    std::string g = "other";
    if (name == "v_z" || name == "w_y" || name == "theta_y") g = "rigid pitch";
    if (name == "v_y" || name == "w_z" || name == "theta_z") g = "rigid yaw";
    if (name == "w_x" || name == "theta_x") g = "rigid roll";
    if (name == "v_x") g = "axial";
    if (name == "delta_p_gimbal" || name == "delta_y_gimbal") g = "actuator";
    if (name == "z_y" || name == "z_z" || name == "z_x") g = "integral";
    for (const char* p : {"psi_", "phi_", "s_z_", "s_y_"}) {
      if (name.starts_with(p)) {
        const std::string num = name.substr(std::string(p).size());
        if (!num.empty() && num.find_first_not_of("0123456789") == std::string::npos) {
          g = "slosh " + num;
          plane[static_cast<std::size_t>(i)] =
              (std::string(p) == "psi_" || std::string(p) == "s_z_") ? 1 : -1;
        }
      }
    }
    group[static_cast<std::size_t>(i)] = g;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(cl.A, true);
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::MatrixXcd W = V.partialPivLu().inverse();
  for (Eigen::Index k = 0; k < n; ++k) {
    SpatialPole p;
    p.value = es.eigenvalues()(k);
    p.frequency = std::abs(p.value);
    p.damping = p.frequency > 0.0 ? -p.value.real() / p.frequency : 0.0;
    std::vector<std::pair<std::string, double>> share;
    double total = 0.0, pitch = 0.0, yaw = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double pf = std::abs(V(i, k) * W(k, i));
      total += pf;
      const std::string& g = group[static_cast<std::size_t>(i)];
      auto it =
          std::find_if(share.begin(), share.end(), [&](const auto& s) { return s.first == g; });
      if (it == share.end()) {
        share.emplace_back(g, pf);
      } else {
        it->second += pf;
      }
    }
    const auto best =
        std::max_element(share.begin(), share.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    p.mode = best->first;
    p.participation = total > 0.0 ? best->second / total : 0.0;
    if (p.mode.starts_with("slosh ")) {
      for (Eigen::Index i = 0; i < n; ++i) {
        if (group[static_cast<std::size_t>(i)] != p.mode) continue;
        const double pf = std::abs(V(i, k) * W(k, i));
        (plane[static_cast<std::size_t>(i)] > 0 ? pitch : yaw) += pf;
      }
      p.mode += pitch >= yaw ? " (pitch)" : " (yaw)";
    }
    out.push_back(std::move(p));
  }
  std::sort(out.begin(), out.end(), [](const SpatialPole& a, const SpatialPole& b) {
    return a.frequency < b.frequency ||
           (a.frequency == b.frequency && a.value.imag() < b.value.imag());
  });
  return out;
}

}  // namespace slosh::spatial
