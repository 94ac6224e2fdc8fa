"""Lagrange's equations of flexlink's hub link, derived by sympy from the energies (used by lagrange_model.py).

Nothing here uses flexlink's matrices or closed forms; only its conventions are shared (frames, coordinates,
the normalisation of the modes, the definition of modal damping).

The system (docs/model.md §2, §4). A hub turns by theta about the actuator axis n = R_x(zeta_A) e_z of the
inertial frame (z up, gravity g); a homogeneous Euler-Bernoulli link is clamped to it at distance h from the
axis; frame 3 is the hub frame rotated by the roll zeta_L about the link axis x3. The deflections are
w = sum q_j phi_j(x) along y3 and v = sum p_j phi_j(x) along z3 (0 <= x <= L); the link is inextensible, so
a point moves axially by u(x) = -1/2 int_0^x (w'^2 + v'^2) ds. Coordinates x = [theta, q_1..q_nw, p_1..p_nv].

  * Kinematics. A point of the link is at P = r_b(t) + R [h + x + u, w, v], R = R_x(zeta_A) R_z(theta)
    R_x(zeta_L), r_b(t) a prescribed base motion. Its velocity in frame 3 is R^T r_b' + omega x r + r', with
    [omega]x = R^T dR/dt formed and simplified by sympy (it finds omega = theta'[0, sin zeta_L, cos zeta_L]).
  * Second order. w, v, w', v' and their rates are scaled by eps, u and u' by eps^2, and every energy is
    expanded to eps^2 (docs/model.md §2: u is kept only where it multiplies a zeroth-order term).
  * T = 1/2 int rhoA |v_P|^2 dx + 1/2 m_p |v_P(L)|^2 + 1/2 Omega^T diag(J_x, J_p, J_p) Omega + 1/2 J_h theta'^2,
    Omega the body angular velocity of the tip payload, whose orientation is R R_z(w'(L)) R_y(-v'(L))
    (torsion-free); the other order of the two rotations gives the same T to second order (asserted).
  * V = 1/2 int (EI_z w''^2 + EI_y v''^2) dx - int m g.P dx, m = rhoA + m_p delta(x - L).
  * Dissipation: Rayleigh's 1/2 sum D_j q_j'^2 (D_j = 2 zeta_j omega_j mu, mu = rhoA L/4, omega_j the basis
    frequencies: flexlink's definition of modal damping) + 1/2 B_h theta'^2, and the torque T_c tanh(theta'/w_c).
  * Loads by virtual work: the actuator torque about n; a tip force F and moment (M_y, M_z), both in frame
    3, on the tip point and on the tip section's rotation. M_x is left out: on a torsion-free link the work
    of an axial moment depends on how the section's twist is defined.
  * Lagrange's equations d/dt dL/dx' - dL/dx + dR/dx' = Q by sympy's differentiation, d/dt the chain rule
    over x, x', x'' and the base motion: M = d2L/dx'dx', h the rest. The base velocity r_b' cancels
    (asserted numerically); its rate r_b'' acts as the fictive gravity. E = T + V and p_theta = dT/dtheta'
    are taken relative to the base (r_b' = 0, gravity g - r_b''), as flexlink defines them.
  * Spatial integrals. Every term of the expanded energies is split into a coordinate factor and a spatial
    factor (powers of x, mode shapes and their derivatives, and int_0^x phi_i' phi_j' ds from u); each
    spatial factor is integrated over [0, L] (or taken at x = L for the payload) by Gauss-Legendre
    quadrature, nested for the inner integral, nodes and weights by Newton's method on the Legendre
    recurrence.
  * Mode shapes. Phi = A cosh + B sinh + C cos + D sin of lambda x/L; sympy forms the boundary conditions,
    clamped at x = 0 and at x = L free (phi'' = phi''' = 0) or carrying the payload (EI phi''' = -m_p w^2 phi,
    EI phi'' = J_p w^2 phi', w^2 = (lambda/L)^4 EI/rhoA: the natural boundary conditions of beam plus tip
    body, flexlink's tip-mass basis). The determinant of that 4x4 matrix is the frequency equation; its roots
    are bracketed by a sign scan and bisected, the shape is the matrix's null vector (a column of its
    adjugate), scaled to generalised mass mu with the sign phi_j(L) = (-1)^(j+1) (flexlink's normalisation).
  * All in 40-digit mpmath arithmetic.
"""

