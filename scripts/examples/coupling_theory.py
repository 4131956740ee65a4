"""The explicit-exchange stability of TubePump + Windkessel from a lumped model
(docs/coupling.md, "Why a limit"). The pump: a flow source with the loop's
inertance L and its pump-curve resistance R_p (the curve's slope, -d dp/dQ),
  L dQ/dt = -R_p (Q - Q_curve(0)) - dp;
the bed (C_v = 0): C d(dp)/dt = Q - dp/R. Each FMU's step with its input held
is exact, so over a communication step H (deviations from the operating point)
  Q'  = a Q + (1 - a) (-dp_held / R_p),  a = exp(-H R_p / L)
  dp' = b dp + (1 - b) R Q_held,         b = exp(-H / (R C)).
Jacobi (explicit) holds dp_held = dp, Q_held = Q: M = [[a, -(1-a)/R_p], [(1-b) R, b]];
stable iff det M < 1 (Jury; the other two conditions always hold):
  a b + (1 - a)(1 - b) R/R_p < 1.
For H -> infinity this is R < R_p: a bed stiffer than the pump (R > R_p) has a
largest stable H, about R_p C + L/R for small H (expand a, b). The iterated
coupling holds the end values (dp_held = dp', Q_held = Q'): an implicit map,
stable for every H; its fixed-point iteration contracts by (1-a)(1-b) R/R_p
(so the secant is used where that is > 1).

The exchange of the step mean (`step_loop_flow`, the pump's mean flow over the
step just finished: it conserves the volume handed over, docs/coupling.md
"Step-mean flows") adds a state: at t_n the master hands the bed the mean over
[t_{n-1}, t_n], centred half a step back, not Q(t_n). Over a step with dp held
the pump's mean is Qbar = phi Q + (1 - phi)(-dp/R_p), phi = (1 - a) L/(H R_p),
so on (Q_n, dp_n, Qbar_{n-1})
  M = [[a, -(1-a)/R_p, 0], [0, b, (1-b) R], [phi, -(1-phi)/R_p, 0]],
whose largest stable H is some 20-30% shorter than the sample's on the beds
of docs/coupling.md (the half step of delay)."""
import math

import numpy as np


def coefficients(L, R_p, C, R, H):
    return math.exp(-H * R_p / L), math.exp(-H / (R * C))


def jacobi_radius(L, R_p, C, R, H):
    a, b = coefficients(L, R_p, C, R, H)
    M = np.array([[a, -(1 - a) / R_p], [(1 - b) * R, b]])
    return max(abs(np.linalg.eigvals(M)))


def implicit_radius(L, R_p, C, R, H):
    a, b = coefficients(L, R_p, C, R, H)
    A = np.array([[1.0, (1 - a) / R_p], [-(1 - b) * R, 1.0]])
    B = np.diag([a, b])
    return max(abs(np.linalg.eigvals(np.linalg.solve(A, B))))


def fixed_point_factor(L, R_p, C, R, H):
    a, b = coefficients(L, R_p, C, R, H)
    return (1 - a) * (1 - b) * R / R_p


def max_stable_H(L, R_p, C, R, h_lo=1e-5, h_hi=100.0):
    """The largest H with det M < 1 (inf when R <= R_p: stable for every H)."""
    if R <= R_p:
        return math.inf
    det = lambda H: (lambda a, b: a * b + (1 - a) * (1 - b) * R / R_p)(*coefficients(L, R_p, C, R, H))
    lo, hi = h_lo, h_hi
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if det(mid) < 1 else (lo, mid)
    return lo


def small_step_estimate(L, R_p, C, R):
    return R_p * C + L / R


def step_mean_radius(L, R_p, C, R, H):
    """The Jacobi map's spectral radius when the pump hands over its step mean."""
    a, b = coefficients(L, R_p, C, R, H)
    phi = (1 - a) * L / (H * R_p)
    M = np.array([[a, -(1 - a) / R_p, 0.0], [0.0, b, (1 - b) * R], [phi, -(1 - phi) / R_p, 0.0]])
    return max(abs(np.linalg.eigvals(M)))


def max_stable_H_step_mean(L, R_p, C, R, h_lo=1e-5, h_hi=100.0, n=4000):
    """The first H (on a log scan, then bisected) where the step-mean map's radius
    reaches 1; inf when it stays below 1 up to h_hi."""
    hs = np.geomspace(h_lo, h_hi, n)
    bad = [h for h in hs if step_mean_radius(L, R_p, C, R, h) >= 1.0]
    if not bad:
        return math.inf
    hi = bad[0]
    lo = hs[max(0, int(np.searchsorted(hs, hi)) - 1)]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if step_mean_radius(L, R_p, C, R, mid) < 1.0 else (lo, mid)
    return lo
