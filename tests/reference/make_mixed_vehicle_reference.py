#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# Generates tests/reference/mixed_vehicle_reference.hpp: the planar (pitch-plane) equations of
# motion of a rigid vehicle carrying a mix of slosh elements (mass-spring modes, pendulums and
# sliding-hinge pendulums), derived independently of the library from the inertial-frame
# Lagrangian with SymPy and evaluated in 50-digit mpmath arithmetic.
#
# Usage (Debian 12 system python with the python3-sympy package, not a pyenv python), from the
# repository root:
#   /usr/bin/python3 tests/reference/make_mixed_vehicle_reference.py > tests/reference/mixed_vehicle_reference.hpp
#
# Derivation (see tests/reference/README.md):
# 1. Generalized coordinates Q = [X_O, Z_O, theta, q_1..q_nq], with (X_O, Z_O) the inertial position
#    of the tank centre O. Each body's inertial position is P = [X_O, Z_O] + R(theta) r(q), with
#    R(theta) = [[cos, sin], [-sin, cos]] mapping body to inertial components, and its absolute
#    angular rate is theta_dot (+ psi_dot for a pendulum bob).
# 2. T = sum mu |dP/dt|^2 / 2 + J omega^2 / 2, U = springs, R = Rayleigh dissipation; generalized
#    forces of the follower thrust from its virtual work at the thruster point, plus M on theta.
# 3. Lagrange: d/dt dT/dQdot - dT/dQ + dU/dQ + dR/dQdot = Q_F, i.e. M_Q(Q) Qddot = rhs(Q, Qdot).
# 4. Quasi-velocities v = R(theta)^T [X_O_dot, Z_O_dot]; v_dot = R^T [X_O_ddot, Z_O_ddot]
#    - theta_dot (v_z, -v_x).
# Checks (the script stops if one fails): the energy rate dE/dt = thrust and moment power - 2 R,
# and the body-frame (Boltzmann-Hamel / Euler-Poincare) momentum balances, both evaluated on the
# reference x_dot with a body-frame kinetic energy built from the velocity formula of
# docs/theory.md section 2, not from the Lagrangian above.
#
# The test suite only reads the generated header; it never runs Python.
import datetime
import random
import sys

import mpmath
import numpy as np
import sympy as sp

DPS = 50
mpmath.mp.dps = DPS

# ----------------------------------------------------------------------------------------------
# Cases. Parameter values are doubles; the high-precision evaluation uses their exact binary
# values (mpmath.mpf(float)), so the reference is the exact result for the very inputs the C++
# test reads from the header, rounded once to double.


def mass_spring(m, I, k, c, L):
    return dict(kind="mass_spring", nq=1, m=m, I=I, L=L, k=k, c=c, a=0.0, b=0.0, epsilon=0.0)


def pendulum(m, I, a, b, epsilon):
    return dict(kind="pendulum", nq=1, m=m, I=I, L=0.0, k=0.0, c=0.0, a=a, b=b, epsilon=epsilon)


def sliding_pendulum(m, I, a, b, k, c, epsilon):
    return dict(kind="sliding_pendulum", nq=2, m=m, I=I, L=0.0, k=k, c=c, a=a, b=b,
                epsilon=epsilon)


CASES = [
    dict(name="ms_pendulum", seed=20261223,
         body=dict(m=600.0, I=720.0, F=2400.0, h1=0.6, h2=1.1),
         fixed=dict(m0=350.0, I0=90.0, L0=-0.15),
         elements=[mass_spring(m=45.0, I=2.5, k=405.0, c=6.0, L=0.35),          # 3 rad/s
                   pendulum(m=30.0, I=1.2, a=0.3, b=-0.2, epsilon=0.8)]),
    dict(name="pendulum_sliding_ms", seed=20261224,
         body=dict(m=640.0, I=700.0, F=2450.0, h1=0.8, h2=1.0),
         fixed=dict(m0=300.0, I0=75.0, L0=0.1),
         elements=[pendulum(m=20.0, I=0.6, a=0.25, b=0.3, epsilon=0.5),
                   sliding_pendulum(m=55.0, I=3.0, a=0.45, b=-0.35, k=220.0, c=9.0,  # 2 rad/s
                                    epsilon=1.5),
                   mass_spring(m=12.0, I=0.4, k=432.0, c=2.5, L=-0.4)]),        # 6 rad/s
    dict(name="sliding_only", seed=20261225,
         body=dict(m=580.0, I=690.0, F=2300.0, h1=0.55, h2=0.95),
         fixed=dict(m0=0.0, I0=0.0, L0=0.0),
         elements=[sliding_pendulum(m=60.0, I=4.0, a=0.5, b=0.25, k=86.4, c=7.0,   # 1.2 rad/s
                                    epsilon=2.0),
                   sliding_pendulum(m=8.0, I=0.15, a=0.12, b=-0.45, k=648.0, c=1.1,  # 9 rad/s
                                    epsilon=0.05)]),
]