import functools
import itertools

import mpmath as mp
import sympy as sp

mp.mp.dps = 40
GAUSS_POINTS = 40  # per level; lagrange_model.py checks 40 against 56 points

# ---------------------------------------------------------------------------------------------- quadrature


def gauss_legendre(n):
    """Nodes and weights of the n-point Gauss-Legendre rule on [-1, 1] at the working precision."""
    nodes, weights = [], []
    for k in range(1, n + 1):
        z = mp.cos(mp.pi * (k - mp.mpf(1) / 4) / (n + mp.mpf(1) / 2))
        for _ in range(100):
            p_prev, p = mp.mpf(1), z
            for m in range(2, n + 1):
                p_prev, p = p, ((2 * m - 1) * z * p - (m - 1) * p_prev) / m
            dp = n * (z * p - p_prev) / (z * z - 1)
            step = p / dp
            z -= step
            if abs(step) < mp.mpf(10) ** (-mp.mp.dps - 3):
                break
        p_prev, p = mp.mpf(1), z
        for m in range(2, n + 1):
            p_prev, p = p, ((2 * m - 1) * z * p - (m - 1) * p_prev) / m
        dp = n * (z * p - p_prev) / (z * z - 1)
        nodes.append(z)
        weights.append(2 / ((1 - z * z) * dp * dp))
    return nodes, weights


def check_gauss_legendre(n):
    """The rule integrates x^k exactly for k < 2n and not for k = 2n."""
    nodes, weights = gauss_legendre(n)
    for k in range(0, 2 * n, 3):
        exact = mp.mpf(2) / (k + 1) if k % 2 == 0 else mp.mpf(0)
        got = mp.fsum(w * z**k for z, w in zip(nodes, weights))
        assert abs(got - exact) < mp.mpf(10) ** (-mp.mp.dps + 5), (n, k)
    got = mp.fsum(w * z ** (2 * n) for z, w in zip(nodes, weights))
    assert abs(got - mp.mpf(2) / (2 * n + 1)) > mp.mpf(10) ** (-mp.mp.dps + 5)


# ---------------------------------------------------------------------------------------------- mode shapes


