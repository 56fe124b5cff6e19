# The growth superposition of exported Python modules: the NumPy port of growth_double.hpp and
# gauss_legendre.hpp (the mathematics is stated there). Where the closed forms cancel (within
# 1e-3 a of a smooth edge, a contact just past where its growth starts) a field is the sum of the
# flat punches the contact grew through, int p'(s) (flat punch of width s) ds. Gauss-Legendre nodes
# from numpy.polynomial.legendre; integrands take arrays of nodes. The density is p'(origin + sigma),
# a function of the offset sigma from the growth's start (0 without one), as in growth_double.hpp.
import numpy as _np


def _rt_rule01(n):
    x, w = _np.polynomial.legendre.leggauss(n)
    return (1 - x) / 2, w / 2


_RT_GL16 = _rt_rule01(16)
_RT_GL24 = _rt_rule01(24)


def _rt_graded_integral(f, start, to, dist):
    # int f over [start, to], nearly singular `dist` away from `to`: intervals halving towards it
    nodes, weights = _RT_GL16
    total = 0.0
    length = to - start
    for _ in range(2000):
        if length == 0:
            break
        nxt = length / 2 if abs(length) > dist / 4 else 0.0
        lo, hi = to - length, to - nxt
        total = total + _np.sum(weights * f(lo + (hi - lo) * nodes)) * (hi - lo)
        length = nxt
    return total


def _rt_graded_integral_over(f, lo, hi, points):
    # int f over [lo, hi], nearly singular at points (t, dist): split there and half way between
    # (a point on the axis, dist 0, graded to 1e-15 of the interval; one off it to its own distance)
    floor = 1e-15 * (hi - lo)
    pts = sorted([(min(max(t, lo), hi), d if d > 0 else floor) for t, d in points] + [(lo, _np.inf), (hi, _np.inf)])
    merged = []
    for t, d in pts:
        if merged and merged[-1][0] == t:
            merged[-1] = (t, min(merged[-1][1], d))
        else:
            merged.append((t, d))
    total = 0.0
    for (p, dp), (q, dq) in zip(merged, merged[1:]):
        if not q > p:
            continue
        m = (p + q) / 2
        total = total + _rt_graded_integral(f, m, q, dq) - _rt_graded_integral(f, m, p, dp)
    return total


_RT_NEAR_EDGE = 1e-3  # pressure and potentials within this fraction of a of a smooth edge: the growth
_RT_SHORT_GROWTH = 0.05  # a contact this little (relative) past its growth start: the growth from there


class _RtGrowth:
    def __init__(self, beta, breaks, start, start_term, smooth_left, smooth_right):
        self.beta, self.breaks, self.start = beta, breaks, start  # start: None if p' never vanishes
        self.start_term = start_term  # the term of p'(s) whose gate opens at start (the first such)
        self.smooth_left, self.smooth_right = smooth_left, smooth_right

    def origin(self):
        return 0.0 if self.start is None else self.start

    def short_growth(self, a):
        return self.start is not None and a - self.start < _RT_SHORT_GROWTH * a

    def near_moving_edge(self, a, dl, dr):
        left = (dl < dr) & self.smooth_left & (self.beta < 0)
        right = (dl >= dr) & self.smooth_right & (self.beta > -1)
        return (_np.minimum(dl, dr) < _RT_NEAR_EDGE * a) & (left | right)

    def pressure_growth_points(self, a, inside, dl, dr):
        # the indices of the points (inside the contact, distances dl, dr to its edges) whose
        # pressure takes the growth: all in a short growth, else those near a smooth moving edge,
        # found among the few near an edge at all (one pass over the points)
        if self.short_growth(a):
            return _np.flatnonzero(inside)
        at = _np.flatnonzero(_np.minimum(dl, dr) < _RT_NEAR_EDGE * a)
        return at[inside[at] & self.near_moving_edge(a, dl[at], dr[at])]


