"""Dispersion and dissipation of generalized-alpha at small steps, from its characteristic polynomial.

Reference for ode/tests/galpha.rs. With sympy 1.14.0: python3 galpha_dispersion.py

For the undamped oscillator q'' = -w^2 q and Omega = w h, a solution (q, v, a)_n = lam^n (Q, V, A) of the
method (ode/src/galpha.rs: the balance (1 - am) a1 + am a0 = -w^2 ((1 - af) q1 + af q0) and Newmark's
updates of q and v) exists when

  P(lam) = ((1 - am) lam + am)(lam - 1)^2
           + Omega^2 ((1 - af) lam + af)((1 - g) + g lam + ((1/2 - b) + b lam)(lam - 1)) = 0,

Chung & Hulbert's characteristic polynomial (J. Appl. Mech. 60, 1993) up to a factor. Writing the
principal root lam = exp(z), z = i Omega + c3 Omega^3 + ..., and solving P(exp z) = 0 order by order gives
the numerical frequency Im z = Omega_bar and the damping Re z = -xi_bar Omega_bar. Printed (with
g = 1/2 - am + af, b = (1 - am + af)^2 / 4):

  T_bar / T - 1 = -(9 af^2 - 6 af am - 6 af - 3 am^2 + 6 am - 2) / 24 * Omega^2 + O(Omega^4)
                = (11 rho^2 - 14 rho + 11) / (24 (1 + rho)^2) * Omega^2     (Chung-Hulbert parameters)
  xi_bar        = (af - am)(af + am - 1)^2 / 8 * Omega^3 + O(Omega^5)
                = (1 - rho)^3 / (2 (1 + rho)^3) * Omega^3                    (Chung-Hulbert parameters)

rho = 1 gives the trapezoidal rule's Omega^2 / 12 and no damping. The next terms (Omega^4 of the period,
Omega^5 of the damping) are printed as well:

  T_bar / T - 1, Omega^4: -(405 af^4 - 1260 af^3 am - 180 af^3 - 810 af^2 am^2 + 2700 af^2 am - 720 af^2
                            + 900 af am^3 - 540 af am^2 - 960 af am + 480 af + 765 am^4 - 1980 am^3
                            + 1680 am^2 - 480 am + 32) / 5760
  xi_bar, Omega^5:        (af - am)(af + am - 1)^2 (27 af^2 - 18 af am - 18 af - 33 am^2 + 42 am - 10) / 192
"""

import sympy as sp

W, am, af, rho, lam = sp.symbols("Omega alpha_m alpha_f rho lam", positive=True)
g = sp.Rational(1, 2) - am + af
b = sp.Rational(1, 4) * (1 - am + af) ** 2
P = ((1 - am) * lam + am) * (lam - 1) ** 2 + W**2 * ((1 - af) * lam + af) * (
    (1 - g) + g * lam + ((sp.Rational(1, 2) - b) + b * lam) * (lam - 1)
)
cs = sp.symbols("c2:8")
z = sp.I * W + sum(c * W ** (k + 2) for k, c in enumerate(cs))
expr = sp.expand(sp.series(P.subs(lam, sp.exp(z)), W, 0, 9).removeO())
sol = {}
for k in range(3, 9):
    co = sp.expand(expr.coeff(W, k).subs(sol))
    free = [c for c in cs if co.has(c) and c not in sol]
    if free:
        sol[free[0]] = sp.simplify(sp.solve(co, free[0])[0])
zz = sp.expand(z.subs(sol), complex=True)
omega_bar = sp.im(zz)
period = sp.series(W / omega_bar - 1, W, 0, 4).removeO().coeff(W, 2)
xi = sp.series(-sp.re(zz) / omega_bar, W, 0, 4).removeO().coeff(W, 3)
ch = {am: (2 * rho - 1) / (rho + 1), af: rho / (rho + 1)}
print("T_bar/T - 1 =", sp.factor(period), "* Omega^2")
print("  Chung-Hulbert:", sp.factor(sp.simplify(period.subs(ch))), "* Omega^2")
print("xi_bar =", sp.factor(xi), "* Omega^3")
print("  Chung-Hulbert:", sp.factor(sp.simplify(xi.subs(ch))), "* Omega^3")

# The next terms, for comparisons at larger Omega (Chung-Hulbert parameters).
period4 = sp.series(W / omega_bar - 1, W, 0, 6).removeO().coeff(W, 4)
xi5 = sp.series(-sp.re(zz) / omega_bar, W, 0, 6).removeO().coeff(W, 5)
print("Omega^4 term of T_bar/T - 1:", sp.factor(sp.simplify(period4)))
print("  Chung-Hulbert:", sp.factor(sp.simplify(period4.subs(ch))))
print("Omega^5 term of xi_bar:", sp.factor(sp.simplify(xi5)))
print("  Chung-Hulbert:", sp.factor(sp.simplify(xi5.subs(ch))))