class ModeBasis:
    """Clamped beam eigenfunctions on [0, L]; r = m_p/(rhoA L), j = J_p/(rhoA L^3) (zero: free tip)."""

    LAM, R, J, XI = sp.symbols("lambda r j xi")
    _bc_matrix = None

    @classmethod
    def boundary_matrix(cls):
        if cls._bc_matrix is None:
            lam, r, j, xi = cls.LAM, cls.R, cls.J, cls.XI
            a, b, c, d = sp.symbols("a b c d")
            shape = a * sp.cosh(lam * xi) + b * sp.sinh(lam * xi) + c * sp.cos(lam * xi) + d * sp.sin(lam * xi)
            dk = [shape.diff(xi, k) for k in range(4)]
            # In xi = x/L: phi'' = Phi''/L^2 etc., so EI phi'' = J_p w^2 phi' reads Phi'' = j lambda^4 Phi'
            # and EI phi''' = -m_p w^2 phi reads Phi''' = -r lambda^4 Phi.
            conditions = [
                dk[0].subs(xi, 0),
                dk[1].subs(xi, 0),
                (dk[2] - j * lam**4 * dk[1]).subs(xi, 1),
                (dk[3] + r * lam**4 * dk[0]).subs(xi, 1),
            ]
            matrix, _ = sp.linear_eq_to_matrix(conditions, [a, b, c, d])
            cls._bc_matrix = (
                sp.lambdify((lam, r, j), matrix, "mpmath"),
                sp.lambdify((lam, r, j), matrix.det(), "mpmath"),
            )
        return cls._bc_matrix

    def __init__(self, n, length, mass_ratio=0.0, inertia_ratio=0.0):
        self.length = mp.mpf(length)
        r, j = mp.mpf(mass_ratio), mp.mpf(inertia_ratio)
        matrix, freq = self.boundary_matrix()
        self.lam, self.coef = [], []
        step, lo = mp.mpf("0.01"), mp.mpf("0.01")
        f_lo = freq(lo, r, j)
        while len(self.lam) < n:
            hi = lo + step
            f_hi = freq(hi, r, j)
            if f_lo * f_hi < 0:
                a, b, fa = lo, hi, f_lo
                for _ in range(140):  # bisection to 2^-140 of the bracket
                    m = (a + b) / 2
                    fm = freq(m, r, j)
                    if fm * fa < 0:
                        b = m
                    else:
                        a, fa = m, fm
                self.lam.append((a + b) / 2)
            lo, f_lo = hi, f_hi
        gl = gauss_legendre(60)
        for idx, lam in enumerate(self.lam):
            bc = mp.matrix(matrix(lam, r, j))
            best = None
            for row in range(4):  # a column of adj(bc): cofactors of one row
                cof = []
                for col in range(4):
                    minor = mp.matrix([[bc[i, k] for k in range(4) if k != col] for i in range(4) if i != row])
                    cof.append((-1) ** (row + col) * mp.det(minor))
                norm = mp.sqrt(mp.fsum(c * c for c in cof))
                if best is None or norm > best[0]:
                    best = (norm, [c / norm for c in cof])
            coef = best[1]
            residual = max(abs(mp.fsum(bc[i, k] * coef[k] for k in range(4))) for i in range(4))
            assert residual < mp.mpf(10) ** -25, residual
            # generalised mass over rhoA L: int_0^1 Phi^2 + r Phi(1)^2 + j Phi'(1)^2 = 1/4
            int_sq = mp.fsum(w * self._raw(coef, lam, 0, (z + 1) / 2) ** 2 for z, w in zip(*gl)) / 2
            gm = int_sq + r * self._raw(coef, lam, 0, 1) ** 2 + j * self._raw(coef, lam, 1, 1) ** 2
            scale = mp.sqrt(mp.mpf(1) / 4 / gm)
            if mp.sign(self._raw(coef, lam, 0, 1)) != (1 if idx % 2 == 0 else -1):
                scale = -scale
            self.coef.append([c * scale for c in coef])
        self._memo = {}

    @staticmethod
    def _raw(coef, lam, d, xi):
        y = lam * xi
        ch, sh = (mp.cosh(y), mp.sinh(y)) if d % 2 == 0 else (mp.sinh(y), mp.cosh(y))
        shift = d * mp.pi / 2
        return lam**d * (coef[0] * ch + coef[1] * sh + coef[2] * mp.cos(y + shift) + coef[3] * mp.sin(y + shift))

    def value(self, j, d, x):
        """d-th derivative of mode j (0-based) at x (m)."""
        key = (j, d, x)
        if key not in self._memo:
            self._memo[key] = self._raw(self.coef[j], self.lam[j], d, x / self.length) / self.length**d
        return self._memo[key]


# ---------------------------------------------------------------------------------------------- spatial integrals


X, S = sp.symbols("x s", real=True)


def split_spatial(expr, var):
    """expr expanded, as [(coefficient, spatial factor)], the spatial factor holding everything that
    depends on `var` (powers, mode shapes, integrals with `var` as limit)."""
    out = []
    for term in sp.Add.make_args(sp.expand(expr)):
        spatial, rest = [], []
        for f in sp.Mul.make_args(term):
            (spatial if f.has(var) else rest).append(f)
        out.append((sp.Mul(*rest), sp.Mul(*spatial)))
    return out


