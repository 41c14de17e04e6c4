// SPDX-License-Identifier: MIT
// Tanks under prescribed lateral and pitching motion (thesis chapter 2), built on Fuel.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/fuel.hpp"
#include "slosh/models/parameters.hpp"

namespace slosh::excitation {

// ---------------------------------------------------------------------------------------------
// Parameters (thesis chapter 2 notation, SI units)
// ---------------------------------------------------------------------------------------------

/// One mass-spring slosh mode of the multi-mass-spring tank (Fig. 2.3, Eqs. (2.1)-(2.3)): a
/// point mass m_n at distance L_n above the pitch axis O that moves laterally by s_n relative
/// to the tank, held by a spring k_n and a damper c_n.
struct MassSpringTankMode {
  double m = 0.0;  ///< modal mass m_n [kg], > 0
  double k = 0.0;  ///< spring stiffness k_n [N/m], > 0
  double c = 0.0;  ///< damping coefficient c_n [N s/m], >= 0
  double L = 0.0;  ///< height L_n of the mode above the pitch axis O [m] (thesis sign), finite
};

/// The damped disc of Eq. (2.8): inertia I_d on the pitch axis, coupled to the tank only by
/// the rotary damper c_d acting on its angle gamma relative to the tank. Absent when I_d = 0.
struct DampedDisc {
  double I_d = 0.0;  ///< disc inertia [kg m^2], >= 0 (0: no disc)
  double c_d = 0.0;  ///< rotary damping [N m s/rad], >= 0; must be 0 when I_d = 0
};

/// Multi-mass-spring tank of thesis section 2.1 (Eqs. (2.1)-(2.8)).
///
/// Geometry (thesis sign convention): the pitch axis O is the point whose lateral displacement
/// is x; the fixed mass m0 sits a distance L0 *below* O (its lateral velocity is
/// x_dot - L0 psi_dot), mode n a distance L_n *above* O (x_dot + L_n psi_dot + s_n_dot).
/// Gravity g acts along the tank axis, downwards (from +L_n towards -L0).
struct MassSpringTankParameters {
  double m0 = 0.0;                        ///< fixed (non-sloshing) mass [kg], >= 0
  double I0 = 0.0;                        ///< its inertia about its own centre [kg m^2], >= 0
  double L0 = 0.0;                        ///< depth of m0 below O [m], finite
  std::vector<MassSpringTankMode> modes;  ///< at least one mode
  DampedDisc disc{};                      ///< optional damped disc (Eq. (2.8))
  double g = 9.81;                        ///< gravity along the tank axis [m/s^2], >= 0
};

/// One pendulum of the multi-pendulum tank (Fig. 2.4, Eq. (2.21)): a massless rod of length
/// a_n hinged on the tank axis at height h/2 - L_n above O, bob m_n at its end (at rest at
/// height h/2 - L_n - a_n), swing angle psi_n relative to the tank.
struct PendulumTankMode {
  double m = 0.0;        ///< bob mass m_n [kg], > 0
  double a = 0.0;        ///< rod length a_n [m], > 0
  double L = 0.0;        ///< depth of the hinge below the tank mid-height h/2 [m], finite
  double epsilon = 0.0;  ///< hinge damping (not in the thesis; Rayleigh term eps psi_n_dot^2/2)
                         ///< [N m s/rad], >= 0
};

/// Multi-pendulum tank of thesis section 2.2 (Eqs. (2.21)-(2.26)), with the potential energy
/// made consistent with the kinetic energy (2.21) (see docs/excitation.md, errata X11):
/// U = m0 g (h/2 - L0) cos psi + sum m_n g [(h/2 - L_n) cos psi - a_n cos(psi_n - psi)].
///
/// Geometry: positions are measured down from the tank mid-height, which lies h/2 above the
/// pitch axis O: the fixed mass m0 is at height h/2 - L0 above O, hinge n at h/2 - L_n.
/// Gravity g acts along the tank axis, downwards.
struct PendulumTankParameters {
  double m0 = 0.0;                          ///< fixed mass [kg], >= 0
  double I0 = 0.0;                          ///< its inertia about its own centre [kg m^2], >= 0
  double L0 = 0.0;                          ///< depth of m0 below the mid-height [m], finite
  double h = 0.0;                           ///< tank (liquid) height h [m], finite, >= 0
  std::vector<PendulumTankMode> pendulums;  ///< at least one pendulum
  double g = 9.81;                          ///< gravity along the tank axis [m/s^2], > 0
};

/// Validates a mass-spring tank; throws std::invalid_argument naming the field, its value and
/// the rule, e.g. "MassSpringTank.modes[2].k = 0: must be > 0" (modes indexed from 0, as in
/// the vector).
inline void validate(const MassSpringTankParameters& p) {
  require_non_negative("MassSpringTank.m0", p.m0);
  require_non_negative("MassSpringTank.I0", p.I0);
  require_finite("MassSpringTank.L0", p.L0);
  if (p.modes.empty()) {
    throw_invalid("MassSpringTank.modes.size()", 0.0, "at least one slosh mode is required");
  }
  for (std::size_t n = 0; n < p.modes.size(); ++n) {
    const std::string f = indexed("MassSpringTank.modes", static_cast<long>(n));
    require_positive(f + ".m", p.modes[n].m);
    require_positive(f + ".k", p.modes[n].k);
    require_non_negative(f + ".c", p.modes[n].c);
    require_finite(f + ".L", p.modes[n].L);
  }
  require_non_negative("MassSpringTank.disc.I_d", p.disc.I_d);
  require_non_negative("MassSpringTank.disc.c_d", p.disc.c_d);
  if (p.disc.I_d == 0.0 && p.disc.c_d != 0.0) {
    throw_invalid("MassSpringTank.disc.c_d", p.disc.c_d, "must be 0 when disc.I_d = 0 (no disc)");
  }
  require_non_negative("MassSpringTank.g", p.g);
}

/// Validates a pendulum tank; throws std::invalid_argument naming the field, its value and
/// the rule, e.g. "PendulumTank.pendulums[1].a = -1: must be > 0" (pendulums indexed from 0,
/// as in the vector).
inline void validate(const PendulumTankParameters& p) {
  require_non_negative("PendulumTank.m0", p.m0);
  require_non_negative("PendulumTank.I0", p.I0);
  require_finite("PendulumTank.L0", p.L0);
  require_non_negative("PendulumTank.h", p.h);
  if (p.pendulums.empty()) {
    throw_invalid("PendulumTank.pendulums.size()", 0.0, "at least one pendulum is required");
  }
  for (std::size_t n = 0; n < p.pendulums.size(); ++n) {
    const std::string f = indexed("PendulumTank.pendulums", static_cast<long>(n));
    require_positive(f + ".m", p.pendulums[n].m);
    require_positive(f + ".a", p.pendulums[n].a);
    require_finite(f + ".L", p.pendulums[n].L);
    require_non_negative(f + ".epsilon", p.pendulums[n].epsilon);
  }
  require_positive("PendulumTank.g", p.g);
}

/// Pendulum tank equivalent to a mass-spring tank (same linear responses, see
/// docs/excitation.md): a_n = m_n g / k_n, epsilon_n = c_n a_n^2, bob at rest where the mode is
/// (h/2 - L_n^p - a_n = L_n^ms), fixed mass at the same place (h/2 - L0^p = -L0^ms).
/// Throws std::invalid_argument if `ms` is invalid, g = 0 (no pendulum analogue), a disc is
/// present (the pendulum tank has none) or h < 0.
inline PendulumTankParameters equivalent_pendulum_tank(const MassSpringTankParameters& ms,
                                                       double h) {
  validate(ms);
  require_positive("MassSpringTank.g (pendulum equivalent)", ms.g);
  require_non_negative("h", h);
  if (ms.disc.I_d != 0.0) {
    throw_invalid("MassSpringTank.disc.I_d", ms.disc.I_d,
                  "must be 0 for a pendulum equivalent (the pendulum tank has no disc)");
  }
  PendulumTankParameters p;
  p.m0 = ms.m0;
  p.I0 = ms.I0;
  p.L0 = 0.5 * h + ms.L0;
  p.h = h;
  p.g = ms.g;
  for (const MassSpringTankMode& m : ms.modes) {
    const double a = m.m * ms.g / m.k;
    p.pendulums.push_back({m.m, a, 0.5 * h - m.L - a, m.c * a * a});
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Base motion and responses
// ---------------------------------------------------------------------------------------------

/// Prescribed motion of the tank at one instant: lateral displacement x of the pitch axis O
/// (inertial, perpendicular to gravity) and pitch angle psi (thesis sign, see
/// PrescribedMotionTank), with their first two time derivatives.
template <class Scalar>
struct BaseState {
  Scalar x{0};         ///< lateral displacement [m]
  Scalar x_dot{0};     ///< [m/s]
  Scalar x_ddot{0};    ///< [m/s^2]
  Scalar psi{0};       ///< pitch angle [rad]
  Scalar psi_dot{0};   ///< [rad/s]
  Scalar psi_ddot{0};  ///< [rad/s^2]
};

/// What PrescribedMotionTank::respond() returns: the coordinate accelerations and the generalized
/// forces.
template <class Scalar>
struct TankResponse {
  /// Accelerations of the tank coordinates q = [eta_1..eta_N, gamma]: s_n_ddot [m/s^2] or
  /// psi_n_ddot [rad/s^2], then gamma_ddot [rad/s^2] when the tank has a disc.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> q_ddot;
  /// F_x [N]: the lateral force the fuel exerts on the tank, along +x. -F_x is the generalized
  /// force of the coordinate x in Eqs. (2.5), (2.24) (the force the tank applies to the fuel).
  Scalar F_x{0};
  /// M_y [N m]: the generalized moment of the coordinate psi in Eqs. (2.7), (2.25): the moment
  /// about O, positive in the sense of psi, that the tank applies to the fuel (and disc); the
  /// fuel exerts -M_y on the tank. Gravity is not included (it is in the potential energy).
  Scalar M_y{0};
};

/// The thesis-chapter-2 tank of element kind Element: its parameter type (in the thesis's
/// notation), how those parameters become a library Fuel in the body-frame mapping of
/// PrescribedMotionTank, and its damped disc. One specialization per element kind a
/// prescribed-motion tank supports (the element's hook into the excitation room);
/// PrescribedMotionTank itself never tests for a kind.
template <class Element>
struct TankTraits;

/// The multi-mass-spring tank of thesis section 2.1: fixed mass at body x = -L0, mode n at
/// (L_n, s_n), and an optional damped disc.
template <>
struct TankTraits<MassSpringElement> {
  using Parameters = MassSpringTankParameters;
  static Fuel<MassSpringElement> make_fuel(const Parameters& p) {
    std::vector<MassSpringMode> modes;
    for (const MassSpringTankMode& m : p.modes) modes.push_back({m.m, m.k, m.c, m.L, 0.0});
    return Fuel<MassSpringElement>(FixedMass{p.m0, p.I0, -p.L0},
                                   std::span<const MassSpringMode>(modes),
                                   /*fixed_required=*/false);
  }
  static const DampedDisc& disc(const Parameters& p) { return p.disc; }
};

/// The multi-pendulum tank of thesis section 2.2: fixed mass at body x = h/2 - L0, pendulum n
/// hinged at b_n = h/2 - L_n; no disc.
template <>
struct TankTraits<PendulumElement> {
  using Parameters = PendulumTankParameters;
  static Fuel<PendulumElement> make_fuel(const Parameters& p) {
    std::vector<PendulumMode> modes;
    for (const PendulumTankMode& m : p.pendulums)
      modes.push_back({m.m, 0.0, m.a, 0.5 * p.h - m.L, m.epsilon});
    return Fuel<PendulumElement>(FixedMass{p.m0, p.I0, 0.5 * p.h - p.L0},
                                 std::span<const PendulumMode>(modes), /*fixed_required=*/false);
  }
  static const DampedDisc& disc(const Parameters&) {
    static const DampedDisc none{};
    return none;
  }
};

namespace detail {
/// Former home of TankTraits.
template <class Element>
using TankTraits = slosh::excitation::TankTraits<Element>;
}  // namespace detail

/// A tank whose motion (lateral x, pitch psi) is prescribed, filled with fuel represented by a
/// fixed mass and N slosh elements of one kind (mass-spring modes or pendulums) and, for the
/// mass-spring tank, an optional damped disc. Thesis chapter 2, Eqs. (2.1)-(2.8), (2.21)-(2.26).
///
/// The slosh physics is the library's Fuel (a FixedMass and the slosh elements, with the exact
/// planar rigid-body kinematics of chapters 3-4) through Fuel::response(); only the disc (2.8)
/// is added here. No dry vehicle body is involved.
///
/// Mapping onto the library's body frame (origin = pitch axis O, x along the tank axis
/// pointing up, i.e. against gravity; z along the thesis' lateral x at psi = 0):
/// - pitch theta = -psi (the thesis' psi tilts the tank axis towards +x);
/// - tank position: inertial (X, Z) = (0, x(t)) with gravity (-g, 0), so the body velocities
///   are v_x = -sin(theta) x_dot, v_z = cos(theta) x_dot, and gravity enters
///   Fuel::response as the body acceleration (g cos theta, g sin theta) added to
///   (v_x_dot, v_z_dot) (equivalence principle);
/// - mass-spring tank: fixed mass at body x = -L0, mode n at (L_n, s_n);
/// - pendulum tank: fixed mass at body x = h/2 - L0, pendulum n hinged at
///   b_n = h/2 - L_n with length a_n, library angle psi_n (bob at (b_n - a_n cos psi_n,
///   a_n sin psi_n): psi_n > 0 swings the bob towards +x lateral, as in (2.21));
/// - F_x = sin(theta) F_bx - cos(theta) F_bz and M_y = -M_b from the body-axis force
///   (F_bx, F_bz) and moment M_b about O that Fuel::response returns; the disc adds
///   I_d (psi_ddot + gamma_ddot) = -c_d gamma_dot to M_y.
///
/// @tparam Element MassSpringElement or PendulumElement.
template <class Element>
class PrescribedMotionTank {
 public:
  /// The slosh element kind (MassSpringElement or PendulumElement).
  using ElementKind = Element;
  /// MassSpringTankParameters or PendulumTankParameters.
  using Parameters = typename TankTraits<Element>::Parameters;

  /// Builds and validates a tank; throws std::invalid_argument naming the offending field.
  explicit PrescribedMotionTank(const Parameters& p) : p_(p), fuel_(make(p)) {}

  /// The parameters in thesis notation.
  const Parameters& parameters() const { return p_; }
  /// The fuel (fixed mass and slosh elements) in the body-frame mapping above.
  const Fuel<Element>& fuel() const { return fuel_; }
  /// Number of slosh elements N.
  Eigen::Index slosh_modes() const { return fuel_.mode_count(); }
  /// True when the tank has a damped disc (mass-spring tank with I_d > 0).
  bool has_disc() const { return disc().I_d > 0.0; }
  /// Number of coordinates q: N, plus 1 for the disc angle gamma.
  Eigen::Index coordinates() const { return slosh_modes() + (has_disc() ? 1 : 0); }
  /// Number of first-order states [q, q_dot]: 2 * coordinates().
  Eigen::Index state_size() const { return 2 * coordinates(); }
  /// Fuel mass m_f = m0 + sum m_n [kg] (the disc has inertia only).
  double fuel_mass() const { return fuel_.mass(); }
  /// Gravity along the tank axis [m/s^2].
  double gravity() const { return p_.g; }

  /// Names of the coordinates: s_1..s_N or psi_1..psi_N, then gamma.
  std::vector<std::string> coordinate_names() const {
    std::vector<std::string> names;
    for (Eigen::Index n = 1; n <= slosh_modes(); ++n) {
      names.push_back(std::string(Element::kName) + "_" + std::to_string(n));
    }
    if (has_disc()) names.emplace_back("gamma");
    return names;
  }

  /// Mass matrix of the coordinates q at rest [kg or kg m^2]: the slosh block of
  /// mass matrix (m_n, or m_n a_n^2 for pendulums; the elements do not couple to each other),
  /// then I_d.
  Eigen::MatrixXd mass_matrix() const {
    const Eigen::Index nm = slosh_modes(), nq = coordinates();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nq, nq);
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(Planar::kRigidStates + 2 * nm);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (Eigen::Index n = 0; n < nm; ++n) M(n, n) = fuel_.element_terms(x0, n, A, rhs).D;
    if (has_disc()) M(nm, nm) = disc().I_d;
    return M;
  }

  /// Coordinate accelerations and generalized forces F_x, M_y for the coordinates q, their
  /// rates q_dot and the prescribed base motion (exact, nonlinear kinematics; linearize for
  /// the chapter-2 equations). Templated on the scalar (double or AutoDiff).
  template <class DQ, class DV, class Scalar = typename DQ::Scalar>
  TankResponse<Scalar> respond(const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& q_dot,
                               const BaseState<Scalar>& base) const {
    using std::cos;
    using std::sin;
    const Eigen::Index nm = slosh_modes(), nq = coordinates();
    eigen_assert(q.size() == nq && q_dot.size() == nq);
    const Scalar theta = -base.psi, theta_dot = -base.psi_dot, theta_ddot = -base.psi_ddot;
    const Scalar st = sin(theta), ct = cos(theta);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> xv(Planar::kRigidStates + 2 * nm);
    xv(Planar::kVx) = -st * base.x_dot;
    xv(Planar::kVz) = ct * base.x_dot;
    xv(Planar::kTheta) = theta;
    xv(Planar::kThetaDot) = theta_dot;
    for (Eigen::Index n = 0; n < nm; ++n) {
      xv(Planar::kRigidStates + n) = q(n);
      xv(Planar::kRigidStates + nm + n) = q_dot(n);
    }
    // Body-axis accelerations (v_x_dot, v_z_dot, theta_ddot) minus gravity's body components.
    Eigen::Matrix<Scalar, 3, 1> r;
    r(0) = -ct * theta_dot * base.x_dot - st * base.x_ddot + p_.g * ct;
    r(1) = -st * theta_dot * base.x_dot + ct * base.x_ddot + p_.g * st;
    r(2) = theta_ddot;
    const auto pm = fuel_.response(xv, r);
    TankResponse<Scalar> out;
    out.q_ddot.resize(nq);
    for (Eigen::Index n = 0; n < nm; ++n) out.q_ddot(n) = pm.eta_ddot(n);
    out.F_x = st * pm.fuel_force(0) - ct * pm.fuel_force(1);
    out.M_y = -pm.fuel_force(2);
    if (has_disc()) {
      // (2.8): I_d (psi_ddot + gamma_ddot) + c_d gamma_dot = 0; the disc adds
      // I_d (psi_ddot + gamma_ddot) to the moment equation (2.7).
      const DampedDisc& d = disc();
      const Scalar gd = q_dot(nm);
      out.q_ddot(nm) = -base.psi_ddot - (d.c_d / d.I_d) * gd;
      out.M_y += -d.c_d * gd;
    }
    return out;
  }

 private:
  const DampedDisc& disc() const { return TankTraits<Element>::disc(p_); }

  static Fuel<Element> make(const Parameters& p) {
    validate(p);
    return TankTraits<Element>::make_fuel(p);
  }

  Parameters p_;
  Fuel<Element> fuel_;
};

/// Multi-mass-spring tank (thesis section 2.1).
using MassSpringTank = PrescribedMotionTank<MassSpringElement>;
/// Multi-pendulum tank (thesis section 2.2).
using PendulumTank = PrescribedMotionTank<PendulumElement>;
/// Former name of PrescribedMotionTank (deprecated; kept one minor version, CHANGELOG
/// "Deprecated"). Not the tank geometry of slosh::tanks.
template <class Element>
using Tank [[deprecated("use slosh::excitation::PrescribedMotionTank")]] =
    PrescribedMotionTank<Element>;

/// A parameter set for chapter 2 derived from thesis Table 3.1 (Vega AVUM, two modes), which
/// gives no numbers for chapter 2: m0 = 205 kg, I0 = 44.1 kg m^2, modes (m, k, c) =
/// (195 kg, 1174 N/m, 48 N s/m) and (6.5 kg, 120 N/m, 2.75 N s/m), g = 9.81 m/s^2, no disc,
/// the pitch axis at the Table 3.1 tank centre. Positions keep the Table 3.1 body-frame
/// places, with gravity pulling towards -x (where the thrust pulls the fuel in chapter 3): the
/// fixed mass at x = +0.135 m (thesis L0 = -0.135 m: it lies above O), the modes at
/// x = -0.145 m and 0.035 m (L_n = x_n). The modal inertias I_n of Table 3.1 have no
/// chapter-2 counterpart and are dropped. `damping_scale` >= 0 multiplies c_1, c_2.
inline MassSpringTankParameters avum_mass_spring_tank(double damping_scale = 1.0) {
  require_non_negative("damping_scale", damping_scale);
  MassSpringTankParameters p;
  p.m0 = 205.0;
  p.I0 = 44.1;
  p.L0 = -0.135;
  p.modes = {{195.0, 1174.0, 48.0 * damping_scale, -0.145},
             {6.5, 120.0, 2.75 * damping_scale, 0.035}};
  p.g = 9.81;
  return p;
}

/// The pendulum tank equivalent to avum_mass_spring_tank() (equivalent_pendulum_tank() with
/// h = 0, i.e. positions measured from the pitch axis at the tank centre): a_1 = 1.6294 m,
/// a_2 = 0.5314 m, epsilon_n = c_n a_n^2, bobs at rest at x = -0.145 m and 0.035 m.
inline PendulumTankParameters avum_pendulum_tank(double damping_scale = 1.0) {
  return equivalent_pendulum_tank(avum_mass_spring_tank(damping_scale), 0.0);
}

}  // namespace slosh::excitation
