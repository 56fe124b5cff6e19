# The stresses from the complex potentials for exported Python modules: the NumPy port of
# stresses.hpp (the formulas, J22's total potential and the symmetry phi(conj w) = -conj(phi(w))
# that gives Phibar without a second evaluation, are stated there).


def _rt_total_potential(at_a, at_astar, f, stick):
    if f == 0:
        return at_a
    r = (1 + 1j * f) * at_a
    return r - 1j * f * at_astar if stick else r


def _rt_stresses_at(w, phi, dphi, phis, dphis, f, stick, nu, plane_strain):
    # sigma_x, sigma_z, tau_xz, von Mises along a last axis of 4
    p = _rt_total_potential(phi, phis, f, stick)
    dp = _rt_total_potential(dphi, dphis, f, stick)
    pbar = _rt_total_potential(-phi, -phis, -f, stick)
    return _rt_stresses_from(w, p, dp, pbar, nu, plane_strain)


def _rt_stresses_from(w, p, dp, pbar, nu, plane_strain):
    # from the total potential, its derivative and Phibar at w
    c1 = 2 * np.real(p)
    d1 = -2 * np.imag(w) * 1j * dp - (pbar + p)  # Phibar + Phi first: they nearly cancel (stresses.hpp)
    dr, di = np.real(d1), np.imag(d1)
    mean = (1 - 2 * nu) * c1 if plane_strain else c1
    return np.stack([c1 - dr, c1 + dr, di, np.sqrt(mean * mean + 3 * (dr * dr + di * di))], axis=-1)


def _rt_stresses_memory(w, a, m, potential, dpotential, has_contact, nu, plane_strain):
    # under a load history's memory (mechanics_numpy.py's _rt_memory): Phi = phi(a) + i S, Phibar =
    # -phi(a) + i S and Phi' = phi'(a) + i S', S = sum_j omega_j phi(w_j) over the widths with a contact
    widths, g = _rt_memory(m)
    phi, dphi = potential(a, w), dpotential(a, w)
    s, ds = 0j, 0j
    for j, length in enumerate(widths):
        om = _rt_weight(g, j)
        if om == 0 or not (length == a or has_contact(length)):
            continue
        s, ds = (s + om * phi, ds + om * dphi) if length == a else \
            (s + om * potential(length, w), ds + om * dpotential(length, w))
    return _rt_stresses_from(w, phi + 1j * s, dphi + 1j * ds, -phi + 1j * s, nu, plane_strain)