def integral_from_zero(expr, var, upper):
    """int_0^upper expr d(var), with the constant factors of every term taken out of the integral."""
    return sp.Add(*[c * sp.Integral(f, (var, 0, upper)) for c, f in split_spatial(expr, var)])


class SpatialEvaluator:
    """Numerical values of spatial factors for one basis: int_0^L f dx, or f at x = L."""

    def __init__(self, basis, phis, points):
        self.basis = basis
        self.index = {p: k for k, p in enumerate(phis)}
        self.length = basis.length
        z, w = gauss_legendre(points)
        self.rule = list(zip(z, w))
        self._memo = {}

    def _nodes(self, upper):
        return [((z + 1) * upper / 2, w * upper / 2) for z, w in self.rule]

    def ev(self, e, env):
        if e.is_Rational:
            return mp.mpf(e.p) / e.q
        if e.is_Symbol:
            return env[e]
        if e.is_Add:
            return mp.fsum(self.ev(a, env) for a in e.args)
        if e.is_Mul:
            return mp.fprod(self.ev(a, env) for a in e.args)
        if e.is_Pow:
            return self.ev(e.base, env) ** int(e.exp)
        if isinstance(e, sp.Derivative):
            ((var, count),) = e.variable_count
            return self.basis.value(self.index[e.expr.func], count, env[var])
        if isinstance(e, sp.Integral):
            ((var, lo, hi),) = e.limits
            assert lo == 0
            upper = self.ev(hi, env)
            key = (e, upper)
            if key not in self._memo:
                self._memo[key] = mp.fsum(w * self.ev(e.function, {**env, var: xv}) for xv, w in self._nodes(upper))
            return self._memo[key]
        if e.func in self.index:
            return self.basis.value(self.index[e.func], 0, self.ev(e.args[0], env))
        raise TypeError(f"cannot evaluate {e!r}")

    def over_link(self, f):
        return mp.fsum(w * self.ev(f, {X: xv}) for xv, w in self._nodes(self.length))

    def at_tip(self, f):
        return self.ev(f, {X: self.length})


# ---------------------------------------------------------------------------------------------- the derivation


def rot_x(a):
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), -sp.sin(a)], [0, sp.sin(a), sp.cos(a)]])


def rot_y(a):
    return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])


def rot_z(a):
    return sp.Matrix([[sp.cos(a), -sp.sin(a), 0], [sp.sin(a), sp.cos(a), 0], [0, 0, 1]])


def vee(m):
    return sp.Matrix([m[2, 1], m[0, 2], m[1, 0]])