N_SAMPLES = 5


def coordinate_names(el):
    return ["s"] if el["kind"] == "mass_spring" else (["psi"] if el["kind"] == "pendulum"
                                                      else ["psi", "u"])


def random_sample(rng, nq, elements):
    """State [v_x, v_z, theta, theta_dot, q, q_dot], delta, M."""
    vx = rng.uniform(-50.0, 50.0)
    vz = rng.uniform(-50.0, 50.0)
    th = rng.uniform(-0.6, 0.6)
    thd = rng.uniform(-0.5, 0.5)
    q, qd = [], []
    for el in elements:
        for name in coordinate_names(el):
            if name == "psi":
                q.append(rng.uniform(-0.6, 0.6))
                qd.append(rng.uniform(-0.5, 0.5))
            else:  # s or u: displacements
                q.append(rng.uniform(-0.3, 0.3))
                qd.append(rng.uniform(-0.5, 0.5))
    delta = rng.uniform(-0.1, 0.1)
    M = rng.uniform(-100.0, 100.0)
    assert len(q) == nq
    return [vx, vz, th, thd] + q + qd, delta, M


# ----------------------------------------------------------------------------------------------
# Symbolic model


class Model:
    """Symbolic equations of one vehicle layout (parameters kept symbolic)."""

    def __init__(self, case):
        self.case = case
        els = case["elements"]
        self.nq = sum(e["nq"] for e in els)
        nq = self.nq
        c, s = sp.cos, sp.sin

        # Parameters
        m, I, F, h1, h2 = sp.symbols("m I F h1 h2")
        m0, I0, L0 = sp.symbols("m0 I0 L0")
        delta, Mom = sp.symbols("delta M")
        self.par = {"m": m, "I": I, "F": F, "h1": h1, "h2": h2, "m0": m0, "I0": I0, "L0": L0}
        self.inputs = [delta, Mom]

        # Inertial generalized coordinates, speeds, accelerations
        X, Z, th = sp.symbols("X Z theta")
        Xd, Zd, thd = sp.symbols("Xd Zd thetad")
        q = list(sp.symbols("q1:%d" % (nq + 1)))
        qd = list(sp.symbols("qd1:%d" % (nq + 1)))
        Q = [X, Z, th] + q
        Qd = [Xd, Zd, thd] + qd
        self.Q, self.Qd, self.q, self.qd = Q, Qd, q, qd
        Rm = sp.Matrix([[c(th), s(th)], [-s(th), c(th)]])  # body -> inertial components
        self.Rm = Rm
        O = sp.Matrix([X, Z])

        # Bodies: (mu, J, body position r(q), absolute angular rate omega(Qd))
        bodies = [(m, I, sp.Matrix([-h1, 0]), thd),
                  (m0, I0, sp.Matrix([L0, 0]), thd)]
        U = sp.Integer(0)
        Ray = sp.Integer(0)
        self.epar = []
        j = 0
        for n, el in enumerate(els, start=1):
            sym = {k: sp.Symbol("e%d_%s" % (n, k)) for k in ("m", "I", "L", "k", "c", "a", "b",
                                                              "epsilon")}
            self.epar.append(sym)
            if el["kind"] == "mass_spring":
                sq, sqd = q[j], qd[j]
                bodies.append((sym["m"], sym["I"], sp.Matrix([sym["L"], sq]), thd))
                U += sym["k"] * sq**2 / 2
                Ray += sym["c"] * sqd**2 / 2
            elif el["kind"] == "pendulum":
                psi, psid = q[j], qd[j]
                r = sp.Matrix([sym["b"] - sym["a"] * c(psi), sym["a"] * s(psi)])
                bodies.append((sym["m"], sym["I"], r, thd + psid))
                Ray += sym["epsilon"] * psid**2 / 2
            else:  # sliding-hinge pendulum: coordinates (psi, u)
                psi, psid, u, ud = q[j], qd[j], q[j + 1], qd[j + 1]
                r = sp.Matrix([sym["b"] + u - sym["a"] * c(psi), sym["a"] * s(psi)])
                bodies.append((sym["m"], sym["I"], r, thd + psid))
                U += sym["k"] * u**2 / 2
                Ray += sym["epsilon"] * psid**2 / 2 + sym["c"] * ud**2 / 2
            j += el["nq"]
        self.bodies = bodies

        def ddt(expr):
            return sum(sp.diff(expr, Q[i]) * Qd[i] for i in range(len(Q)))

        # Kinetic energy from the inertial positions
        T = sp.Integer(0)
        for mu, J, r, om in bodies:
            P = O + Rm * r
            V = P.applyfunc(ddt)
            T += mu * (V.T * V)[0, 0] / 2 + J * om**2 / 2
        self.T_inertial = T

        # Generalized forces: follower thrust at the thruster point, moment, springs, dampers
        f_body = sp.Matrix([F * c(delta), F * s(delta)])
        f_in = Rm * f_body
        P_thr = O + Rm * sp.Matrix([-(h1 + h2), 0])
        nQ = len(Q)
        QF = [(f_in.T * P_thr.diff(Q[i]))[0, 0] for i in range(nQ)]
        QF[2] += Mom
        QF = [QF[i] - sp.diff(U, Q[i]) - sp.diff(Ray, Qd[i]) for i in range(nQ)]
        self.QF = QF

        # Lagrange: M_Q Qdd = QF + dT/dQ - (d(dT/dQd)/dQ) Qd
        p = [sp.diff(T, Qd[i]) for i in range(nQ)]
        MQ = sp.Matrix(nQ, nQ, lambda a, b: sp.diff(p[a], Qd[b]))
        rhs = sp.Matrix([QF[a] + sp.diff(T, Q[a]) - ddt(p[a]) for a in range(nQ)])
        self.MQ, self.rhs = MQ, rhs

        # Energy and mass matrix over nu = [v_x, v_z, theta_dot, q_dot]
        vx, vz = sp.symbols("v_x v_z")
        self.vx, self.vz = vx, vz
        Vin = Rm * sp.Matrix([vx, vz])
        sub_v = {Xd: Vin[0], Zd: Vin[1]}
        T_nu = sp.expand(sp.simplify(T.subs(sub_v)))
        nu = [vx, vz, thd] + qd
        self.nu = nu
        Mnu = sp.Matrix(len(nu), len(nu), lambda a, b: sp.diff(T_nu, nu[a], nu[b]))
        self.Mnu = Mnu.applyfunc(sp.simplify)
        self.T_nu = T_nu
        self.U = U
        self.Ray = Ray

        # Independent body-frame kinetic energy, from the velocity formula of docs/theory.md s.2:
        # V = (v_x + theta_dot z + dx/dq q_dot, v_z - theta_dot x + dz/dq q_dot).
        Tb = sp.Integer(0)
        for mu, J, r, om in bodies:
            Vb = sp.Matrix([vx + thd * r[1], vz - thd * r[0]])
            for i in range(nq):
                Vb += r.diff(q[i]) * qd[i]
            Tb += mu * (Vb.T * Vb)[0, 0] / 2 + J * om**2 / 2
        self.T_body = Tb
        # Thrust and moment power, from the body velocity of the thruster point
        self.power = (f_body[0] * vx + f_body[1] * (vz + thd * (h1 + h2)) + Mom * thd)

        # Numeric functions (mpmath). Arguments: parameters, inputs, then variables.
        self.param_syms = list(self.par.values()) + [e[k] for e in self.epar
                                                     for k in ("m", "I", "L", "k", "c", "a", "b",
                                                               "epsilon")]
        allv = self.param_syms + self.inputs + [th] + q + [Xd, Zd, thd] + qd
        self.f_MQ = sp.lambdify(allv, MQ, modules="mpmath")
        self.f_rhs = sp.lambdify(allv, rhs, modules="mpmath")
        self.f_MQ_d = sp.lambdify(allv, MQ, modules="numpy")
        self.f_rhs_d = sp.lambdify(allv, rhs, modules="numpy")
        bv = self.param_syms + self.inputs + [th] + q + [vx, vz, thd] + qd
        self.bv = bv
        self.f_Mnu = sp.lambdify(bv, self.Mnu, modules="mpmath")
        self.f_E = sp.lambdify(bv, T_nu + U, modules="mpmath")
        self.f_Tin_check = sp.lambdify(bv, T.subs(sub_v) - Tb, modules="mpmath")
        self.f_Mnu_d = sp.lambdify(bv, self.Mnu, modules="numpy")
        self.f_E_d = sp.lambdify(bv, T_nu + U, modules="numpy")

        # Check quantities, functions of the body state x = [vx, vz, th, thd, q, qd]
        xs = [vx, vz, th, thd] + q + qd
        self.xs = xs
        Eb = Tb + U
        self.f_dE = sp.lambdify(bv, sp.Matrix([sp.diff(Eb, v) for v in xs]), modules="mpmath")
        self.f_power = sp.lambdify(bv, self.power - 2 * Ray, modules="mpmath")
        # Body-frame momenta and their gradients with respect to x (for d/dt by the chain rule)
        px, pz, h = sp.diff(Tb, vx), sp.diff(Tb, vz), sp.diff(Tb, thd)
        piq = [sp.diff(Tb, v) for v in qd]
        mom = [px, pz, h] + piq
        self.f_mom = sp.lambdify(bv, sp.Matrix(mom), modules="mpmath")
        self.f_dmom = sp.lambdify(bv, sp.Matrix([[sp.diff(pm, v) for v in xs] for pm in mom]),
                                  modules="mpmath")
        # Right-hand sides of the body-frame balances (other than d/dt momentum):
        # px' + thd pz = F cos d; pz' - thd px = F sin d; h' + vz px - vx pz = M + F (h1+h2) sin d;
        # piq' - dTb/dq + dU/dq + dR/dqd = 0.
        other = [thd * pz - f_body[0],
                 -thd * px - f_body[1],
                 vz * px - vx * pz - Mom - F * (h1 + h2) * s(delta)]
        other += [-sp.diff(Tb, q[i]) + sp.diff(U, q[i]) + sp.diff(Ray, qd[i]) for i in range(nq)]
        self.f_other = sp.lambdify(bv, sp.Matrix(other), modules="mpmath")

    def param_values(self, conv):
        case = self.case
        vals = [case["body"][k] for k in ("m", "I", "F", "h1", "h2")]
        vals += [case["fixed"][k] for k in ("m0", "I0", "L0")]
        for el in case["elements"]:
            vals += [el[k] for k in ("m", "I", "L", "k", "c", "a", "b", "epsilon")]
        return [conv(v) for v in vals]

    def evaluate(self, state, delta, M):
        """x_dot, energy and mass matrix in mpmath, exact binary inputs."""
        nq = self.nq
        mp = mpmath.mpf
        x = [mp(v) for v in state]
        vx, vz, th, thd = x[0:4]
        q, qd = x[4:4 + nq], x[4 + nq:4 + 2 * nq]
        pv = self.param_values(mp)
        inp = [mp(delta), mp(M)]
        c, s = mpmath.cos(th), mpmath.sin(th)
        Xd = c * vx + s * vz
        Zd = -s * vx + c * vz
        args = pv + inp + [th] + q + [Xd, Zd, thd] + qd
        MQ = mpmath.matrix(self.f_MQ(*args))
        rhs = mpmath.matrix(self.f_rhs(*args))
        Qdd = mpmath.lu_solve(MQ, rhs)
        Xdd, Zdd = Qdd[0], Qdd[1]
        # v = R^T [Xd, Zd]  =>  v_dot = R^T [Xdd, Zdd] - thd (v_z, -v_x)
        vxd = c * Xdd - s * Zdd - thd * vz
        vzd = s * Xdd + c * Zdd + thd * vx
        xdot = [vxd, vzd, thd, Qdd[2]] + list(qd) + [Qdd[3 + i] for i in range(nq)]
        bargs = pv + inp + [th] + q + [vx, vz, thd] + qd
        E = self.f_E(*bargs)
        Mnu = mpmath.matrix(self.f_Mnu(*bargs))
        checks = self.check(bargs, xdot, Mnu)
        return xdot, E, Mnu, checks

    def check(self, bargs, xdot, Mnu):
        n = len(xdot)
        # (a) inertial T == body-frame T of the theory's velocity formula
        dT = abs(self.f_Tin_check(*bargs))
        # (b) energy rate
        gE = self.f_dE(*bargs)
        dEdt = sum(gE[i] * xdot[i] for i in range(n))
        pw = self.f_power(*bargs)
        e_scale = sum(abs(gE[i] * xdot[i]) for i in range(n)) + abs(pw)
        r_energy = abs(dEdt - pw) / e_scale
        # (c) body-frame momentum balances (3 + nq equations)
        G = mpmath.matrix(self.f_dmom(*bargs))
        oth = mpmath.matrix(self.f_other(*bargs))
        r_mom = mpmath.mpf(0)
        for a in range(G.rows):
            terms = [G[a, i] * xdot[i] for i in range(n)]
            res = sum(terms) + oth[a]
            scale = sum(abs(t) for t in terms) + abs(oth[a])
            r_mom = max(r_mom, abs(res) / scale)
        # (d) the mass matrix is symmetric positive definite and independent of theta
        sym = max(abs(Mnu[a, b] - Mnu[b, a]) for a in range(Mnu.rows) for b in range(Mnu.cols))
        mpmath.cholesky(Mnu)  # raises if not positive definite
        return dict(T=dT, energy=r_energy, momentum=r_mom, sym=sym)

    def evaluate_double(self, state, delta, M):
        """The same equations in plain double arithmetic (to size the consumer tolerance)."""
        import math
        nq = self.nq
        x = list(state)
        vx, vz, th, thd = x[0:4]
        q, qd = x[4:4 + nq], x[4 + nq:4 + 2 * nq]
        pv = self.param_values(float)
        c, s = math.cos(th), math.sin(th)
        Xd, Zd = c * vx + s * vz, -s * vx + c * vz
        args = pv + [delta, M] + [th] + q + [Xd, Zd, thd] + qd
        MQ = np.array(self.f_MQ_d(*args), dtype=float)
        rhs = np.array(self.f_rhs_d(*args), dtype=float).ravel()
        Qdd = np.linalg.solve(MQ, rhs)
        vxd = c * Qdd[0] - s * Qdd[1] - thd * vz
        vzd = s * Qdd[0] + c * Qdd[1] + thd * vx
        bargs = pv + [delta, M] + [th] + q + [vx, vz, thd] + qd
        return ([vxd, vzd, thd, Qdd[2]] + list(qd) + list(Qdd[3:]), float(self.f_E_d(*bargs)),
                np.array(self.f_Mnu_d(*bargs), dtype=float))


