"""An independent reference for the paper's punch (theory.md §5, §8): the symmetric flat punch with
rounded edges, flat length c, edge radius R, by quadrature of Muskhelishvili's direct forms in mpmath.

Nothing here uses punchline: not its closed forms (rounded(b, R), the regularising flat punch, the
growth integrals) nor its binary. The contact is symmetric, -l < x < l with l = a/2, x centred on the
flat (the profile's frame x0 = -a/2); the gap is z(x) = (|x| - c/2)^2 / (2R) for |x| > c/2, else 0.
For a contact with both edges smooth,

    p(x) = (1/(pi A)) sqrt(l^2 - x^2) PV int_{-l}^{l} z'(t) / ((t - x) sqrt(l^2 - t^2)) dt
    P    = (1/A) int_{-l}^{l} t z'(t) / sqrt(l^2 - t^2) dt

The principal value goes by subtracting z'(x) (PV int dt / ((t - x) sqrt(l^2 - t^2)) = 0 inside), so
that the integrand is the difference quotient (z'(t) - z'(x)) / (t - x), bounded; t = l sin(theta)
takes the weight away, and the quadrature is split where the quotient is not smooth: the kinks of z'
at t = +-c/2 and t = x. The quotient is formed piece by piece without a subtraction of near-equal
numbers (on one linear piece of z' it is that piece's slope).

Run as a script, or self_test(): Hertz's pressure and force, Ciavarella's closed form of P, the forces
theory.md §5 lists, the root finder.
"""
import mpmath
from mpmath import mp, mpf

mp.dps = 50  # 30 digits are asked of the reference; 20 spare for the quadrature's own rounding


def _params(c, R, E, nu):
    c, R, E, nu = mpf(c), mpf(R), mpf(E), mpf(nu)
    return c, R, 2 * (1 - nu * nu) / E  # A: a rigid punch, plane strain (theory.md §0)


class Punch:
    """The rounded flat punch of flat length c and edge radius R on a body of E, nu (plane strain,
    rigid punch). Numbers given as strings or ints are taken exactly ("0.4999", not a double)."""

    def __init__(self, c="10", R="80", E="1000", nu="0.4999", slope=None, kinks=None):
        self.c, self.R, self.A = _params(c, R, E, nu)
        self.h = self.c / 2
        # slope(t): z'(t); quotient(t, x): (z'(t) - z'(x)) / (t - x); kinks: where z' is not smooth.
        # The default is the rounded punch; Hertz (slope t/R) replaces them in the self-test.
        self._slope = slope or self._rounded_slope
        self._kinks = kinks if kinks is not None else [-self.h, self.h]
        self._quotient = self._rounded_quotient if slope is None else None

    # z'(t) of the rounded punch: 0 on the flat, (t -+ h)/R on the roundings
    def _rounded_slope(self, t):
        if t > self.h:
            return (t - self.h) / self.R
        if t < -self.h:
            return (t + self.h) / self.R
        return mpf(0)

    def _piece(self, t):
        return 1 if t > self.h else (-1 if t < -self.h else 0)

    def _rounded_quotient(self, t, x):
        # same linear piece: its slope exactly (no 0/0 next to t = x); else the plain quotient, whose
        # numerator and denominator are then not differences of near-equal numbers
        if self._piece(t) == self._piece(x):
            return mpf(0) if self._piece(t) == 0 else 1 / self.R
        return (self._rounded_slope(t) - self._rounded_slope(x)) / (t - x)

    def gap(self, x):
        x = mpf(x)
        return (abs(x) - self.h) ** 2 / (2 * self.R) if abs(x) > self.h else mpf(0)

    def _cuts(self, l, extra=()):
        # the angles theta = asin(t/l) of the kinks and of `extra` inside (-l, l), with the ends
        pts = [-mp.pi / 2, mp.pi / 2]
        for t in list(self._kinks) + list(extra):
            if -l < t < l:
                pts.append(mpmath.asin(t / l))
        return sorted(set(pts))

    def force(self, a):
        """P(a) = (1/A) int_{-l}^{l} t z'(t) / sqrt(l^2 - t^2) dt, t = l sin(theta)."""
        l = mpf(a) / 2

        def g(th):
            t = l * mpmath.sin(th)
            return t * self._slope(t)

        return mpmath.quad(g, self._cuts(l)) / self.A

    def pressure(self, a, x):
        """p(a, x) for |x| < a/2 by the direct form; 0 outside the contact."""
        l, x = mpf(a) / 2, mpf(x)
        if not (-l < x < l):
            return mpf(0)
        zx = self._slope(x)

        def g(th):
            t = l * mpmath.sin(th)
            if self._quotient:
                return self._quotient(t, x)
            return (self._slope(t) - zx) / (t - x)  # the self-test's smooth slopes only

        integral = mpmath.quad(g, self._cuts(l, [x]))
        return mpmath.sqrt(l * l - x * x) * integral / (mp.pi * self.A)

    def width(self, P):
        """The contact a with P(a) = P (> 0): P rises from 0 at a = c (below c the punch touches only
        with its flat, and a smooth-edge contact carries no force), so the root is bracketed in
        (c, a_hi) with a_hi doubled until P(a_hi) > P."""
        P = mpf(P)
        if not P > 0:
            raise ValueError("the force must be > 0")
        lo, hi = self.c, 2 * self.c
        while self.force(hi) < P:
            lo, hi = hi, 2 * hi
        # Illinois false position on the bracket; findroot's own tolerance is the working precision's
        # (a tighter one is never met: it ran all its steps)
        return mpmath.findroot(lambda w: self.force(w) - P, (lo, hi), solver="illinois", maxsteps=200)

    def ciavarella_force(self, a):
        """Ciavarella, Hills and Monno's closed form of P (theory.md §5), a check of force() only."""
        l = mpf(a) / 2
        phi0 = mpmath.asin(self.h / l)
        return l * l / (2 * self.A * self.R) * (mp.pi - 2 * phi0 - mpmath.sin(2 * phi0))


