# The 'solve' unknown of exported Python modules: the root u of the limit condition
# R(u) = K_left - K_right in its interval (lo, hi) at one contact length (theory.md §5), by Brent's
# method (scipy.optimize.brentq) to scipy's tightest tolerance (4 ulp). The interval's ends are
# often where a rounding just starts, where the closed forms divide by zero: each end steps inside
# until the residual is finite there (as runtime/limit_root.hpp does for C++).
import math as _math

import scipy.optimize as _opt


def _rt_limit_root(residual, lo, hi, a):
    if not lo < hi:
        raise ValueError(f"empty solve interval ({lo!r}, {hi!r}) for the unknown at a = {a!r}")
    flo, fhi = residual(lo), residual(hi)
    for k in range(8):
        if _math.isfinite(flo):
            break
        lo += (hi - lo) * 1e-12 * 10.0 ** k
        flo = residual(lo)
    for k in range(8):
        if _math.isfinite(fhi):
            break
        hi -= (hi - lo) * 1e-12 * 10.0 ** k
        fhi = residual(hi)
    if flo == 0:
        return lo
    if fhi == 0:
        return hi
    if not (_math.isfinite(flo) and _math.isfinite(fhi)) or (flo > 0) == (fhi > 0):
        raise ValueError(f"no root of the limit condition K_left = K_right in ({lo!r}, {hi!r}) at a = {a!r}")
    return _opt.brentq(residual, lo, hi, xtol=1e-300, rtol=4 * 2.0 ** -52, maxiter=300)