def to_order(expr, eps, order):
    """The terms of expr up to eps^order: sines and cosines of arguments in eps by their Taylor
    polynomials, then the polynomial in eps truncated."""

    def taylor(e):
        arg = e.args[0]
        first = 1 if e.func == sp.sin else 0
        return sum((-1) ** ((k - first) // 2) * arg**k / sp.factorial(k) for k in range(first, order + 1, 2))

    expr = expr.replace(lambda e: isinstance(e, (sp.sin, sp.cos)) and e.has(eps), taylor)
    return sp.Add(*[t for t in sp.Add.make_args(sp.expand(expr)) if t.as_coeff_exponent(eps)[1] <= order])


def skew(v):
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


# Symbols shared by every derivation: theta and its rate, the base velocity and acceleration, the
# parameters, the loads, and the fields at one point of the link.
THETA, THETA_D = sp.symbols("x0 xd0")
BASE_V, BASE_A = list(sp.symbols("vb0:3")), list(sp.symbols("ab0:3"))
PARAM_NAMES = "rhoA EIz EIy h m_p J_p J_x J_h zeta_L zeta_A fs B_h T_c w_c"
PAR = dict(zip(PARAM_NAMES.split(), sp.symbols(PARAM_NAMES)))
GRAVITY = sp.Matrix(sp.symbols("g0:3"))
TORQUE, FORCE, MOMENT = sp.Symbol("T_ext"), sp.Matrix(sp.symbols("F0:3")), sp.Matrix([0, *sp.symbols("M1:3")])
EPS = sp.Symbol("epsilon")
W, V, U, W_D, V_D, U_D, W_S, V_S, W_SD, V_SD = sp.symbols("W V U Wd Vd Ud Ws Vs Wsd Vsd")


@functools.lru_cache(maxsize=None)
def pointwise_kinematics():
    """The energies per unit length (or of the payload) in terms of the fields at one point, truncated.

    Returns a dict: speed2 = |v_P|^2, rotation = the payload's rotary kinetic energy, gravity(g) = -g.P per
    unit mass, n_axis (frame 3), rot_per_slope = the tip section's virtual rotation per unit change of
    w'(L), v'(L), and r = the point's position in frame 3."""
    P, eps = PAR, EPS
    R = rot_x(P["zeta_A"]) * rot_z(THETA) * rot_x(P["zeta_L"])
    # R^T dR/dtheta, with the constant tilt and roll factors taken out of the derivative
    spin = (
        rot_x(P["zeta_L"]).T * (rot_z(THETA).T * rot_z(THETA).diff(THETA)).applyfunc(sp.trigsimp) * rot_x(P["zeta_L"])
    )
    n_axis = vee(spin.applyfunc(sp.trigsimp))
    assert sp.expand(R.T * R.diff(THETA) - skew(n_axis)).applyfunc(sp.trigsimp) == sp.zeros(3, 3)
    assert n_axis == sp.Matrix([0, sp.sin(P["zeta_L"]), sp.cos(P["zeta_L"])])
    omega = n_axis * THETA_D
    r = sp.Matrix([P["h"] + X + eps**2 * U, eps * W, eps * V])
    rd = sp.Matrix([eps**2 * U_D, eps * W_D, eps * V_D])
    vb = sp.Matrix(BASE_V)
    rel = omega.cross(r) + rd  # velocity relative to the base origin, frame 3
    # |R^T vb + rel|^2 = |vb|^2 + 2 (R^T vb).rel + |rel|^2 (R orthogonal)
    speed2 = to_order(vb.dot(vb) + 2 * (R.T * vb).dot(rel) + rel.dot(rel), eps, 2).subs(eps, 1)

    # tip payload: orientation R R_tip, R_tip = R_z(w'(L)) R_y(-v'(L)); body angular velocity
    # Omega = R_tip^T omega + vee(R_tip^T R_tip'), R_tip' by the chain rule over the slopes
    def payload_rotation(order_zy):
        a, b = eps * W_S, -eps * V_S
        rt = rot_z(a) * rot_y(b) if order_zy else rot_y(b) * rot_z(a)
        rt_dot = rt.diff(W_S) * W_SD + rt.diff(V_S) * V_SD
        body = vee(rt.T * skew(omega) * rt + rt.T * rt_dot)
        energy = (P["J_x"] * body[0] ** 2 + P["J_p"] * (body[1] ** 2 + body[2] ** 2)) / 2
        return to_order(energy, eps, 2).subs(eps, 1), rt.subs(eps, 1)

    rotation, r_tip = payload_rotation(True)
    other, _ = payload_rotation(False)
    assert sp.trigsimp(sp.expand(rotation - other)) == 0, "the order of the tip rotations matters at second order"
    rot_per_slope = [
        vee(
            (r_tip.diff(var) * r_tip.T)
            .subs({W_S: eps * W_S, V_S: eps * V_S})
            .applyfunc(lambda e: to_order(e, eps, 1).subs(eps, 1))
        )
        for var in (W_S, V_S)
    ]
    return {
        "speed2": speed2,
        "rotation": rotation,
        "gravity": lambda g: -(g.dot(R * r)).subs(eps, 1),
        "n_axis": n_axis,
        "rot_per_slope": rot_per_slope,
        "r": r.subs(eps, 1),
    }


def pdiff(e, var):
    """de/dvar for an expanded e, term by term: the power rule on its monomials in var (sympy's diff for
    theta, which sits inside sines and cosines)."""
    out = []
    for t in sp.Add.make_args(e):
        if var not in t.free_symbols:
            continue
        if var == THETA:
            out.append(t.diff(var))
        else:
            k = t.as_powers_dict()[var]
            assert k.is_Integer and k > 0
            out.append(k * t / var)
    return sp.Add(*out)


class Derivation:
    """M(x), h(x, x'), Q(x), E and p_theta of the hub link with nw + nv modes, as mpmath functions.

    Coordinates and rates are plain symbols; d/dt is the chain rule over them and over the prescribed
    base velocity vb, whose rate is ab."""

    def __init__(self, nw, nv):
        self.nw, self.nv = nw, nv
        n, nq = max(nw, nv), 1 + nw + nv
        self.phis = [sp.Function(f"phi{k + 1}") for k in range(n)]
        self.pos = [THETA] + list(sp.symbols(f"x1:{nq}"))
        self.vel = [THETA_D] + list(sp.symbols(f"xd1:{nq}"))
        q, qd = self.pos[1 : 1 + nw], self.vel[1 : 1 + nw]
        p, pd = self.pos[1 + nw :], self.vel[1 + nw :]
        P = PAR
        dw, dv = list(sp.symbols(f"Dw0:{nw}")), list(sp.symbols(f"Dv0:{nv}"))
        kin = pointwise_kinematics()

        def ddt(e):
            """Total time derivative without the x'' terms (those give M)."""
            return sum(e.diff(a) * b for a, b in zip(self.pos, self.vel)) + sum(
                e.diff(a) * b for a, b in zip(BASE_V, BASE_A)
            )

        # -- modal fields
        w = sum(qk * f(X) for qk, f in zip(q, self.phis))
        v = sum(pk * f(X) for pk, f in zip(p, self.phis))
        slope_sq = (
            sum(qk * f(S).diff(S) for qk, f in zip(q, self.phis)) ** 2
            + sum(pk * f(S).diff(S) for pk, f in zip(p, self.phis)) ** 2
        )
        u = -P["fs"] / 2 * integral_from_zero(slope_sq, S, X)
        fields = {
            W: w,
            V: v,
            U: u,
            W_D: ddt(w),
            V_D: ddt(v),
            U_D: ddt(u),
            W_S: w.diff(X),
            V_S: v.diff(X),
            W_SD: ddt(w.diff(X)),
            V_SD: ddt(v.diff(X)),
        }

        # -- spatial integration: each spatial factor becomes a placeholder symbol
        self.link_keys, self.tip_keys = {}, {}

        def integrate(expr, keys, prefix):
            total = []
            for c, f in split_spatial(expr.xreplace(fields), X):
                if f not in keys:
                    keys[f] = sp.Symbol(f"{prefix}{len(keys)}")
                total.append(c * keys[f])
            return sp.Add(*total)

        def over_link(e):
            return integrate(e, self.link_keys, "I")

        def at_tip(e):
            return integrate(e, self.tip_keys, "K")

        gvec = sp.Matrix(sp.symbols("G0:3"))
        speed2 = kin["speed2"]
        kinetic = (
            over_link(P["rhoA"] / 2 * speed2)
            + at_tip(P["m_p"] / 2 * speed2 + kin["rotation"])
            + P["J_h"] / 2 * THETA_D**2
        )
        strain = over_link((P["EIz"] * w.diff(X, 2) ** 2 + P["EIy"] * v.diff(X, 2) ** 2) / 2)
        potential_g = over_link(P["rhoA"] * kin["gravity"](gvec)) + at_tip(P["m_p"] * kin["gravity"](gvec))
        lagrangian = kinetic - strain - potential_g.xreplace(dict(zip(gvec, GRAVITY)))
        rayleigh = sp.expand(
            (
                P["B_h"] * THETA_D**2
                + sum(d * r_ * r_ for d, r_ in zip(dw, qd))
                + sum(d * r_ * r_ for d, r_ in zip(dv, pd))
            )
            / 2
        )

        # -- generalised forces by virtual work on the tip point and the tip section
        r, n_axis, rps = kin["r"], kin["n_axis"], kin["rot_per_slope"]
        gen = [TORQUE + FORCE.dot(n_axis.cross(r)) + MOMENT.dot(n_axis)]
        for k in range(nw):
            gen.append(
                FORCE.dot(r.diff(W) * self.phis[k](X) + r.diff(U) * u.diff(q[k]))
                + MOMENT.dot(rps[0]) * self.phis[k](X).diff(X)
            )
        for k in range(nv):
            gen.append(
                FORCE.dot(r.diff(V) * self.phis[k](X) + r.diff(U) * u.diff(p[k]))
                + MOMENT.dot(rps[1]) * self.phis[k](X).diff(X)
            )
        forces = [at_tip(g) for g in gen]

        # -- Lagrange's equations d/dt dL/dx' - dL/dx + dR/dx' = Q, with d/dt dL/dx' = (d2L/dx'dx') x'' + the
        # rest of the chain rule: M is the first part, h the rest (and the friction torque).
        momenta = [pdiff(lagrangian, cd) for cd in self.vel]
        mass = [[pdiff(m, a) for a in self.vel] for m in momenta]
        bias = []
        for m, c, cd in zip(momenta, self.pos, self.vel):
            terms = [t * b for a, b in zip(self.pos + BASE_V, self.vel + BASE_A) for t in sp.Add.make_args(pdiff(m, a))]
            bias.append(
                sp.Add(*terms, *sp.Add.make_args(-pdiff(lagrangian, c)), *sp.Add.make_args(pdiff(rayleigh, cd)))
            )
        bias[0] += P["T_c"] * sp.tanh(THETA_D / P["w_c"])
        kinetic_rel = kinetic.subs({b: 0 for b in BASE_V})
        energy = kinetic_rel + strain + potential_g.xreplace({gvec[k]: GRAVITY[k] - BASE_A[k] for k in range(3)})
        p_theta = pdiff(kinetic_rel, THETA_D)

        self.params = list(PAR.values()) + list(GRAVITY) + dw + dv
        loads = [TORQUE, *FORCE, MOMENT[1], MOMENT[2]]
        self.keys = list(self.link_keys.values()) + list(self.tip_keys.values())
        args = (self.pos, self.vel, BASE_V, BASE_A, loads, self.params, self.keys)
        self.f_mass = sp.lambdify(args, mass, "mpmath")
        self.f_bias = sp.lambdify(args, bias, "mpmath")
        self.f_forces = sp.lambdify(args, forces, "mpmath")
        self.f_energy = sp.lambdify(args, energy, "mpmath")
        self.f_p_theta = sp.lambdify(args, p_theta, "mpmath")
        self.lagrangian, self.rayleigh, self.bias, self.loads = lagrangian, rayleigh, bias, loads
        self.size = sum(len(sp.Add.make_args(e)) for e in bias) + sum(
            len(sp.Add.make_args(e)) for row in mass for e in row
        )


# ---------------------------------------------------------------------------------------------- cases


def section_properties(sec):
    if sec[0] == "rectangle":
        ay, az = map(mp.mpf, sec[1:])
        return ay * az, ay * az**3 / 12, az * ay**3 / 12  # A, I_y, I_z
    return tuple(map(mp.mpf, sec[1:]))


class Case:
    """One parameter set and its evaluation."""

    def __init__(self, spec, derivations, points=GAUSS_POINTS):
        self.spec = spec
        d = spec
        self.nw, self.nv = d["modes"]
        key = (self.nw, self.nv)
        if key not in derivations:
            derivations[key] = Derivation(*key)
        self.der = der = derivations[key]
        area, i_y, i_z = section_properties(d["section"])
        rho_a = mp.mpf(d["density"]) * area
        length = mp.mpf(d["length"])
        e_mod = mp.mpf(d["youngs_modulus"])
        m_p, j_p, j_x = (mp.mpf(v) for v in d["payload"])
        n = max(self.nw, self.nv)
        if d["basis"] == "ClampedTipMass":
            basis = ModeBasis(n, length, m_p / (rho_a * length), j_p / (rho_a * length**3))
        else:
            basis = ModeBasis(n, length)
        self.basis = basis
        mu = rho_a * length / 4
        freq = lambda k, ei: (basis.lam[k] / length) ** 2 * mp.sqrt(ei / rho_a)  # noqa: E731
        dw = [2 * mp.mpf(z) * freq(k, e_mod * i_z) * mu for k, z in enumerate(d["damping_w"])]
        dv = [2 * mp.mpf(z) * freq(k, e_mod * i_y) * mu for k, z in enumerate(d["damping_v"])]
        hub = d["hub"]
        values = {
            "rhoA": rho_a,
            "EIz": e_mod * i_z,
            "EIy": e_mod * i_y,
            "h": mp.mpf(d["hub_offset"]),
            "m_p": m_p,
            "J_p": j_p,
            "J_x": j_x,
            "J_h": mp.mpf(hub["inertia"]),
            "zeta_L": mp.mpf(hub["roll"]),
            "zeta_A": mp.mpf(hub["tilt"]),
            "fs": mp.mpf(1 if d["foreshortening"] else 0),
            "B_h": mp.mpf(hub["viscous"]),
            "T_c": mp.mpf(hub["coulomb"]),
            "w_c": mp.mpf(hub["coulomb_velocity"]),
        }
        assert list(values) == list(PAR)
        self.params = list(values.values()) + [mp.mpf(g) for g in hub["gravity"]] + dw + dv
        ev = SpatialEvaluator(basis, der.phis, points)
        self.keys = [ev.over_link(f) for f in der.link_keys] + [ev.at_tip(f) for f in der.tip_keys]
        self.tip_value = [basis.value(k, 0, length) for k in range(n)]
        self.tip_slope = [basis.value(k, 1, length) for k in range(n)]

    def args(self, st, base_v):
        m = lambda v: [mp.mpf(x) for x in v]  # noqa: E731
        loads = m([st["torque"], *st["tip_force"], st["tip_moment"][1], st["tip_moment"][2]])
        assert st["tip_moment"][0] == 0.0
        return (m(st["x"]), m(st["xd"]), m(base_v), m(st["base_acceleration"]), loads, self.params, self.keys)

    def evaluate(self, st):
        der = self.der
        a = self.args(st, [0, 0, 0])
        mass = mp.matrix(der.f_mass(*a))
        bias = mp.matrix(der.f_bias(*a))
        # the base velocity must drop out of the equations of motion
        bias_moving = mp.matrix(der.f_bias(*self.args(st, [0.7, -1.3, 0.4])))
        mass_moving = mp.matrix(der.f_mass(*self.args(st, [0.7, -1.3, 0.4])))
        assert mp.norm(bias - bias_moving) < mp.mpf(10) ** -30 * (1 + mp.norm(bias))
        assert mp.norm(mass - mass_moving) < mp.mpf(10) ** -30 * mp.norm(mass)
        forces = mp.matrix(der.f_forces(*a))
        nq = mass.rows
        for i, j in itertools.product(range(nq), range(nq)):
            assert abs(mass[i, j] - mass[j, i]) < mp.mpf(10) ** -30 * mp.norm(mass)
        accel = mp.lu_solve(mass, forces - bias)
        return {
            "mass": [mass[i, j] for i in range(nq) for j in range(nq)],
            "bias": list(bias),
            "forces": list(forces),
            "accel": list(accel),
            "energy": der.f_energy(*a),
            "p_theta": der.f_p_theta(*a),
        }
