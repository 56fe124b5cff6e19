// Closed forms as people read them (derivation.hpp, `readable`). Every rewriting here is an
// identity, so a readable form has the derived value; only its printed form is shorter.
#include <ginac/ginac.h>

#include <cmath>
#include <sstream>

#include "punchline/derivation.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

size_t printed_length(const ex& e) {
    std::ostringstream os;
    os << e;
    return os.str().size();
}

// the first of the shortest printed forms
ex shortest(std::initializer_list<ex> forms) {
    ex best = *forms.begin();
    for (const ex& f : forms)
        if (printed_length(f) < printed_length(best)) best = f;
    return best;
}

bool has_symbols(const ex& e) {
    for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
        if (is_a<symbol>(*it)) return true;
    return false;
}

const numeric half(1, 2);

// acos, asin or atan of an exact constant that is a rational multiple p/q pi (q <= 24): that
// multiple, when GiNaC's exact cos, sin or tan of it squares to the argument's square and the
// signs agree (acos(sqrt(2)/2) = pi/4); else f unchanged.
ex pi_multiple(const ex& f) {
    const bool c = is_ex_the_function(f, acos), s = is_ex_the_function(f, asin), t = is_ex_the_function(f, atan);
    if (!(c || s || t) || has_symbols(f.op(0))) return f;
    const ex arg = f.op(0);
    const long saved = Digits;
    Digits = 60;
    const ex value = f.evalf(), a = arg.evalf();
    Digits = saved;
    if (!is_a<numeric>(value) || !ex_to<numeric>(value).is_real() || !is_a<numeric>(a)) return f;
    const numeric ratio = ex_to<numeric>(value) / ex_to<numeric>(Pi.evalf());
    for (long q = 1; q <= 24; ++q) {
        const numeric p = numeric(std::lround((ratio * q).to_double()));
        if (abs(ratio * q - p) > numeric(1, 1000000000)) continue;  // not p/q pi (a coarse filter)
        const ex multiple = p / q * Pi;
        const ex back = c ? cos(multiple) : s ? sin(multiple) : tan(multiple);
        if (has(back, cos(wild())) || has(back, sin(wild())) || has(back, tan(wild()))) continue;  // no exact value
        const ex same_square = expand(pow(back, 2) - pow(arg, 2));
        const bool same_sign = (back.evalf() * a).info(info_flags::nonnegative);
        if (same_square.is_zero() && same_sign) return multiple;
    }
    return f;
}

// A product of a positive rational, positive rational square roots and one symbolic square root
// as one root: 1/2*sqrt(2)*sqrt(X) = sqrt(1/2*X) (the principal root: sqrt(k X) = sqrt(k) sqrt(X)
// for k > 0), the argument of acos in the rounded punch's closed forms.
ex merged_roots(const ex& m) {
    if (!is_a<mul>(m)) return m;
    numeric coeff = 1, constant_roots = 1;
    ex root_of;
    int roots = 0;
    for (size_t i = 0; i < m.nops(); ++i) {
        const ex& f = m.op(i);
        const bool sqrt_of = is_a<power>(f) && f.op(1).is_equal(half);
        if (is_a<numeric>(f)) coeff *= ex_to<numeric>(f);
        else if (sqrt_of && is_a<numeric>(f.op(0)) && ex_to<numeric>(f.op(0)).is_positive())
            constant_roots *= ex_to<numeric>(f.op(0));
        else if (sqrt_of) root_of = f.op(0), ++roots;
        else return m;  // another factor: GiNaC would take the constant out of the root again
    }
    if (roots != 1 || constant_roots == 1 || !coeff.is_positive()) return m;
    const ex radicand = root_of * constant_roots * coeff * coeff;
    // held, or GiNaC's evaluation would split the root again
    return power(shortest({radicand, normal(radicand)}), half).hold();
}

// Bottom up: the rules above, and each radicand (a base under a fractional power) in the shorter of
// its form and its normal form.
struct Readable : map_function {
    ex operator()(const ex& e) override {
        ex r = e.map(*this);
        if (is_a<power>(r) && is_a<numeric>(r.op(1)) && !ex_to<numeric>(r.op(1)).is_integer() && has_symbols(r.op(0)))
            r = pow(shortest({r.op(0), normal(r.op(0))}), r.op(1));
        return merged_roots(pi_multiple(r));
    }
};