def paper_punch():
    """The paper's punch (theory.md §8): c = 10, R = 80, E = 1000, nu = 0.4999, exactly."""
    return Punch("10", "80", "1000", "0.4999")


def self_test():
    ok = True

    def say(name, err, bound):
        nonlocal ok
        good = err < bound
        ok = ok and good
        print(f"{'ok  ' if good else 'FAIL'} {name}: {mpmath.nstr(err, 3)} (bound {mpmath.nstr(bound, 3)})")

    tiny = mpf(10) ** -40
    # Hertz, z = x^2/(2R): p = sqrt(l^2 - x^2)/(A R), P = pi l^2/(2 A R): the sign and normalisation
    R = mpf(40)
    hertz = Punch("10", "40", "1000", "0.4999", slope=lambda t: t / R, kinks=[])
    a = mpf(4)
    worst = max(abs(hertz.pressure(a, x) - mpmath.sqrt(a * a / 4 - mpf(x) ** 2) / (hertz.A * R))
                for x in ("-1.9", "-1", "0", "0.3", "1.5", "1.999"))
    say("Hertz pressure, relative to p0", worst / (a / 2 / (hertz.A * R)), tiny)
    say("Hertz force, relative", abs(hertz.force(a) / (mp.pi * a * a / 8 / (hertz.A * R)) - 1), tiny)
    # the paper's punch: P against Ciavarella's closed form, and the forces theory.md §5 lists
    pp = paper_punch()
    for a in ("10.8", "11.6", "12.4", "10.001", "30"):
        say(f"paper punch P({a}) = Ciavarella's", abs(pp.force(a) / pp.ciavarella_force(a) - 1), tiny)
    for a, P in (("10.8", "9.13305783679221"), ("11.6", "26.5074382580304"), ("12.4", "49.9061136779996")):
        say(f"paper punch P({a}) = theory.md's {P}", abs(pp.force(a) / mpf(P) - 1), mpf("1e-14"))
    # the pressure is even and integrates to P (x = l sin(theta), split at the kinks; at 25 digits,
    # a quadrature of quadratures)
    a = mpf("12.4")
    say("p(x) = p(-x)", abs(pp.pressure(a, "3.7") - pp.pressure(a, "-3.7")), tiny)
    with mp.workdps(25):
        th0 = mpmath.asin(pp.c / a)
        P_int = mpmath.quad(lambda th: pp.pressure(a, a / 2 * mpmath.sin(th)) * a / 2 * mpmath.cos(th),
                            [-mp.pi / 2, -th0, th0, mp.pi / 2])
    say("int p dx = P", abs(P_int / pp.force(a) - 1), mpf(10) ** -20)
    # no force at or below a = c (the flat alone touches), a little just above it: the root's bracket
    say("P(c) = 0 = P(c/2)", abs(pp.force(pp.c)) + abs(pp.force(pp.c / 2)), tiny)
    near = pp.force(pp.c * (1 + mpf("1e-6")))
    say("0 < P(c (1 + 1e-6)) < 1e-6", mpf(0) if 0 < near < mpf("1e-6") else mpf(1), mpf("0.5"))
    # the root finder, well inside and next to c
    for P in ("20", "1e-6"):
        w = pp.width(P)
        say(f"P(width({P})) = {P}", abs(pp.force(w) / mpf(P) - 1), mpf(10) ** -40)
    print("self-test", "passed" if ok else "FAILED")
    return ok


if __name__ == "__main__":
    raise SystemExit(0 if self_test() else 1)
