// Stage 2 record: the closed forms of one profile, derived with GiNaC.
//
// Every field is a sum of gated terms: a term contributes `value` where `gate` > 0 (a rounding
// that starts at xi = b contributes only once the contact reaches it, gate = a - b). Fields are in
// the local frame (contact 0 < xi < a): symbols x (real point), w (complex point), s (flat-punch
// width). Derivation is pure: no I/O and no floating-point numbers; fields are derived on first use,
// so a job that needs the pressure never derives the potential.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "punchline/profile.hpp"

namespace punchline {

struct GatedTerm {
    GiNaC::ex gate;  // the term is active where gate > 0
    GiNaC::ex value;
};
using GatedSum = std::vector<GatedTerm>;

enum class FieldKind {
    dforce,      // p'(s): density of flat punches on the contact intervals of width s
    force,       // P(a)
    pressure,    // p(a, x)
    edge_left,   // K0(a) = lim sqrt(xi) p at xi -> 0
    edge_right,  // Ka(a) = lim sqrt(a - xi) p at xi -> a
    potential,   // phi(a, w)
    dpotential,  // d phi / dw
    residual,    // K_left - K_right before regularisation: must vanish for 'edges smooth smooth'
    gap,         // z(x), the profile itself (up to a constant), for displacements and separation
};
const char* field_name(FieldKind k);

// A gated sum as people read it (derive, the LaTeX export; kernels and the JSON export keep the
// derived form): the terms of one gate summed, with the gate's positive factor dropped; inverse
// trigonometric functions of exact constants as multiples of pi (acos(sqrt(2)/2) = pi/4); positive
// constant roots moved into the square root they multiply; of each term the shortest of its form,
// its expansion with common factors collected, and its normal form. Every step is an identity
// (tests/derive/test_readable.cpp compares the values).
GatedSum readable(const GatedSum& g);

// A condition on parameter values that makes the profile physical (checked before evaluation).
struct Constraint {
    GiNaC::ex value;  // must be > 0 (strict) or >= 0
    bool strict;
    std::string message;  // names the parameter, e.g. "hertz(R): R must be > 0"
};

// One primitive of the gap with its coefficient, as the derivation stage sees it. Formula terms
// (gap terms in xi without a primitive) are recognised as pieces (polynomials) and power laws
// (C xi^alpha) where they are one; the rest of them is one `general` component, integrated.
struct Component {
    enum class Kind { piece, power_hyp, sympower_hyp, flat, general } kind;
    GiNaC::ex coeff;  // scalar multiple from the gap expression
    bool mirrored = false;
    // piece: slope z'(xi) = H(xi - b) q(xi) on the contact; general: z' = 0 for xi < b (b = 0:
    // not known), so that its fields switch on at a = b as a piece's do, and the growth knows it
    GiNaC::ex b = 0;
    GiNaC::lst q;  // piece: coefficients of q in powers of xi
    // piece: whether z'(xi) = q(xi) holds on the whole line (hertz, integer powers), so that the
    // punch beyond the contact edges continues the polynomial, not H(xi - b) q(xi) (separation)
    bool whole_line = false;
    GiNaC::ex alpha, C;  // power laws with non-integer exponent (Gamma / 2F1 closed forms)
    GiNaC::ex F;         // flat punch force
    GiNaC::ex z, xi;     // general: the formula z(xi) in the profile's symbol xi (no closed form)
    std::string origin;  // the primitive as written, for messages and `derive`
    std::string route;   // formula terms: how they are evaluated, for `derive`
};

// How the fields of the gap's components are derived: by their closed forms (formula terms that
// have none integrated from their slope), or every component but the flat punches integrated from
// its slope (the quadrature backend: an evaluation independent of the closed forms).
enum class Routes { closed_forms, quadrature };

class Derivation {
public:
    // `values`: parameter values (defaults and --set overrides). Only structural parameters (the
    // exponent of a power law, which selects the closed form) are fixed from them; all others stay
    // symbolic. Throws ProfileError for a gap that is not a combination of primitives.
    Derivation(const Profile& profile, const std::map<std::string, GiNaC::numeric>& values,
               Routes routes = Routes::closed_forms);
    Routes routes() const { return routes_; }

    const GatedSum& field(FieldKind k);
    bool derived(FieldKind k) const { return cache_.count(k) != 0; }

    // d/dv of a field, term by term (for dP/da and the implicit derivative through the unknown).
    GatedSum partial(FieldKind k, const GiNaC::symbol& v);