# ----------------------------------------------------------------------------------------------
# Output


def d(v):
    """Round an mpf (or float) once to the nearest double and print it exactly."""
    return repr(float(mpmath.mpf(v)))


def fmt(vals):
    return ", ".join(d(v) for v in vals)


def main():
    out = []
    w = out.append
    log = sys.stderr
    today = datetime.date.today().isoformat()
    w("// SPDX-License-Identifier: MIT")
    w("// Reference state derivatives of rigid vehicles with mixed slosh elements (generated file).")
    w("// Planar equations of motion derived independently of the library from the inertial-frame")
    w("// Lagrangian with SymPy, converted to body-axis quasi-velocities, evaluated in %d-digit" % DPS)
    w("// mpmath arithmetic on the exact binary values below and rounded once to double.")
    w("// Generated by:")
    w("//   /usr/bin/python3 tests/reference/make_mixed_vehicle_reference.py > tests/reference/mixed_vehicle_reference.hpp")
    w("// with SymPy %s, mpmath %s, NumPy %s, Python %s, on %s."
      % (sp.__version__, mpmath.__version__, np.__version__, sys.version.split()[0], today))
    w("// Do not edit by hand; see tests/reference/README.md.")
    w("//")
    w("// State x = [v_x, v_z, theta, theta_dot, q_1..q_nq, q_1_dot..q_nq_dot]; q concatenates the")
    w("// elements' coordinates in element order (mass_spring: s; pendulum: psi; sliding_pendulum:")
    w("// psi, u). mass_matrix is over nu = [v_x, v_z, theta_dot, q_dot], (3+nq)^2, row-major.")
    w("#pragma once")
    w("")
    w("namespace slosh::reference::mixed_vehicle {")
    w("")
    w("/// Dry vehicle: mass m at x = -h1, pitch inertia I about its centre, thruster at")
    w("/// x = -(h1 + h2) with thrust F along (cos delta, sin delta) in body axes.")
    w("struct Body {")
    w("  double m;")
    w("  double I;")
    w("  double F;")
    w("  double h1;")
    w("  double h2;")
    w("};")
    w("")
    w("/// Fixed fuel mass m0 at x = L0 with inertia I0 (all zero when absent).")
    w("struct Fixed {")
    w("  double m0;")
    w("  double I0;")
    w("  double L0;")
    w("};")
    w("")
    w("enum class Kind { mass_spring, pendulum, sliding_pendulum };")
    w("")
    w("/// One slosh element; fields a kind does not use are 0.")
    w("///  mass_spring      (q = s):      m at (L, s), inertia I, spring k, damper c.")
    w("///  pendulum         (q = psi):    m at (b - a cos psi, a sin psi), inertia I on")
    w("///                                 theta + psi, hinge damping epsilon.")
    w("///  sliding_pendulum (q = psi, u): m at (b + u - a cos psi, a sin psi), inertia I on")
    w("///                                 theta + psi, hinge spring k and damper c on u,")
    w("///                                 hinge damping epsilon on psi.")
    w("struct Element {")
    w("  Kind kind;")
    w("  const char* kind_name;")
    w("  int nq;  ///< number of coordinates (1 or 2)")
    w("  double m;")
    w("  double I;")
    w("  double L;")
    w("  double k;")
    w("  double c;")
    w("  double a;")
    w("  double b;")
    w("  double epsilon;")
    w("};")
    w("")
    w("/// One evaluation: state (n_states), inputs, x_dot (n_states), T + U, mass matrix.")
    w("struct Sample {")
    w("  const double* state;")
    w("  double delta;")
    w("  double M;")
    w("  const double* x_dot;")
    w("  double energy;")
    w("  const double* mass_matrix;  ///< (3 + nq) x (3 + nq), row-major")
    w("};")
    w("")
    w("struct Case {")
    w("  const char* name;")
    w("  Body body;")
    w("  Fixed fixed;")
    w("  int n_elements;")
    w("  const Element* elements;")
    w("  int nq;")
    w("  int n_states;  ///< 4 + 2 nq")
    w("  int n_samples;")
    w("  const Sample* samples;")
    w("};")
    w("")

    case_entries = []
    worst = dict(T=0, energy=0, momentum=0, sym=0, double_x=0.0, double_E=0.0, double_M=0.0)
    for case in CASES:
        name = case["name"]
        model = Model(case)
        nq = model.nq
        ns = 4 + 2 * nq
        rng = random.Random(case["seed"])
        el_lines = []
        for el in case["elements"]:
            el_lines.append('    {Kind::%s, "%s", %d, %s, %s, %s, %s, %s, %s, %s, %s},'
                            % (el["kind"], el["kind"], el["nq"], d(el["m"]), d(el["I"]),
                               d(el["L"]), d(el["k"]), d(el["c"]), d(el["a"]), d(el["b"]),
                               d(el["epsilon"])))
        w("inline constexpr Element %s_elements[] = {" % name)
        out.extend(el_lines)
        w("};")
        samples = []
        for k in range(N_SAMPLES):
            state, delta, M = random_sample(rng, nq, case["elements"])
            xdot, E, Mnu, chk = model.evaluate(state, delta, M)
            # Theta-independence of the mass matrix: re-evaluate at another pitch angle.
            st2 = list(state)
            st2[2] = state[2] + 1.234
            _, _, Mnu2, _ = model.evaluate(st2, delta, M)
            dth = max(abs(Mnu[a, b] - Mnu2[a, b]) for a in range(Mnu.rows)
                      for b in range(Mnu.cols))
            chk["sym"] = max(chk["sym"], dth)
            for key in ("T", "energy", "momentum", "sym"):
                worst[key] = max(worst[key], chk[key])
            # The same equations in double, measured in the units of the suggested tolerances.
            xd_d, E_d, M_d = model.evaluate_double(state, delta, M)
            r_x = max(abs(float(xd_d[i]) - float(xdot[i])) / (1.0 + abs(float(xdot[i])))
                      for i in range(ns))
            r_E = abs(E_d - float(E)) / abs(float(E))
            r_M = max(abs(M_d[a, b] - float(Mnu[a, b])) / float(mpmath.sqrt(Mnu[a, a] * Mnu[b, b]))
                      for a in range(Mnu.rows) for b in range(Mnu.cols))
            for key, val in (("double_x", r_x), ("double_E", r_E), ("double_M", r_M)):
                worst[key] = max(worst[key], val)
            print("%s sample %d: |T_in - T_body| %s J, energy rate rel %s, momentum rel %s, "
                  "M sym/theta %s; double: x_dot %.1e, E %.1e, M %.1e"
                  % (name, k, mpmath.nstr(chk["T"], 3), mpmath.nstr(chk["energy"], 3),
                     mpmath.nstr(chk["momentum"], 3), mpmath.nstr(chk["sym"], 3), r_x, r_E, r_M),
                  file=log)
            if not (chk["T"] < 1e-40 and chk["energy"] < 1e-40 and chk["momentum"] < 1e-40
                    and chk["sym"] < 1e-40):
                raise SystemExit("internal check failed for %s sample %d" % (name, k))
            tag = "%s_%d" % (name, k)
            w("inline constexpr double %s_state[] = {%s};" % (tag, fmt(state)))
            w("inline constexpr double %s_x_dot[] = {%s};" % (tag, fmt(xdot)))
            w("inline constexpr double %s_mass_matrix[] = {%s};"
              % (tag, fmt([Mnu[a, b] for a in range(Mnu.rows) for b in range(Mnu.cols)])))
            samples.append("    {%s_state, %s, %s, %s_x_dot, %s, %s_mass_matrix},"
                           % (tag, d(delta), d(M), tag, d(E), tag))
        w("inline constexpr Sample %s_samples[] = {" % name)
        out.extend(samples)
        w("};")
        w("")
        b, f = case["body"], case["fixed"]
        case_entries.append('    {"%s", {%s, %s, %s, %s, %s}, {%s, %s, %s}, %d, %s_elements, %d, %d, '
                            '%d, %s_samples},'
                            % (name, d(b["m"]), d(b["I"]), d(b["F"]), d(b["h1"]), d(b["h2"]),
                               d(f["m0"]), d(f["I0"]), d(f["L0"]), len(case["elements"]), name,
                               nq, ns, N_SAMPLES, name))
    w("inline constexpr Case cases[] = {")
    out.extend(case_entries)
    w("};")
    w("")
    w("}  // namespace slosh::reference::mixed_vehicle")
    print("worst: |T_in - T_body| %s J, energy rate rel %s, momentum rel %s, M sym/theta %s; "
          "double: x_dot %.1e, E %.1e, M %.1e"
          % (mpmath.nstr(worst["T"], 3), mpmath.nstr(worst["energy"], 3),
             mpmath.nstr(worst["momentum"], 3), mpmath.nstr(worst["sym"], 3), worst["double_x"],
             worst["double_E"], worst["double_M"]), file=log)
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
