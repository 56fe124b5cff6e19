# Runtime of closed forms exported by punchline: the NumPy counterpart of cauchy_double.hpp (the
# Cauchy integrals of polynomial profile pieces, theory.md §3, with the same branch and cancellation
# handling) and 2F1: scipy.special for real z <= 1, mpmath elsewhere (scipy's complex 2F1 loses up to
# all digits near |z| = 1, which is where the potentials of power laws need it). Vectorised over the
# point z or x; b and a are numbers.
#   _rt_cauchy(q, b, a, z)    = int_b^a sqrt(t/(a-t)) q(t)/(t - z) dt,  q(t) = sum_k q[k] t^k
#   _rt_dcauchy(q, b, a, z)   = d/dz of the above
#   _rt_cauchy_pv(q, b, a, x) = principal value on the contact, 0 < x < a
import mpmath as _mp
import numpy as np
import scipy.special as _sp


def _rt_wallis(mmax, b, v):
    s2 = b / v
    sn, cs = np.sqrt(s2), np.sqrt(1 - s2)
    W = [np.arccos(sn)]
    sp = sn
    for m in range(1, mmax + 1):
        W.append((2.0 * m - 1) / (2.0 * m) * W[-1] + sp * cs / (2 * m))
        sp *= s2
    return W


def _rt_moments(b, a, jmax):
    W = _rt_wallis(jmax + 1, b, a)
    return [2 * a ** (j + 1) * W[j + 1] for j in range(jmax + 1)]


def _rt_real_first(real, complex_, x):
    # real(x), and complex_ (real values from complex arithmetic) where a real function of real()
    # left its domain (NaN): one pass over the values to find out whether there is such a point
    x = np.asarray(x, dtype=float)
    v = np.array(real(x), dtype=float)
    if np.isnan(np.sum(v)):
        bad = np.isnan(v)
        v[bad] = complex_(x[bad])
    return v


_RT_FAR_FIELD = 1e30  # growth_double.hpp's far_field: beyond this many a the potentials are scaled


def _rt_far_scaled(u, a):
    # a local point u beyond _RT_FAR_FIELD a taken that far out in its direction, and the factor
    # |u1 / u| its potential is scaled by (its derivative by the square)
    u = np.asarray(u, dtype=complex)
    r, far = np.abs(u), _RT_FAR_FIELD * a
    s = np.where(r > far, far / np.where(r > 0, r, 1.0), 1.0)
    return u * s, s


def _rt_horner(q, x):
    # sum_k q[k] x^k for numbers q: a number if q has one item (or none), no pass for it
    r = 0.0
    for k in range(len(q) - 1, -1, -1):
        r = r * x + q[k] if k < len(q) - 1 else q[k]
    return r


def _rt_poly(q, z, derivative):
    # q(z) or q'(z) as an array of z's shape
    r = _rt_horner([k * q[k] for k in range(1, len(q))] if derivative else q, z)
    return r if np.shape(r) == np.shape(z) else np.zeros_like(z) + r


def _rt_polynomial_part(q, N, z, derivative):
    r = np.zeros_like(z)
    for k in range(1, len(q)):
        for j in range(k):
            e = k - 1 - j
            if not derivative:
                r = r + q[k] * z ** e * N[j]
            elif e > 0:
                r = r + q[k] * e * z ** (e - 1) * N[j]
    return r


def _rt_m0_excess(b, a, z):
    # M_0(z) - 2 acos sqrt(b/a), written so that its only cut is [b, a]
    if b == 0:
        return np.where(np.abs(z) < a, -np.pi * np.sqrt(z) / np.sqrt(z - a), -np.pi / np.sqrt(1.0 - a / z))
    S = np.sqrt(z / (a - z))
    return 2.0 * S * np.arctanh(S / np.sqrt(b / (a - b)))


def _rt_far_series(q, b, a, z, order):
    # |z| > 3a: -sum_j mu_j / z^(j+1) (order 0) or its derivative (order 1), in powers of 1/z as
    # cauchy.hpp has it: they underflow to 0 far out, where powers of z would overflow to NaN
    jmax = 200
    N = _rt_moments(b, a, jmax + len(q))
    total = np.zeros_like(z)
    inv = 1.0 / z
    zp = inv ** (order + 1)
    small = 0
    for j in range(jmax + 1):
        mu = sum(q[k] * N[j + k] for k in range(len(q)))
        term = (-mu if order == 0 else (j + 1) * mu) * zp
        total = total + term
        if np.all(np.abs(term) <= 1e-18 * np.abs(total)):
            small += 1
            if small >= 2:
                break
        else:
            small = 0
        zp = zp * inv
    return total


