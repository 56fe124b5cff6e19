// The `exact` back end: evaluates a Derivation's closed forms with GiNaC/CLN at any precision.
// It is the accuracy reference the other back ends are measured against.
#pragma once

#include <ginac/ginac.h>

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "punchline/derivation.hpp"

namespace punchline {

// Parameter values by name; "a" (contact length) may be among them.
using ValueMap = std::map<std::string, GiNaC::numeric>;

class ExactBackend {
public:
    // `digits`: significant digits wanted; the work is done with guard digits on top.
    ExactBackend(Derivation& d, const ValueMap& values, int digits);

    // Fields in the punch's own frame. Those taking a point use values["a"].
    GiNaC::numeric dforce(const GiNaC::numeric& s);
    GiNaC::numeric force(const GiNaC::numeric& a);
    std::pair<GiNaC::numeric, GiNaC::numeric> edge_factors(const GiNaC::numeric& a);
    GiNaC::numeric pressure(const GiNaC::numeric& x);                            // 0 outside the contact
    GiNaC::numeric potential(const GiNaC::numeric& x, const GiNaC::numeric& z);  // complex, z < 0
    GiNaC::numeric dpotential(const GiNaC::numeric& x, const GiNaC::numeric& z);

    // The same at an explicit contact length; potentials at any complex w (punch frame) off the
    // contact segment, including the upper half plane and the real axis outside the contact.
    GiNaC::numeric pressure_at(const GiNaC::numeric& a, const GiNaC::numeric& x);
    GiNaC::numeric potential_at(const GiNaC::numeric& a, const GiNaC::numeric& w);
    GiNaC::numeric dpotential_at(const GiNaC::numeric& a, const GiNaC::numeric& w);
    // The profile z(x) at contact length a, in the punch frame, up to a constant (any x).
    GiNaC::numeric gap_at(const GiNaC::numeric& a, const GiNaC::numeric& x);
    GiNaC::numeric compliance();

    // f() at the current precision, then with 20, 40, ... more digits until its printed digits
    // stop changing. Fields are returned this way; compositions of fields use it again.
    GiNaC::numeric converged(const std::function<GiNaC::numeric()>& f);
    // `scale` (filled by f, one entry per value): the size of the terms a value is a difference of.
    std::vector<GiNaC::numeric> converged_all(const std::function<std::vector<GiNaC::numeric>()>& f,
                                              const std::vector<GiNaC::numeric>* scale = nullptr);

    // Unconverged single evaluations at the current precision, for compositions that converge as a whole.
    GiNaC::numeric potential_once(const GiNaC::numeric& a, const GiNaC::numeric& w) {
        return potential_field(FieldKind::potential, a, w);
    }
    GiNaC::numeric dpotential_once(const GiNaC::numeric& a, const GiNaC::numeric& w) {
        return potential_field(FieldKind::dpotential, a, w);
    }
    GiNaC::numeric pressure_once(const GiNaC::numeric& a, const GiNaC::numeric& x);
    GiNaC::numeric gap_once(const GiNaC::numeric& a, const GiNaC::numeric& x);
    GiNaC::numeric force_once(const GiNaC::numeric& a);
    GiNaC::numeric dforce_once(const GiNaC::numeric& s);

    // The `solve` unknown at contact length a (root of K_left = K_right in its interval).
    GiNaC::numeric unknown(const GiNaC::numeric& a);
    // Left contact edge x0 in the punch frame at contact length a.
    GiNaC::numeric frame_x0(const GiNaC::numeric& a);

    // Throws AdmissibilityError if p'(s) < 0 somewhere on (0, a) (sampled at `samples` points),
    // if a parameter is non-physical, or if 'edges smooth smooth' cannot hold at a.
    void check_admissible(const GiNaC::numeric& a, int samples = 24);

    // Points of the contact at length a (punch frame) where the pressure has a kink: where a term
    // of the gap switches on (a rounding starts), for quadratures over the contact.
    std::vector<GiNaC::numeric> pressure_kinks(const GiNaC::numeric& a);
    // Contact lengths in (0, a) where a term of p'(s) switches on: kinks for quadrature over s.
    std::vector<GiNaC::numeric> dforce_breakpoints(const GiNaC::numeric& a, int samples = 64);
    // the solve interval is not empty at a (wider than margin * a: where it opens, the unknown
    // cannot be resolved at the working precision within a few ulps of a)
    bool solvable(const GiNaC::numeric& a, const GiNaC::numeric& margin = 0);
    // whether a contact of this length exists (a stick zone shorter than where a 'solve' profile's
    // contacts begin has none: its pressure, force and displacements are 0, full slip)
    bool has_contact(const GiNaC::numeric& len) { return len.is_positive() && solvable(len); }

    const GiNaC::numeric& contact_length() const;
    Derivation& derivation() { return d_; }
    int digits() const { return digits_; }

    std::pair<GiNaC::numeric, GiNaC::numeric> edge_factors_once(const GiNaC::numeric& a);

private:
    GiNaC::exmap at(const GiNaC::numeric& a);  // parameter values, a, and the unknown at a
    GiNaC::numeric sum(const GatedSum& g, const GiNaC::exmap& m, GiNaC::numeric* magnitude = nullptr);
    GiNaC::numeric evaluate(const GiNaC::ex& e, const GiNaC::exmap& m, const char* what);
    void check_constraints(const GiNaC::exmap& m);
    void check_limit_conditions(const GiNaC::exmap& m, const GiNaC::numeric& a);
    void check_formula_terms(const GiNaC::exmap& m, const GiNaC::numeric& a);
    GiNaC::numeric potential_field(FieldKind k, const GiNaC::numeric& a, const GiNaC::numeric& w);

    Derivation& d_;
    GiNaC::exmap params_;
    std::optional<GiNaC::numeric> a_;
    int digits_;
    std::map<std::pair<GiNaC::numeric, long>, GiNaC::numeric, std::less<>> roots_;  // by (a, Digits)
    // a 'solve' profile's dP/du, dR/da, dR/du at a = s (the implicit part of p'(s)), built once
    std::vector<GatedSum> implicit_dforce_;
};

}  // namespace punchline
