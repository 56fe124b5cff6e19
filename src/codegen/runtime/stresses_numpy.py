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
    c1 = 2 * np.real(p)
    d1 = -2 * np.imag(w) * 1j * dp - (pbar + p)  # Phibar + Phi first: they nearly cancel (stresses.hpp)
    dr, di = np.real(d1), np.imag(d1)
    mean = (1 - 2 * nu) * c1 if plane_strain else c1
    return np.stack([c1 - dr, c1 + dr, di, np.sqrt(mean * mean + 3 * (dr * dr + di * di))], axis=-1)