def _rt_near_far(q, b, a, z, order, near):
    z = np.asarray(z, dtype=complex)
    out = np.empty_like(z)
    far = np.abs(z) > 3 * a
    if np.any(far):
        out[far] = _rt_far_series(q, b, a, z[far], order)
    if not np.all(far):
        out[~far] = near(z[~far])
    return out


def _rt_cauchy(q, b, a, z):
    def near(z):
        qz = _rt_poly(q, z, False)
        m0 = 2 * np.arccos(np.sqrt(b / a)) + _rt_m0_excess(b, a, z)
        r = _rt_polynomial_part(q, _rt_moments(b, a, len(q)), z, False)
        return r + np.where(qz != 0, qz * m0, 0)
    return _rt_near_far(q, b, a, z, 0, near)


def _rt_dcauchy(q, b, a, z):
    def near(z):
        E = _rt_m0_excess(b, a, z)
        r = _rt_polynomial_part(q, _rt_moments(b, a, len(q)), z, True)
        r = r + _rt_poly(q, z, True) * (2 * np.arccos(np.sqrt(b / a)) + E)
        dm0 = a * E / (2.0 * z * (a - z))
        if b != 0:
            dm0 = dm0 + np.sqrt(b * (a - b)) / ((a - z) * (b - z))
        qz = _rt_poly(q, z, False)
        return r + np.where(qz != 0, qz * dm0, 0)
    return _rt_near_far(q, b, a, z, 1, near)


def _rt_cauchy_pv_real(q, b, a, x):
    # x: floats; everything here is real. Few passes over the points: a polynomial of degree 0
    # stays a number, and the exceptional points (x = b, q(x) = 0 where a factor is infinite) are
    # looked for only when the sum of the values is not finite
    shape = np.shape(x)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    # the polynomial part sum_e c_e x^e, c_e = sum_{k>e} q_k N_{k-1-e}, by Horner
    N = _rt_moments(b, a, len(q))
    c = [sum(q[k] * N[k - 1 - e] for k in range(e + 1, len(q))) for e in range(len(q) - 1)]
    r = _rt_horner(c, x)
    qx = _rt_horner(q, x)
    re_m0 = 2 * np.arccos(np.sqrt(b / a))
    if b == 0:
        value = r + qx * re_m0
        return (value + np.zeros_like(x)).reshape(shape)
    # Re M_0 = re_m0 + 2 S atanh(min(S/rr, rr/S)), S = sqrt(x/(a - x)), rr = sqrt(b/(a - b))
    S, rr = np.sqrt(x / (a - x)), np.sqrt(b / (a - b))
    t = np.arctanh(np.minimum(S * (1 / rr), rr / S))
    t *= S
    t *= 2.0
    t += re_m0
    t *= qx
    t += r
    if np.isfinite(np.sum(t)):
        return t.reshape(shape)
    r, qx = r + np.zeros_like(x), qx + np.zeros_like(x)
    t = np.where(qx == 0, r, t)
    at = np.minimum(S * (1 / rr), rr / S) >= 1
    if np.any(at):
        # x = b to rounding: (x - b) log|x - b| -> 0 when q(b) = 0 (a smooth profile), a true
        # logarithmic singularity otherwise (a kink of the profile at b)
        xb, qb = x[at], qx[at]
        size = sum(np.abs(q[k] * xb ** k) for k in range(len(q)))
        t[at] = np.where(np.abs(qb) <= 1e-12 * size, r[at] + qb * re_m0, np.copysign(np.inf, qb))
    return t.reshape(shape)


def _rt_cauchy_pv(q, b, a, x):
    return _rt_cauchy_pv_real(q, b, a, np.real(np.asarray(x, dtype=complex))) + 0j


def _rt_hyp2f1_real(a, b, c, z):
    # 2F1 where the field is real: NaN where it is not (the complex printing's turn)
    v = _rt_hyp2f1(a, b, c, z)
    return np.where(np.imag(v) == 0, np.real(v), np.nan)


def _rt_hyp2f1(a, b, c, z):
    a, b, c = float(np.real(a)), float(np.real(b)), float(np.real(c))
    z = np.asarray(z, dtype=complex)
    real = (z.imag == 0) & (z.real <= 1)
    out = np.where(real, _sp.hyp2f1(a, b, c, z.real) + 0j, 0j)
    if not np.all(real):
        with _mp.workdps(30):
            out[~real] = [complex(_mp.hyp2f1(a, b, c, _mp.mpc(v.real, v.imag))) for v in np.ravel(z[~real])]
    return out
