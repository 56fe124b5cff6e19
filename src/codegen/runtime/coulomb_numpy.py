# The generalized Coulomb law's memory for exported Python modules: the NumPy port of coulomb.hpp
# (the mathematics is stated there). Pasted before stresses_numpy.py and mechanics_numpy.py.


# A load history's state of friction (coulomb.hpp): a dict of 'widths' w_0 < ... < w_n and
# 'coefficients' g_0 .. g_n-1 (as punchline's History.memory gives it), or a pair (widths, coefficients).
def _rt_memory(m):
    w, g = (m["widths"], m["coefficients"]) if isinstance(m, dict) else m
    w, g = [float(v) for v in w], [float(v) for v in g]
    if len(w) != len(g) + 1 or (w and not w[0] >= 0) or any(not w[k] < w[k + 1] for k in range(len(g))):
        raise ValueError("a memory: widths increasing from 0, one coefficient fewer than widths")
    return w, g


def _rt_weight(g, j):
    # omega_j = g_j-1 - g_j, g_-1 = g_n = 0: the weight of width w_j
    return (g[j - 1] if j > 0 else 0.0) - (g[j] if j < len(g) else 0.0)
