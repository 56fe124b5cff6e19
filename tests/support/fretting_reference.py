"""The energy a fretting cycle dissipates, computed as the integral of traction times slip (no
punch displacement, no datum), for the tests of history.csv's `energy` (theory.md §12).

The Hertz cylinder (gap x^2/(2R), compliance A, contact half-width l, P = pi l^2/(2 A R)) at
constant P, cycled between +Q1 and -Q1 (Mindlin and Deresiewicz). On the branch falling from +Q1
the traction is q = f (p_l - p_c1) - 2 f (p_l - p_c), p_c(x) = sqrt(c^2 - x^2)/(A R) the pressure of
half-width c, and the inner end c of the reverse slip falls from l to c1 = l sqrt(1 - Q1/(f P)).
The surface's displacement relative to the centre (which sticks throughout) under p_c as traction
is r_c(x) = -x^2/(2R) inside |x| < c, and its derivative in c outside is
dr_c/dc = -(c/R) arccosh(|x|/c) (differentiating the outer closed form of ux'), so as c falls by dc
the slip of a point |x| > c changes by ds = (2 f c/R) arccosh(|x|/c) dc, where q = -f p_l. The
rising branch mirrors the falling one, so

    W = 2 * (4 f^2/R) int_c1^l c J(c) dc,    J(c) = int_c^l p_l(x) arccosh(x/c) dx,

both integrals by Gauss-Legendre (J after x = c + (l - c) sin^2 theta, which makes the square-root
ends of both factors smooth).
"""
import math

import numpy as np


def _gauss(n):
    t, w = np.polynomial.legendre.leggauss(n)
    return t, w


def hertz_cycle_energy(A, R, l, f, Q1, n=96):
    """Energy dissipated per cycle +Q1 -> -Q1 -> +Q1 of the Hertz cylinder (per unit thickness)."""
    P = math.pi * l * l / (2 * A * R)
    c1 = l * math.sqrt(1 - Q1 / (f * P))
    t, w = _gauss(n)

    def J(c):
        theta = (t + 1) * math.pi / 4  # [0, pi/2]
        x = c + (l - c) * np.sin(theta) ** 2
        dx = (l - c) * 2 * np.sin(theta) * np.cos(theta) * math.pi / 4
        p = np.sqrt(np.maximum(l * l - x * x, 0)) / (A * R)
        return float(np.sum(w * p * np.arccosh(np.maximum(x / c, 1)) * dx))

    c = c1 + (l - c1) * (t + 1) / 2
    outer = sum(wi * ci * J(ci) for wi, ci in zip(w, c)) * (l - c1) / 2
    return 2 * 4 * f * f / R * outer


def loop_area(Q, delta):
    """The area of a closed Q-delta loop sampled at its points in order (the shoelace formula):
    int Q d(delta), positive for a loop traversed with delta lagging Q."""
    return sum((Q[i] + Q[i + 1]) / 2 * (delta[i + 1] - delta[i]) for i in range(len(Q) - 1))
