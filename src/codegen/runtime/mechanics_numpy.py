# The surface mechanics of exported Python modules: the NumPy port of mechanics_double.hpp (the
# mathematics is stated there): the generalized Coulomb law, the tangential force, the surface
# displacements. F is the module's fields at one parameter set (_RtFields, filled by the module's
# _fields(P)): frame_x0(a), pressure(a, x), force(a), edges(a) -> (K0, Ka), potential(a, w),
# potential_nodes(a, w) (the same at a quadrature's nodes: the closed forms next to a smooth edge),
# gap(a, xi) (local positions, arrays), kinks(a), has_contact(length), growth (or None), density(sigma),
# compliance, left_square, right_square. The exported pressure is finite (0 at the edges), so
# Coulomb's law needs no signs of infinities here.
# Needs growth_numpy.py (the graded quadrature, the growth between two widths) pasted before it.
import numpy as _np

_RT_NEAR_STICK = 0.05  # a* this close to a (relative): the growth from a* to a instead of a difference


class _RtFields:
    def __init__(self, **fields):
        self.__dict__.update(fields)


def _rt_stick_near_contact(F, a, astar):
    return 0 < astar < a and F.growth is not None and a - astar < _RT_NEAR_STICK * a


def _rt_tforce(F, a, astar, f):
    if _rt_stick_near_contact(F, a, astar):
        return f * _rt_force_growth_between(F.density, F.growth, astar, a)
    return f * (F.force(a) - (F.force(astar) if F.has_contact(astar) else 0.0))


def _rt_traction_by_growth(F, a, astar, f, x):
    # in the stick zone: p(a) - p(a*) is the growth from a* to a (flat punches of widths a - tau)
    g = F.growth
    beta, x0, x0s = g.beta, F.frame_x0(a), F.frame_x0(astar)
    if not x0s < x < x0s + astar:
        return None
    span, dl, dr, from_origin = a - astar, x - x0, (x0 + a) - x, a - g.origin()

    def integrand(tau):
        return F.density(from_origin - tau) / (_np.pi * _np.sqrt((dl + beta * tau) * (dr - (1 + beta) * tau)))

    dist = _np.inf
    if beta < 0:
        dist = min(dist, dl / -beta - span)
    if beta > -1:
        dist = min(dist, dr / (1 + beta) - span)
    points = [(span, max(dist, 0.0))]
    points += [(from_origin - (b - g.origin()), max(astar - b, 0.0)) for b in g.breaks if b < a]
    return f * float(_rt_graded_integral_over(integrand, 0.0, span, points))


def _rt_traction(F, a, astar, f, x):
    xs = _np.asarray(x, dtype=float)
    stick = F.has_contact(astar)
    q = f * (F.pressure(a, xs) - (F.pressure(astar, xs) if stick else 0.0))
    if _rt_stick_near_contact(F, a, astar):
        q = _np.array(q, dtype=float, ndmin=1)
        flat = q.reshape(-1)
        for i, xi in enumerate(_np.ravel(xs)):
            v = _rt_traction_by_growth(F, a, astar, f, float(xi))
            if v is not None:
                flat[i] = v
        q = flat.reshape(_np.shape(xs))
    return q


def _rt_displacement_line(F, a, xs):
    # u relative to the left contact edge at the points xs (1-d): the gap relation inside, outside
    # u' = -2A Im phi(t - i0) marched outwards from each edge, square edges' singular parts in closed form
    x0 = F.frame_x0(a)
    xl, xr, A = x0, x0 + a, F.compliance
    out = _np.zeros(len(xs))
    inside = (xs >= xl) & (xs <= xr)
    gap = F.gap(a, _np.concatenate(([xl - x0, xr - x0], xs[inside] - x0)))
    zl = gap[0]
    out[inside] = -(gap[2:] - zl)
    left, right = _np.flatnonzero(xs < xl), _np.flatnonzero(xs > xr)
    if not (left.size or right.size):
        return out
    k = F.edges(a)
    kl, kr = (k[0] if F.left_square else 0.0), (k[1] if F.right_square else 0.0)

    def regular(t):
        wl = t - x0
        with _np.errstate(all="ignore"):
            v = -2 * A * _np.imag(F.potential_nodes(a, t + 0j))
            # K / sqrt(d) only within d < a (farther out it would cancel u' ~ 1/d away)
            v = v - _np.where((wl < 0) & (wl > -a), A * kl / _np.sqrt(_np.abs(wl)), 0.0)
            v = v + _np.where((wl > a) & (wl < 2 * a), A * kr / _np.sqrt(_np.abs(wl - a)), 0.0)
        # nodes within 64 ulps of an edge count 0: their weights are below rounding
        tol = 64 * _np.finfo(float).eps * a
        return _np.where((_np.abs(wl) <= tol) | (_np.abs(wl - a) <= tol), 0.0, v)

    # next to a smooth edge u' - u'(edge) ~ sqrt(d): panels down to 1e-7 a; a square edge's regular
    # part to 1e-15 a; each piece also graded towards d = a, where K / sqrt(d) stops (as
    # mechanics_double.hpp)
    square, smooth = 1e-15 * a, 4e-7 * a
    floor_l, floor_r = (square if F.left_square else smooth), (square if F.right_square else smooth)
    at, value = xr, -(gap[1] - zl)
    for i in right[_np.argsort(xs[right], kind="stable")]:
        value += _rt_graded_integral_over(regular, at, xs[i], [(at, max(at - xr, floor_r)), (xr + a, a)]) - \
            2 * A * kr * (_np.sqrt(min(xs[i] - xr, a)) - _np.sqrt(min(at - xr, a)))
        at = xs[i]
        out[i] = value
    at, value = xl, 0.0
    for i in left[_np.argsort(-xs[left], kind="stable")]:
        value -= _rt_graded_integral_over(regular, xs[i], at, [(at, max(xl - at, floor_l)), (xl - a, a)]) + \
            2 * A * kl * (_np.sqrt(min(xl - xs[i], a)) - _np.sqrt(min(xl - at, a)))
        at = xs[i]
        out[i] = value
    return out


