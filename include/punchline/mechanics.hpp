// Mechanics on top of a back end's fields (theory.md §2, §6, §7): tangential traction by the
// generalized Coulomb law, surface displacements, interior stresses. Fields in the punch frame.
#pragma once

#include <ginac/ginac.h>

#include <functional>
#include <optional>

#include "punchline/errors.hpp"
#include "punchline/exact_backend.hpp"
#include "punchline/friction.hpp"
#include "punchline/special.hpp"

namespace punchline {

enum class Plane { strain, stress };

// Complex conjugate of a GiNaC number (numeric::conjugate() returns an ex).
inline GiNaC::numeric conj(const GiNaC::numeric& z) {
    return z.real() - GiNaC::ex_to<GiNaC::numeric>(GiNaC::I) * z.imag();
}

struct StressState {
    GiNaC::numeric sigma_x, sigma_z, tau_xz, von_mises;
};

// theory.md §7, with phibar(w) = conj(phi(conj w)):
//   c1 = (sx + sz)/2 = phi + conj(phi),   d1 = (sz - sx)/2 + i txz = (conj(w) - w) phi'(w) - phibar(w) - phi(w)
//   von Mises^2 = c1^2 + 3|d1|^2 (plane stress), (1 - 2 nu)^2 c1^2 + 3|d1|^2 (plane strain)
StressState stresses_from_potential(const GiNaC::numeric& w, const GiNaC::numeric& phi, const GiNaC::numeric& dphi,
                                    const GiNaC::numeric& phibar, const GiNaC::numeric& nu, Plane plane);

// Tangential loading after normal loading to contact length a: stick zone of length astar with
// the alignment of the contact, friction coefficient f.
struct Tangential {
    GiNaC::numeric astar, f;
};
// Throws UsageError unless 0 <= astar <= a and f >= 0 (every back end checks through it).
void check_tangential(const GiNaC::numeric& a, const Tangential& t);

// The memory of monotonic loading (check_tangential first).
FrictionMemory<GiNaC::numeric> monotonic_memory(const GiNaC::numeric& a, const Tangential& t);
// The same memory in doubles, for the compiled back end.
FrictionMemory<double> in_doubles(const FrictionMemory<GiNaC::numeric>& m);

class ExactMechanics {
public:
    using Memory = FrictionMemory<GiNaC::numeric>;
    explicit ExactMechanics(ExactBackend& b) : b_(b) {}

    // Under a load history's memory (friction.hpp); a contact of length a for the normal part.
    GiNaC::numeric traction(const Memory& m, const GiNaC::numeric& x);  // q(x)
    GiNaC::numeric tforce(const Memory& m);                             // Q
    // Surface displacements relative to the datum xref, with the normal-tangential coupling of
    // the material pair (Dundurs' beta; 0: uncoupled), the surface under the tractions p and q
    // (Flamant and Cerruti superposed, runtime/coulomb.hpp's terms):
    //   uz = u(a) + beta A sum_j omega_j F(w_j),    ux = sum_j omega_j u(w_j) - beta A F(a),
    // u(a, x): the normal displacement of the normal problem (the gap relation, J7, inside the
    // contact; -2A int Im phi(t - i0) dt outside), F(a, x) = int p(a, t) dt left of x. uz is
    // positive into the body, ux along x. One quadrature per gap between neighbouring points
    // (much cheaper than a point at a time from the contact edge).
    std::vector<GiNaC::numeric> uz_line(const GiNaC::numeric& a, const Memory& m, const std::vector<GiNaC::numeric>& xs,
                                        const GiNaC::numeric& xref, const GiNaC::numeric& beta);
    std::vector<GiNaC::numeric> ux_line(const GiNaC::numeric& a, const Memory& m, const std::vector<GiNaC::numeric>& xs,
                                        const GiNaC::numeric& xref, const GiNaC::numeric& beta);
    // at w = x + i z, z < 0; the total potential phi(a) + i sum_j omega_j phi(w_j) (J22)
    StressState stress(const GiNaC::numeric& a, const Memory& m, const GiNaC::numeric& x, const GiNaC::numeric& z,
                       const GiNaC::numeric& nu, Plane plane);

    // The same after monotonic loading (`t` absent: no tangential load).
    GiNaC::numeric traction(const GiNaC::numeric& a, const Tangential& t, const GiNaC::numeric& x) {
        return traction(monotonic_memory(a, t), x);
    }
    GiNaC::numeric tforce(const GiNaC::numeric& a, const Tangential& t) { return tforce(monotonic_memory(a, t)); }
    // (uz and ux alike: the contact, the tangential state, the points, the datum, the coupling)
    std::vector<GiNaC::numeric> uz_line(const GiNaC::numeric& a, const std::optional<Tangential>& t,
                                        const std::vector<GiNaC::numeric>& xs, const GiNaC::numeric& xref,
                                        const GiNaC::numeric& beta = 0) {
        return uz_line(a, memory(a, t), xs, xref, beta);
    }
    std::vector<GiNaC::numeric> ux_line(const GiNaC::numeric& a, const std::optional<Tangential>& t,
                                        const std::vector<GiNaC::numeric>& xs, const GiNaC::numeric& xref,
                                        const GiNaC::numeric& beta = 0) {
        return ux_line(a, memory(a, t), xs, xref, beta);
    }
    GiNaC::numeric uz(const GiNaC::numeric& a, const std::optional<Tangential>& t, const GiNaC::numeric& x,
                      const GiNaC::numeric& xref, const GiNaC::numeric& beta = 0) {
        return uz_line(a, t, {x}, xref, beta)[0];
    }
    GiNaC::numeric ux(const GiNaC::numeric& a, const std::optional<Tangential>& t, const GiNaC::numeric& x,
                      const GiNaC::numeric& xref, const GiNaC::numeric& beta = 0) {
        return ux_line(a, t, {x}, xref, beta)[0];
    }
    StressState stress(const GiNaC::numeric& a, const std::optional<Tangential>& t, const GiNaC::numeric& x,
                       const GiNaC::numeric& z, const GiNaC::numeric& nu, Plane plane) {
        return stress(a, memory(a, t), x, z, nu, plane);
    }

private:
    static Memory memory(const GiNaC::numeric& a, const std::optional<Tangential>& t) {
        return t ? monotonic_memory(a, *t) : Memory{};
    }
    // u(a, x) relative to the left contact edge, at the current precision
    std::vector<GiNaC::numeric> displacement_line_once(const GiNaC::numeric& a, const std::vector<GiNaC::numeric>& xs);
    // F(len, x) = int_xL^x p(len, t) dt at each x, at the current precision
    std::vector<GiNaC::numeric> cumulative_force_once(const GiNaC::numeric& len, const std::vector<GiNaC::numeric>& xs);
    std::vector<GiNaC::numeric> relative_line(const GiNaC::numeric& a, const Memory& m, const GiNaC::numeric& beta,
                                              bool tangential_component, const std::vector<GiNaC::numeric>& xs,
                                              const GiNaC::numeric& xref);
    ExactBackend& b_;
};

}  // namespace punchline