def _rt_make_growth(beta, gates, square_square, smooth_left, smooth_right):
    breaks = [root for root, rise in gates if _np.isfinite(root) and rise > 0]
    all_switch_on = len(breaks) == len(gates)
    start, start_term = None, None
    if all_switch_on and breaks and not square_square and min(breaks) > 0:
        start = min(breaks)
        start_term = breaks.index(start)
    return _RtGrowth(beta, breaks, start, start_term, smooth_left, smooth_right)


def _rt_force_growth_between(density, g, lo, hi):
    # P(hi) - P(lo) = int_lo^hi p'(s) ds without the difference; widths below the origin carry nothing
    o = g.origin()
    lo = max(lo, o)
    if not hi > lo:
        return 0.0
    kinks = [(k - o, 0.0) for k in g.breaks if lo <= k < hi]
    return float(_rt_graded_integral_over(density, lo - o, hi - o, kinks))


def _rt_force_by_growth(density, g, a):
    return _rt_force_growth_between(density, g, g.origin(), a)


def _rt_pressure_by_growth(density, g, a, dl, dr):
    beta = g.beta
    tau_end, closing = _np.inf, 0
    if beta < 0 and dl / -beta < tau_end:
        tau_end, closing = dl / -beta, -1
    if beta > -1 and dr / (1 + beta) < tau_end:
        tau_end, closing = dr / (1 + beta), 1
    if g.start is not None and a - g.start < tau_end:
        tau_end, closing = a - g.start, 0
    if not tau_end < _np.inf or tau_end <= 0:
        return None
    rest = (a - g.origin()) - tau_end  # the offset at tau_end: 0 when the integral runs back to the start

    def integrand(v):
        tau = tau_end * (1 - v * v)
        nl = -beta * tau_end * v * v if closing == -1 else dl + beta * tau
        nr = (1 + beta) * tau_end * v * v if closing == 1 else dr - (1 + beta) * tau
        return density(rest + tau_end * v * v) * 2 * tau_end * v / (_np.pi * _np.sqrt(nl * nr))

    kinks = []
    for b in g.breaks:  # a term switching on inside (v^2 = u) or just below (a branch point sqrt(-u) off 0)
        u = ((b - g.origin()) - rest) / tau_end
        if 0 < u < 1:
            kinks.append((_np.sqrt(u), 0.0))
        elif -1 < u < 0:
            kinks.append((0.0, _np.sqrt(-u)))
    # a distance that nearly closes at tau_end (rem + kappa tau_end v^2): a branch point off v = 0
    for rem, kappa, side in ((dl + beta * tau_end, -beta, -1), (dr - (1 + beta) * tau_end, 1 + beta, 1)):
        if closing != side and kappa > 0 and rem < kappa * tau_end:
            kinks.append((0.0, _np.sqrt(max(rem, 0.0) / (kappa * tau_end))))
    if not kinks:
        nodes, weights = _RT_GL24
        return float(_np.sum(weights * integrand(nodes)))
    return float(_rt_graded_integral_over(integrand, 0.0, 1.0, kinks))