def _rt_cumulative_force(F, length, xs):
    # the force left of each x, marched through the points in order (compensated sums), with
    # xi = length sin^2(theta/2); each piece graded towards the kinks and the ends; square edges'
    # K / sqrt(d) in closed form, at the distance the pressure's kernel sees
    x0 = F.frame_x0(length)
    k = F.edges(length)
    kl, kr = (k[0] if F.left_square else 0.0), (k[1] if F.right_square else 0.0)

    def theta(xi):
        return 2 * _np.arcsin(_np.sqrt(min(max(xi / length, 0.0), 1.0)))

    singular = [(theta(length / 2), 0.0), (0.0, 1e-3), (_np.pi, 1e-3)] + [(theta(b), 0.0) for b in F.kinks(length)]

    def g(th):
        s = _np.sin(th / 2)
        x = x0 + length * s * s
        xi = x - x0
        with _np.errstate(all="ignore"):
            v = F.pressure(length, x) - (kl / _np.sqrt(xi) if kl else 0.0) - (kr / _np.sqrt(length - xi) if kr else 0.0)
        return v * (length / 2) * _np.sin(th)

    def piece(lo, hi):
        points = []
        for t, d in singular:
            c = min(max(t, lo), hi)
            points.append((c, max(d, abs(t - c))))
        return _rt_graded_integral_over(g, lo, hi, points)

    local = _np.minimum(_np.asarray(xs, dtype=float) - x0, length)
    out = _np.zeros(len(local))
    at, total, carry = 0.0, 0.0, 0.0  # Neumaier's compensated sum of the pieces
    for i in sorted(_np.flatnonzero(local > 0), key=lambda i: local[i]):
        to = theta(local[i])
        if to > at:
            v = float(piece(at, to))
            t = total + v
            carry += (total - t) + v if abs(total) >= abs(v) else (v - t) + total
            total, at = t, to
        xi = local[i]
        out[i] = total + carry + 2 * kl * _np.sqrt(xi) + 2 * kr * (_np.sqrt(length) - _np.sqrt(length - xi))
    return out


def _rt_surface_displacements(F, a, astar, f, beta, tangential, x, xref):
    # uz = u(a) + beta A f (F(a) - F(a*)), ux = f (u(a) - u(a*)) - beta A F(a), relative to xref: each
    # term c (v(x) - v(xref)) a line of its own
    xs = _np.ravel(_np.asarray(x, dtype=float))
    stick = F.has_contact(astar) and f != 0
    need_f = beta != 0 and (tangential or f != 0)
    ba = beta * F.compliance
    terms = ((not tangential or f != 0, _rt_displacement_line, a, f if tangential else 1.0),
             (tangential and stick, _rt_displacement_line, astar, -f),
             (need_f, _rt_cumulative_force, a, -ba if tangential else ba * f),
             (not tangential and need_f and stick, _rt_cumulative_force, astar, -ba * f))
    r = _np.zeros(len(xs))
    for on, line, length, c in terms:
        if on:
            r = r + c * (line(F, length, xs) - line(F, length, _np.array([float(xref)]))[0])
    return r.reshape(_np.shape(x)) if _np.ndim(x) else float(r[0])


def _rt_traction_memory(F, m, x):
    # q = sum_k g_k (p(w_k+1) - p(w_k)), each piece as _rt_traction
    w, g = _rt_memory(m)
    q = _np.zeros(_np.shape(_np.asarray(x, dtype=float)))
    for k in range(len(g)):
        q = q + _rt_traction(F, w[k + 1], w[k], g[k], x)
    return q


def _rt_tforce_memory(F, m):
    w, g = _rt_memory(m)
    return sum(_rt_tforce(F, w[k + 1], w[k], g[k]) for k in range(len(g)))


def _rt_surface_displacements_memory(F, a, m, beta, tangential, x, xref):
    # coulomb.hpp's surface_terms: uz = u(a) + beta A sum_j omega_j F(w_j), ux = sum_j omega_j u(w_j)
    # - beta A F(a), each term c (v(x) - v(xref))
    w, g = _rt_memory(m)
    xs = _np.ravel(_np.asarray(x, dtype=float))
    loaded, ba = any(v != 0 for v in g), beta * F.compliance
    with_f = ba != 0 and (tangential or loaded)
    terms = [] if tangential else [(_rt_displacement_line, a, 1.0)]
    for j in (reversed(range(len(w))) if loaded else ()):
        om = _rt_weight(g, j)
        if om == 0 or not F.has_contact(w[j]):
            continue
        if tangential:
            terms.append((_rt_displacement_line, w[j], om))
        elif with_f:
            terms.append((_rt_cumulative_force, w[j], ba * om))
    if tangential and with_f:
        terms.append((_rt_cumulative_force, a, -ba))
    r = _np.zeros(len(xs))
    for line, length, c in terms:
        r = r + c * (line(F, length, xs) - line(F, length, _np.array([float(xref)]))[0])
    return r.reshape(_np.shape(x)) if _np.ndim(x) else float(r[0])