// A whole term: the rules, then the shortest of the result, its expansion with common factors
// collected, and its normal form (size-limited: the expansion of a long product can be much longer).
ex readable_term(const ex& e) {
    Readable rules;
    const ex r = rules(e);
    if (printed_length(r) > 4000) return r;
    const ex collected = rules(collect_common_factors(expand(r)));
    return shortest({r, collected, rules(normal(r))});
}

// g > 0 where k g > 0 (k > 0): a gate without its positive constant factor (1/2*a-1/2*c: a-c).
ex positive_factor_dropped(const ex& gate) {
    const numeric k = is_a<mul>(gate) && is_a<numeric>(gate.op(gate.nops() - 1))  // a product's coefficient is last
                          ? ex_to<numeric>(gate.op(gate.nops() - 1))
                          : is_a<add>(gate) ? gate.integer_content() : numeric(1);
    return k.is_positive() ? expand(gate / k) : gate;
}

}  // namespace

GatedSum readable(const GatedSum& g) {
    GatedSum out;
    std::vector<ex> sums;  // the values of each distinct gate, in the order they first appear
    for (const GatedTerm& t : g) {
        size_t k = 0;
        while (k < out.size() && !out[k].gate.is_equal(t.gate)) ++k;
        if (k == out.size()) out.push_back({t.gate, 0}), sums.push_back(0);
        sums[k] += t.value;
    }
    GatedSum kept;
    for (size_t k = 0; k < out.size(); ++k) {
        const ex value = readable_term(sums[k]);
        if (!value.is_zero()) kept.push_back({positive_factor_dropped(readable_term(out[k].gate)), value});
    }
    return kept;
}

namespace {

void print_sum(std::ostream& os, const char* title, const GatedSum& derived) {
    const GatedSum g = readable(derived);
    os << title << "\n";
    if (g.empty()) os << "  0\n";
    for (const GatedTerm& t : g) {
        os << "  ";
        if (!(is_a<numeric>(t.gate) && ex_to<numeric>(t.gate).is_positive())) os << "[where " << t.gate << " > 0]  ";
        os << t.value << "\n";
    }
}

const char* edge_name(Edge e) { return e == Edge::square ? "square" : "smooth"; }

}  // namespace

std::string derivation_text(const Profile& p, Derivation& d) {
    std::ostringstream os;
    os << "profile " << p.file << "\n";
    os << "parameters:";
    for (const ParamDecl& q : p.params) os << " " << q.name << " = " << q.value;
    os << "\n";
    if (!d.fixed_parameters().empty()) {
        os << "fixed for the closed form:";
        for (const auto& [n, v] : d.fixed_parameters()) os << " " << n << " = " << v;
        os << "\n";
    }
    for (const LetDecl& l : p.lets) os << "let " << l.name << " = " << l.value << "\n";
    os << "gap = " << p.gap << "\n";
    for (const Component& c : d.components())
        if (!c.route.empty()) os << "  formula term " << c.origin << ": " << c.route << "\n";
    os << "contact x0 < x < x0 + a with x0 = " << p.frame_x0 << "; local coordinate x (xi) = x_punch - x0\n";
    os << "edges " << edge_name(p.left) << " " << edge_name(p.right) << "\n";
    if (p.unknown) os << "solve " << p.unknown->name << " in (" << p.unknown->lo << ", " << p.unknown->hi << ")\n";
    os << "\n";
    print_sum(os,
              d.abel_dforce() ? "p'(s)  [Abel inversion, J10; flat punches on (0, s)]:"
                              : "p'(s)  [growth density dP/da at a = s]:",
              d.field(FieldKind::dforce));
    print_sum(os, "P(a):", d.field(FieldKind::force));
    print_sum(os, "p(a,x), 0 < x < a:", d.field(FieldKind::pressure));
    print_sum(os, "K0(a) = lim sqrt(x) p  (left edge factor):", d.field(FieldKind::edge_left));
    print_sum(os, "Ka(a) = lim sqrt(a-x) p  (right edge factor):", d.field(FieldKind::edge_right));
    print_sum(os,
              "limit condition K_left - K_right (before the regularising flat punch):", d.field(FieldKind::residual));
    if (p.left == Edge::smooth && p.right == Edge::smooth) {
        if (d.residual_vanishes_symbolically()) os << "  vanishes identically: both edges smooth at every a\n";
        else if (p.unknown) os << "  solved for " << p.unknown->name << " at each a\n";
        else os << "  does not vanish identically: evaluation checks it at each a\n";
    }
    print_sum(os, "phi(a,w):", d.field(FieldKind::potential));
    print_sum(os, "phi'(a,w):", d.field(FieldKind::dpotential));
    return os.str();
}

}  // namespace punchline
