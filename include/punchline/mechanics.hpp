// Mechanics on top of a back end's fields (theory.md §2, §6, §7): tangential traction by the
// generalized Coulomb law, surface displacements, interior stresses. Fields in the punch frame.
#pragma once

#include <ginac/ginac.h>

#include <functional>
#include <optional>

#include "punchline/errors.hpp"
#include "punchline/exact_backend.hpp"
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

class ExactMechanics {
public:
    explicit ExactMechanics(ExactBackend& b) : b_(b) {}

    GiNaC::numeric traction(const GiNaC::numeric& a, const Tangential& t, const GiNaC::numeric& x);  // q(x)
    GiNaC::numeric tforce(const GiNaC::numeric& a, const Tangential& t);                             // Q
    // Surface displacements relative to the datum xref, with the normal-tangential coupling of
    // the material pair (Dundurs' beta; 0: uncoupled): the surface under the tractions p and
    // q = f (p(a) - p(a*)) (Flamant and Cerruti superposed),
    //   uz = u(a) + beta A f (F(a) - F(a*)),    ux = f (u(a) - u(a*)) - beta A F(a),
    // u(a, x): the normal displacement of the normal problem (the gap relation, J7, inside the
    // contact; -2A int Im phi(t - i0) dt outside), F(a, x) = int p(a, t) dt left of x; `t` absent:
    // no tangential load. uz is positive into the body, ux along x.
    GiNaC::numeric uz(const GiNaC::numeric& a, const GiNaC::numeric& x, const GiNaC::numeric& xref,
                      const std::optional<Tangential>& t = std::nullopt, const GiNaC::numeric& beta = 0);
    GiNaC::numeric ux(const GiNaC::numeric& a, const std::optional<Tangential>& t, const GiNaC::numeric& x,
                      const GiNaC::numeric& xref, const GiNaC::numeric& beta);
    // The same along a line: one quadrature per gap between neighbouring points (much cheaper
    // than a point at a time from the contact edge).
    std::vector<GiNaC::numeric> uz_line(const GiNaC::numeric& a, const std::vector<GiNaC::numeric>& xs,
                                        const GiNaC::numeric& xref, const std::optional<Tangential>& t = std::nullopt,
                                        const GiNaC::numeric& beta = 0);
    std::vector<GiNaC::numeric> ux_line(const GiNaC::numeric& a, const std::optional<Tangential>& t,
                                        const std::vector<GiNaC::numeric>& xs, const GiNaC::numeric& xref,
                                        const GiNaC::numeric& beta);
    // at w = x + i z, z < 0; with t the total potential (1 + i f) phi(a) - i f phi(a*) (J22)
    StressState stress(const GiNaC::numeric& a, const std::optional<Tangential>& t, const GiNaC::numeric& x,
                       const GiNaC::numeric& z, const GiNaC::numeric& nu, Plane plane);

private:
    // u(a, x) relative to the left contact edge, at the current precision
    std::vector<GiNaC::numeric> displacement_line_once(const GiNaC::numeric& a, const std::vector<GiNaC::numeric>& xs);
    // F(len, x) = int_xL^x p(len, t) dt at each x, at the current precision
    std::vector<GiNaC::numeric> cumulative_force_once(const GiNaC::numeric& len, const std::vector<GiNaC::numeric>& xs);
    std::vector<GiNaC::numeric> relative_line(const GiNaC::numeric& a, const std::optional<Tangential>& t,
                                              const GiNaC::numeric& beta, bool tangential_component,
                                              const std::vector<GiNaC::numeric>& xs, const GiNaC::numeric& xref);
    ExactBackend& b_;
};

}  // namespace punchline
