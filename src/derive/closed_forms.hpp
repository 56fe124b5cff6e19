// Closed forms of one component in its native alignment (square edge at xi = 0, smooth at xi = a),
// before mirroring, regularisation and its coefficient. One function per field.
#pragma once

#include <optional>

#include "punchline/derivation.hpp"

namespace punchline::detail {

struct LocalFrame {
    const GiNaC::symbol &a, &s, &x, &w;
    GiNaC::ex A;
};

GiNaC::ex native_gate(const Component& c, const GiNaC::ex& v);  // active where > 0
GiNaC::ex native_force(const Component& c, const LocalFrame& f);
GiNaC::ex native_edge_left(const Component& c, const LocalFrame& f);  // throws AdmissibilityError if unbounded
GiNaC::ex native_edge_right(const Component& c, const LocalFrame& f);
GiNaC::ex native_pressure(const Component& c, const LocalFrame& f);
GiNaC::ex native_potential(const Component& c, const LocalFrame& f);
// J10's Abel inversion p'(s) (gate s - b); nullopt where the gap moves with a (no such density).
std::optional<GiNaC::ex> native_abel(const Component& c, const LocalFrame& f);

// dP/da of a piece whose flat-punch start b, slope coefficients q and coefficient move with a
// (the growth density of moving profiles), term by term from the master integrals' own
// derivatives rather than by differentiating their closed forms, whose 1/sqrt(1 - b/a) terms
// cancel as b -> a. `corrected`: the placement adds the flat punch -pi sqrt(a) K0 that cancels
// this piece's square-side edge factor (its force is then part of P).
GiNaC::ex piece_growth_density(const Component& c, const LocalFrame& f, bool corrected);

// A piece's gap int_b^xi q(t) dt, and its slope q(t).
GiNaC::ex piece_gap(const Component& c, const GiNaC::ex& xi);
GiNaC::ex piece_slope(const Component& c, const GiNaC::ex& t);

// The component's own gap z(xi) at the point xi (any real xi), gated where it is piecewise.
GatedTerm native_gap(const Component& c, const LocalFrame& f, const GiNaC::ex& xi);

// The flat punch with two square edges on (0, a) carrying force F (theory.md §1).
GiNaC::ex flat_pressure(const GiNaC::ex& F, const LocalFrame& f);
GiNaC::ex flat_potential(const GiNaC::ex& F, const LocalFrame& f);
GiNaC::ex flat_edge(const GiNaC::ex& F, const LocalFrame& f);

}  // namespace punchline::detail