    // p'(s) equals J10's Abel inversion when the local gap does not move with a (edge-aligned
    // profiles); otherwise it is dP/da at a = s, the growth density of the contact.
    bool abel_dforce() const { return abel_; }
    // Whether the punch keeps its shape as the contact grows: the slope of the gap in the punch
    // frame (x = x_punch - x0(a)), piece boundaries included, does not depend on a. Then the
    // contact grows through nested flat punches, p(a, x) = int p'(s) p_flat(s, x) ds (theory.md §2).
    // False for a 'solve' profile (the unknown moves with a and is not symbolic in it).
    bool punch_fixed_in_frame();
    // The growth route's data (theory.md §2), symbolic in the parameters. frame slope: dx0/da when the
    // punch keeps its shape and x0 is linear in a (the contact [x0(s), x0(s) + s] then moves
    // linearly as it grows) and the profile has no flat punch of its own, else nullopt. Switch-on: per term of p'(s),
    // its gate as rise (s - root) when linear in s (the width where the term switches on), else nullopt.
    struct GateLine {
        GiNaC::ex root, rise;
    };
    std::optional<GiNaC::ex> growth_frame_slope();
    std::vector<std::optional<GateLine>> dforce_switch_on();
    // p'(s) at s = start + sigma for each width `start` where a term switches on linearly (a
    // rounding that the contact reaches): gates and values with s - start replaced by sigma
    // symbolically. Right at a growth start the fields scale like a power of a - start, and a
    // width s near start carries the rounding of s (ulp(a)/(a - start) of the field); sigma
    // carries none. Which width the growth starts at depends on the parameters' values: the one
    // of the term whose root is smallest (runtime Growth::start_term), hence one density per
    // distinct width. nullopt when a term's gate is not linear in s, and for a 'solve' profile
    // (no growth route); widths 0 are left out (p'(sigma) itself).
    struct StartDensities {
        std::vector<GiNaC::ex> starts;    // distinct symbolic widths, in the order terms name them
        std::vector<GatedSum> densities;  // p'(starts[j] + sigma)
        std::vector<int> start_of_term;   // per term of p'(s): j of its own width, -1 for 0
    };
    const std::optional<StartDensities>& dforce_from_start();  // derived once
    // For a 'solve' profile: where its interval (lo, hi) opens, hi - lo = rise (a - root), when
    // that is linear in a (the contact length its contacts grow from); else nullopt. Evaluate
    // rise first: root divides by it.
    std::optional<GateLine> solve_opening() const;
    // Where the pressure may have kinks (a rounding or another piece of the gap starts): the local
    // positions -c0/c1 of the gap's gates c1 x + c0 linear in x, symbolic in a, the parameters and
    // the unknown (the force left of a point is graded towards them).
    std::vector<GiNaC::ex> pressure_kinks();
    // For 'edges smooth smooth': true when K_left - K_right vanishes identically in GiNaC's normal form.
    bool residual_vanishes_symbolically();

    const Profile& profile() const { return profile_; }
    const std::vector<Component>& components() const { return components_; }
    // The formula terms without a closed form (a `general` component), or nullptr: its fields are
    // integrals over its slope (special.hpp's slope_*), evaluated by quadrature.
    const Component* integrated_term() const;
    const std::vector<Constraint>& constraints() const { return constraints_; }
    const std::map<std::string, GiNaC::numeric>& fixed_parameters() const { return fixed_; }

    const GiNaC::symbol& a() const { return profile_.a; }
    const GiNaC::symbol s{"s"}, x{"x"}, w{"w"};
    const GiNaC::symbol sigma{"sigma"};  // the width's offset from the growth start (dforce_from_start)
    const GiNaC::ex& A() const { return A_; }

private:
    GatedSum derive(FieldKind k);
    std::optional<StartDensities> derive_from_start();
    Profile profile_;
    Routes routes_;
    GiNaC::ex A_;
    std::vector<Component> components_;
    std::vector<Constraint> constraints_;
    std::map<std::string, GiNaC::numeric> fixed_;
    std::map<FieldKind, GatedSum> cache_;
    bool abel_ = false;
    std::optional<bool> fixed_punch_;
    std::optional<std::optional<StartDensities>> from_start_;
};

// Sum of the values of a GatedSum with every gate taken as open (for printing and symbolic checks).
GiNaC::ex ungated(const GatedSum& g);

// `punchline derive`'s report: the profile, its parameters and every derived closed form, readable.
std::string derivation_text(const Profile& p, Derivation& d);

}  // namespace punchline
