// The generalized Coulomb law's combinations of the normal problem's fields (theory.md §6), written
// once for every number type: the exact mechanics instantiate them with GiNaC numbers, the compiled
// back end and exported C++ headers (which paste this text) with doubles and std::complex<double>.
// Standard C++ only. After tangential loading to stick length a* with friction f:
//   q = f (p(a) - p(a*)),   Q = f (P(a) - P(a*)),   Phi = (1 + i f) phi(a) - i f phi(a*)   (J22),
//   uz = u(a) + beta A f (F(a) - F(a*)),   ux = f (u(a) - u(a*)) - beta A F(a),
// u the normal problem's surface displacement, F(x) = int_xL^x p dt the force left of x and beta A
// Dundurs' coupling times the compliance. p(a*), P(a*) and phi(a*) count only where a* has a contact
// (`stick`).
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_COULOMB
#define PUNCHLINE_RUNTIME_COULOMB

namespace punchline_runtime {

// The total potential from phi at a and at a*; the same combination for the derivatives. `i` is
// the number type's imaginary unit.
template <class C, class R>
inline C total_potential(const C& at_a, const C& at_astar, const R& f, bool stick, const C& i) {
    if (f == 0) return at_a;
    C r = (R(1) + i * f) * at_a;
    if (stick) r -= i * f * at_astar;
    return r;
}

// One term of a surface displacement: c (v(len, x) - v(len, xref)), v = F (`force`) or u, len = a*
// (`at_stick`) or a.
template <class R>
struct SurfaceTerm {
    bool force, at_stick;
    R c;
};

// The terms of uz (`tangential`: of ux) that do not vanish, into out[0..3]; how many. `stick`: a*
// has a contact and f != 0.
template <class R>
inline int surface_terms(const R& f, const R& beta_A, bool tangential, bool stick, SurfaceTerm<R>* out) {
    const bool with_F = beta_A != 0 && (tangential || f != 0);
    int n = 0;
    if (!tangential || f != 0) out[n++] = {false, false, tangential ? f : R(1)};
    if (tangential && stick) out[n++] = {false, true, R(-f)};
    if (with_F) out[n++] = {true, false, tangential ? R(-beta_A) : R(beta_A * f)};
    if (!tangential && with_F && stick) out[n++] = {true, true, R(-(beta_A * f))};
    return n;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_COULOMB