def _rt_pressure_by_growth_many(density, g, a, dl, dr):
    # _rt_pressure_by_growth at arrays of distances, NaN where it has no value: the points whose
    # integrand is smooth (no kink) take the 24-node rule together, the density in one call at
    # every node of every point; the others go one by one
    dl, dr = _np.asarray(dl, dtype=float), _np.asarray(dr, dtype=float)
    beta = g.beta
    tau_end, closing = _np.full(dl.shape, _np.inf), _np.zeros(dl.shape, dtype=int)
    for on, bound, side in ((beta < 0, dl / -beta if beta < 0 else None, -1),
                            (beta > -1, dr / (1 + beta) if beta > -1 else None, 1),
                            (g.start is not None, None if g.start is None else _np.full(dl.shape, a - g.start), 0)):
        if on:
            take = bound < tau_end
            tau_end, closing = _np.where(take, bound, tau_end), _np.where(take, side, closing)
    valid = (tau_end < _np.inf) & (tau_end > 0)
    te = _np.where(valid, tau_end, 1.0)
    rest = (a - g.origin()) - te
    kinked = _np.zeros(dl.shape, dtype=bool)
    for b in g.breaks:
        u = ((b - g.origin()) - rest) / te
        kinked |= ((0 < u) & (u < 1)) | ((-1 < u) & (u < 0))
    for rem, kappa, side in ((dl + beta * te, -beta, -1), (dr - (1 + beta) * te, 1 + beta, 1)):
        if kappa > 0:
            kinked |= (closing != side) & (rem < kappa * te)
    out = _np.full(dl.shape, _np.nan)
    smooth = valid & ~kinked
    if _np.any(smooth):
        nodes, weights = _RT_GL24
        v, t, c, r = nodes[None, :], te[smooth][:, None], closing[smooth][:, None], rest[smooth][:, None]
        tau = t * (1 - v * v)
        nl = _np.where(c == -1, -beta * t * v * v, dl[smooth][:, None] + beta * tau)
        nr = _np.where(c == 1, (1 + beta) * t * v * v, dr[smooth][:, None] - (1 + beta) * tau)
        p = _np.reshape(density(_np.ravel(r + t * v * v)), tau.shape)
        out[smooth] = _np.sum(weights * (p * 2 * t * v / (_np.pi * _np.sqrt(nl * nr))), axis=1)
    for i in _np.flatnonzero(valid & kinked):
        out[i] = _rt_pressure_by_growth(density, g, a, dl[i], dr[i])
    return out


def _rt_potential_growth_mask(g, a, x0, w):
    # which points w take the growth route: the nearer edge within 1e-3 a, smooth and moving
    eps_l, eps_r = w - x0, w - (x0 + a)
    left = _np.abs(eps_l) < _np.abs(eps_r)
    if g.short_growth(a):
        return _np.ones(_np.shape(w), dtype=bool)
    moving = _np.where(left, g.smooth_left and g.beta < 0, g.smooth_right and g.beta > -1)
    return (_np.abs(_np.where(left, eps_l, eps_r)) < _RT_NEAR_EDGE * a) & moving


def _rt_potential_by_growth(density, closed, g, a, x0, w, derivative):
    # at one point w that _rt_potential_growth_mask selects: phi(a1, w) + the growth from a1 to a
    beta = g.beta
    eps_l, eps_r = complex(w) - x0, complex(w) - (x0 + a)
    shortg = g.short_growth(a)
    tau0 = a - g.start if shortg else _RT_SHORT_GROWTH * a
    a1, span = a - tau0, a - g.origin()
    base = 0j if shortg else complex(closed(a1, w))

    def shifted(e, d):  # e + d keeping e's imaginary part as it is (its sign of zero picks a side)
        out = _np.full(_np.shape(d), e, dtype=complex)
        out.real += d
        return out

    def integrand(tau):
        nl, nr = shifted(eps_l, beta * tau), shifted(eps_r, (1 + beta) * tau)
        rl, rr = _np.sqrt(nl), _np.sqrt(nr)
        if derivative:
            f = -1j / (4 * _np.pi) * (1.0 / (nl * rl * rr) + 1.0 / (rl * nr * rr))
        else:
            f = 1j / (2 * _np.pi * rl * rr)
        return density(span - tau) * f  # width a - tau

    points = []
    for e, kappa in ((eps_l, beta), (eps_r, 1 + beta)):
        if kappa == 0:
            continue
        ts = -e / kappa
        tc = min(max(ts.real, 0.0), tau0)
        points.append((tc, max(abs(ts - tc), 1e-300)))
    points += [(span - (b - g.origin()), max(a1 - b, 0.0)) for b in g.breaks if b < a]
    return base + complex(_rt_graded_integral_over(integrand, 0.0, tau0, points))
