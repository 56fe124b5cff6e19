// Interior stresses from the complex potentials (theory.md §7, Muskhelishvili's form), written once for
// every number type: the exact mechanics instantiate it with GiNaC numbers, the compiled back end
// and exported C++ headers (which paste this text) with std::complex<double>. Standard C++ only;
// the number type's real(), imag() and sqrt() are found by argument-dependent lookup (GiNaC's and
// std's), doubles' from <cmath>; `i` is the complex type's imaginary unit.
//
// With Phi the total potential, Phi' its derivative and Phibar(w) = conj(Phi(conj w)):
//   c1 = (sx + sz)/2 = Phi + conj(Phi) = 2 Re Phi,
//   d1 = (sz - sx)/2 + i txz = (conj(w) - w) Phi'(w) - Phibar(w) - Phi(w), conj(w) - w = -2 i Im w
//   von Mises^2 = c1^2 + 3 |d1|^2 (plane stress), (1 - 2 nu)^2 c1^2 + 3 |d1|^2 (plane strain)
// Under tangential load Phi is the total potential of runtime/coulomb.hpp (J22).
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_STRESSES
#define PUNCHLINE_RUNTIME_STRESSES

#include <cmath>

namespace punchline_runtime {

// sigma_x, sigma_z, tau_xz, von Mises into out[0..3]
template <class C, class R>
inline void stresses_from_potentials(const C& w, const C& phi, const C& dphi, const C& phibar, const R& nu,
                                     bool plane_strain, const C& i, R* out) {
    using std::sqrt;
    const R c1 = 2 * real(phi);
    // Phibar + Phi first: they nearly cancel (0 under normal load), and just below the surface beside
    // the contact |Phi| can be 1e6 times the stresses; added one at a time to the small first
    // term, its digits were rounded away (tau_xz 1e-3 wrong at 80 a, z = -1e-4)
    const C d1 = -2 * imag(w) * i * dphi - (phibar + phi);
    const R dr = real(d1), di = imag(d1);
    const R mean = plane_strain ? (1 - 2 * nu) * c1 : c1;
    out[0] = c1 - dr;
    out[1] = c1 + dr;
    out[2] = di;
    out[3] = sqrt(mean * mean + 3 * (dr * dr + di * di));
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_STRESSES
