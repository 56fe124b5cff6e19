// The generalized Coulomb law's combinations of the normal problem's fields (theory.md §6), written
// once for every number type: the exact mechanics instantiate them with GiNaC numbers, the compiled
// back end and exported C++ headers (which paste this text) with doubles and std::complex<double>.
// Standard C++ only.
//
// After any load history the tangential traction is a sum of normal solutions at other contact
// lengths, its memory: the flat punches of widths in (w_k, w_k+1] carry the coefficient g_k
// (|g_k| <= f), and with omega_j = g_j-1 - g_j (g_-1 = g_n = 0) the weight of width w_j,
//   q = sum_k g_k (p(w_k+1) - p(w_k)) = sum_j omega_j p(w_j),   Q = sum_j omega_j P(w_j),
//   Phi = phi(a) + i sum_j omega_j phi(w_j)   (J22),
//   uz = u(a) + beta A sum_j omega_j F(w_j),   ux = sum_j omega_j u(w_j) - beta A F(a),
// u the normal problem's surface displacement, F(x) = int_xL^x p dt the force left of x and beta A
// Dundurs' coupling times the compliance. A width without a contact (below a 'solve' profile's
// first contact) carries nothing. Monotonic loading to stick length a* with friction f is the
// memory of one piece: widths {a*, a}, coefficient {f}.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_COULOMB
#define PUNCHLINE_RUNTIME_COULOMB

#include <cstddef>
#include <vector>

namespace punchline_runtime {

// A memory as the fields read it: pieces + 1 increasing widths and pieces coefficients, not owned.
template <class R>
struct Memory {
    const R* width = nullptr;
    const R* g = nullptr;
    std::size_t pieces = 0;
    // whether any coefficient is not 0 (else no tangential load)
    bool loaded() const {
        for (std::size_t k = 0; k < pieces; ++k)
            if (g[k] != 0) return true;
        return false;
    }
    R weight(std::size_t j) const { return j == pieces ? g[j - 1] : j == 0 ? R(-g[0]) : R(g[j - 1] - g[j]); }
};

// The view of an owning record's widths and coefficients (vectors, or anything with data() and size()).
template <class V>
inline Memory<typename V::value_type> memory_of(const V& width, const V& g) {
    return {width.data(), g.data(), g.size()};
}

// The total potential Phi at one point from phi at a and at the memory's widths, `at(j)` = phi(w_j)
// (called only for the widths with a contact, `contact(j)`), and the same combination for the
// derivatives. `sign` -1: the total of -phi with the memory's coefficients negated (Phibar from the
// symmetry of real densities). `i` is the number type's imaginary unit.
template <class C, class R, class At, class Contact>
inline C total_potential(const C& at_a, const R& a, const Memory<R>& m, const At& at, const Contact& contact,
                         const C& i, int sign = 1) {
    auto value = [&](const C& v) { return sign > 0 ? v : C(-v); };
    if (!m.loaded()) return value(at_a);
    std::size_t top = m.pieces;  // the widest width, folded into phi(a)'s factor when it is a
    const bool at_contact = m.width[top] == a;
    const R g_top = sign > 0 ? m.g[top - 1] : R(-m.g[top - 1]);
    C r = at_contact ? C((R(1) + i * g_top) * value(at_a)) : value(at_a);
    // r -= i (-omega_j) phi(w_j): the negation is exact, so each difference is the one written
    for (std::size_t j = at_contact ? top : top + 1; j-- > 0;) {
        if (!contact(j)) continue;
        const R w = m.weight(j), rise = sign > 0 ? R(-w) : w;
        r -= i * rise * value(at(j));
    }
    return r;
}

// One term of a surface displacement: c (v(len, x) - v(len, xref)), v = F (`force`) or u.
template <class R>
struct SurfaceTerm {
    bool force;
    R len, c;
};

// The terms of uz (`tangential`: of ux) that do not vanish, widest first; `contact(len)`: a contact
// of that length exists.
template <class R, class Contact>
inline std::vector<SurfaceTerm<R>> surface_terms(const R& a, const Memory<R>& m, const R& beta_A, bool tangential,
                                                 const Contact& contact) {
    std::vector<SurfaceTerm<R>> out;
    const bool loaded = m.loaded(), with_F = beta_A != 0 && (tangential || loaded);
    if (!tangential) out.push_back({false, a, R(1)});
    for (std::size_t j = m.pieces + 1; loaded && j-- > 0;) {
        const R w = m.weight(j);
        if (w == 0 || !contact(m.width[j])) continue;
        if (tangential) out.push_back({false, m.width[j], w});
        else if (with_F) out.push_back({true, m.width[j], R(beta_A * w)});
    }
    if (tangential && with_F) out.push_back({true, a, R(-beta_A)});
    return out;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_COULOMB
