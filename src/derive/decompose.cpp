#include "decompose.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "punchline/primitives.hpp"
#include "punchline/special.hpp"
#include "closed_forms.hpp"

namespace punchline::detail {

using namespace GiNaC;

namespace {

std::string text(const ex& e) {
    std::ostringstream os;
    os << e;
    return os.str();
}

bool has_primitive(const ex& e) {
    if (is_primitive(e)) return true;
    for (size_t i = 0; i < e.nops(); ++i)
        if (has_primitive(e.op(i))) return true;
    return false;
}

// Every symbol of a profile is real (parameters, xi, a), but GiNaC's symbols are complex: it writes
// abs(t)^2 as t conjugate(t), which expand() then spreads over the terms. conjugate(e) is e here.
struct RealSymbols : map_function {
    ex operator()(const ex& e) override {
        if (is_ex_the_function(e, conjugate_function)) return e.op(0).map(*this);
        return e.map(*this);
    }
};
ex expand_real(const ex& e) {
    RealSymbols r;
    return expand(expand(e).map(r));
}

// Bounds that keep a derivation to seconds, checked before the work: the closed forms of a
// polynomial slope of degree n cost about n^2 terms (xi^1000 took 15 s, xi^1000000 never ended),
// a power law's 2F1 forms lose their accuracy far beyond, and expand() of a large power makes all
// its terms first ((1 + xi)^1000000).
constexpr int max_degree = 100;             // of a polynomial in xi, and |alpha| of a power law
constexpr double max_expanded_terms = 1e5;  // what expand() of the gap may make

// An upper bound on the terms expand(e) makes, saturating above `cap`: a sum adds its terms, a
// product multiplies them, a power n of m terms has C(n + m - 1, n); a function's argument is
// expanded on its own.
double expanded_terms(const ex& e, double cap) {
    if (is_a<GiNaC::add>(e) || is_a<mul>(e)) {
        double n = is_a<mul>(e) ? 1 : 0;
        for (size_t i = 0; i < e.nops() && n <= cap; ++i) {
            const double t = expanded_terms(e.op(i), cap);
            n = is_a<mul>(e) ? n * t : n + t;
        }
        return n;
    }
    if (is_a<GiNaC::power>(e) && is_a<numeric>(e.op(1)) && ex_to<numeric>(e.op(1)).is_pos_integer()) {
        const double m = expanded_terms(e.op(0), cap), n = ex_to<numeric>(e.op(1)).to_double();
        if (m > cap) return m;
        return m <= 1 ? 1 : std::exp(std::lgamma(n + m) - std::lgamma(n + 1) - std::lgamma(m));
    }
    for (size_t i = 0; i < e.nops(); ++i)
        if (const double t = expanded_terms(e.op(i), cap); t > cap) return t;
    return 1;
}

// A power of a term in xi whose exponent is a number beyond max_degree, or nullopt.
std::optional<ex> too_high_power(const ex& e, const symbol& xi) {
    if (is_a<GiNaC::power>(e) && e.op(0).has(xi) && is_a<numeric>(e.op(1)) && abs(ex_to<numeric>(e.op(1))) > max_degree)
        return e;
    for (size_t i = 0; i < e.nops(); ++i)
        if (auto p = too_high_power(e.op(i), xi)) return p;
    return std::nullopt;
}

class Decomposer {
public:
    Decomposer(const Profile& p, const std::map<std::string, numeric>& values) : p_(p) {
        for (const ParamDecl& d : p.params) {
            auto it = values.find(d.name);
            param_values_[d.symbol] = it != values.end() ? it->second : d.value;
            symbol_names_[d.symbol] = d.name;
        }
    }

    void add(const ex& gap, const ex& coeff, bool mirrored) {
        bounded(gap);
        const ex e = expand_real(gap);
        if (is_a<GiNaC::add>(e)) {
            for (size_t i = 0; i < e.nops(); ++i) term(e.op(i), coeff, mirrored);
        } else {
            term(e, coeff, mirrored);
        }
    }

    Decomposition result() {
        for (const bool mirrored : {false, true})
            if (!formula_[mirrored].is_zero()) formula(formula_[mirrored], mirrored);
        if (out_.components.empty())
            throw error("the gap has no shape: use xi (or x) in a formula, or the primitives " + primitive_names());
        return std::move(out_);
    }

private:
    ProfileError error(const std::string& msg) const { return ProfileError(p_.gap_where, msg); }

    // The size bounds above, on the gap as written (before expand() could take hours).
    void bounded(const ex& gap) const {
        if (const auto p = too_high_power(gap, xi_))
            throw error("'" + text(*p) + "': a power above " + std::to_string(max_degree) +
                        " of a term in xi (the limit, which keeps a derivation to seconds)");
        if (expanded_terms(gap, max_expanded_terms) > max_expanded_terms)
            throw error("the gap expands to more than " + std::to_string(static_cast<long>(max_expanded_terms)) +
                        " terms (a power of a sum, or a product of them): write it with fewer");
    }

    void term(const ex& t, const ex& coeff, bool mirrored) {
        ex prim;
        ex c = 1;
        if (is_primitive(t)) {
            prim = t;
        } else if (is_a<mul>(t)) {
            for (size_t i = 0; i < t.nops(); ++i) {
                const ex f = t.op(i);
                if (is_primitive(f) && prim.is_zero()) prim = f;
                else if (has_primitive(f)) throw error("gap term '" + text(t) + "' is not linear in the primitives");
                else c *= f;
            }
        }
        if (prim.is_zero()) {
            if (has_primitive(t)) throw error("gap term '" + text(t) + "' is not linear in the primitives");
            formula_[mirrored] += coeff * t;  // a formula term: recognised or integrated in result()
            return;
        }
        if (c.has(p_.xi) || coeff.has(p_.xi))
            throw error("gap term '" + text(t) + "': a primitive's coefficient cannot depend on xi (write the " +
                        "formula as a term of its own)");
        if (prim.has(p_.xi) && !is_ex_the_function(prim, prim_mirror))  // mirror's argument is a gap
            throw error("gap term '" + text(t) + "': a primitive's arguments cannot depend on xi");
        primitive(prim, coeff * c, mirrored);
    }

    // The formula terms of one orientation: polynomials in xi become a polynomial slope piece,
    // C xi^alpha a power law, each with its closed forms; the rest one general component.
    void formula(const ex& sum, bool mirrored) {
        const ex e = expand_real(sum);
        ex poly = 0, rest = 0;
        for (size_t i = 0; i < (is_a<GiNaC::add>(e) ? e.nops() : 1); ++i) {
            const ex t = is_a<GiNaC::add>(e) ? e.op(i) : e;
            if (!t.has(p_.xi)) continue;  // a constant: a rigid shift, no shape
            if (t.is_polynomial(p_.xi)) poly += t;
            else if (!power_term(t, mirrored)) rest += t;
        }
        if (!poly.is_zero()) {
            piece(1, mirrored, poly, 0, poly.diff(p_.xi), true);
            out_.components.back().route = "a polynomial: the closed forms of a polynomial slope (theory.md §3)";
            if (mirrored) out_.components.back().origin = "mirror(" + text(poly) + ")";
        }
        if (!rest.is_zero()) {
            finite_at_edges(rest);
            Component c = base(Component::Kind::general, 1, mirrored, rest);
            c.z = rest;
            c.xi = p_.xi;
            c.route = "no closed form: integrated from its slope (theory.md §11)";
            if (mirrored) c.origin = "mirror(" + c.origin + ")";
            out_.components.push_back(c);
        }
    }

    // A formula and its slope must be finite where the contact ends, xi = 0 and xi = a (GiNaC
    // throws on 1/0 and log(0) even with the other symbols left free).
    void finite_at_edges(const ex& z) {
        for (const ex& edge : {ex(0), ex(p_.a)})
            for (const ex& f : {z, z.diff(p_.xi)}) try {
                    (void)f.subs(p_.xi == edge);
                } catch (const std::exception&) {
                    throw error("the formula term '" + text(z) + "' " +
                                (f.is_equal(z) ? "is not finite" : "has no finite slope") +
                                " at the contact edge xi = " + text(edge));
                }
    }

    // C b^alpha with C free of xi, b either xi (a power law) or |xi - a/2| (a symmetric power law),
    // and alpha a number > 0 (a parameter is fixed): the primitive's closed forms. False if t is
    // not of that form.
    bool power_term(const ex& t, bool mirrored) {
        ex C = 1, base, alpha;
        for (size_t i = 0; i < (is_a<mul>(t) ? t.nops() : 1); ++i) {
            const ex f = is_a<mul>(t) ? t.op(i) : t;
            if (!f.has(p_.xi)) C *= f;
            else if (!base.is_zero() || !power_of_base(f, base, alpha)) return false;
        }
        const ex v = alpha.subs(param_values_);
        if (base.is_zero() || v.has(p_.a) || !is_a<numeric>(v) || !ex_to<numeric>(v).is_real() ||
            !ex_to<numeric>(v).is_positive())
            return false;
        const numeric al = structural(alpha, "the exponent of '" + text(t) + "'");
        const bool sym = !base.is_equal(p_.xi);
        primitive(sym ? prim_sympower(al, C) : prim_power(al, C), 1, mirrored);
        out_.components.back().origin = mirrored ? "mirror(" + text(t) + ")" : text(t);
        out_.components.back().route = sym ? "C |xi - a/2|^alpha: the symmetric power law's closed forms (theory.md §4)"
                                           : "C xi^alpha: the power law's closed forms (theory.md §4)";
        return true;
    }

    // f = b^alpha (alpha free of xi, 1 if f is b itself) with b = xi or abs(+-(xi - a/2))
    bool power_of_base(const ex& f, ex& base, ex& alpha) const {
        const bool is_pow = is_a<GiNaC::power>(f);
        const ex b = is_pow ? f.op(0) : f, e = is_pow ? f.op(1) : ex(1);
        if (e.has(p_.xi)) return false;
        const ex centred = p_.xi - p_.a / 2;
        const bool symmetric = is_ex_the_function(b, abs) &&
                               ((b.op(0) - centred).expand().is_zero() || (b.op(0) + centred).expand().is_zero());
        if (!b.is_equal(p_.xi) && !symmetric) return false;
        base = b;
        alpha = e;
        return true;
    }

    // A parameter that selects the closed form (an exponent) must have a number now.
    numeric structural(const ex& e, const std::string& what) {
        const ex v = e.subs(param_values_);
        if (v.has(p_.a) || !is_a<numeric>(v) || !ex_to<numeric>(v).is_real())
            throw error(what + " must be a number or parameter (it selects the closed form), not '" + text(e) + "'");
        for (const auto& [sym, val] : param_values_)
            if (e.has(sym)) out_.fixed[symbol_names_[sym]] = ex_to<numeric>(val);
        return ex_to<numeric>(v);
    }

    void positive(const ex& e, const std::string& message, bool strict = true) {
        out_.constraints.push_back({e, strict, message});
    }

    Component base(Component::Kind k, const ex& coeff, bool mirrored, const ex& origin) {
        Component c;
        c.kind = k;
        c.coeff = coeff;
        c.mirrored = mirrored;
        c.origin = text(origin);
        return c;
    }

    // slope: polynomial in xi for xi > b; `whole_line`: the slope of the punch for every xi (b = 0
    // only marks where the contact starts), else 0 for xi < b (a rounding, a sympower's kink)
    void piece(const ex& coeff, bool mirrored, const ex& origin, const ex& b, const ex& slope, bool whole_line) {
        Component c = base(Component::Kind::piece, coeff, mirrored, origin);
        c.b = b;
        c.whole_line = whole_line;
        const ex poly = expand(slope);
        const int deg = poly.degree(xi_);
        if (deg + 1 > max_degree) {
            const std::string shown = text(origin).size() > 60 ? "the polynomial terms" : "'" + text(origin) + "'";
            throw error(shown + ": a polynomial in xi of degree " + std::to_string(deg + 1) + ", above the limit of " +
                        std::to_string(max_degree));
        }
        for (int k = 0; k <= deg; ++k) c.q.append(poly.coeff(xi_, k));
        out_.components.push_back(c);
    }

    void primitive(const ex& f, const ex& coeff, bool mirrored) {
        const std::string name = text(f);
        if (is_ex_the_function(f, prim_mirror)) {
            add(f.op(0), coeff, !mirrored);
            return;
        }
        if (is_ex_the_function(f, prim_flat)) {
            Component c = base(Component::Kind::flat, coeff, mirrored, f);
            c.F = f.op(0);
            out_.components.push_back(c);
            return;
        }
        if (is_ex_the_function(f, prim_hertz)) {
            const ex R = f.op(0);
            positive(R, name + ": R must be > 0");
            piece(coeff, mirrored, f, 0, xi_ / R, true);
            return;
        }
        if (is_ex_the_function(f, prim_rounded)) {
            const ex b = f.op(0), R = f.op(1);
            positive(R, name + ": R must be > 0");
            positive(b, name + ": the flat length b must be >= 0", false);
            piece(coeff, mirrored, f, b, (xi_ - b) / R, false);
            return;
        }
        const bool sym = is_ex_the_function(f, prim_sympower);
        const ex alpha = f.op(0), C = f.op(1);
        const numeric al = structural(alpha, name + ": the exponent alpha");
        if (!al.is_positive()) throw error(name + ": the exponent alpha must be > 0, not " + text(al));
        if (al > max_degree)
            throw error(name + ": the exponent alpha must be at most " + std::to_string(max_degree) + ", not " +
                        text(al));
        if (!sym) {
            if (al.is_integer()) {
                piece(coeff, mirrored, f, 0, al * C * pow(xi_, al - 1), true);
            } else {
                Component c = base(Component::Kind::power_hyp, coeff, mirrored, f);
                c.alpha = al;
                c.C = C;
                out_.components.push_back(c);
            }
            return;
        }
        const ex u = xi_ - p_.a / 2;
        if (al.is_integer() && al.is_even()) {
            piece(coeff, mirrored, f, 0, al * C * pow(u, al - 1), true);
        } else if (al.is_integer()) {
            // z' = alpha C sign(u) u^(alpha-1): -alpha C u^(alpha-1) everywhere, twice that added past the centre
            piece(coeff, mirrored, f, 0, -al * C * pow(u, al - 1), true);
            piece(coeff, mirrored, f, p_.a / 2, 2 * al * C * pow(u, al - 1), false);
        } else {
            Component c = base(Component::Kind::sympower_hyp, coeff, mirrored, f);
            c.alpha = al;
            c.C = C;
            out_.components.push_back(c);
        }
    }

    const Profile& p_;
    const symbol& xi_ = p_.xi;
    exmap param_values_;
    ex formula_[2] = {0, 0};  // formula terms, not mirrored and mirrored
    std::map<ex, std::string, ex_is_less> symbol_names_;
    Decomposition out_;
};

// A component's gap as a formula in xi on the contact (the primitive's own continuation beyond
// the edges does not matter to the slope integrals, which see 0 < xi < a only).
ex component_formula(const Component& c, const Profile& p) {
    const ex& xi = p.xi;
    switch (c.kind) {
        case Component::Kind::piece: {
            const ex z = piece_gap(c, xi);
            if (c.whole_line || c.b.is_zero()) return z;
            if (!normal(piece_slope(c, c.b)).is_zero())
                throw UsageError("the quadrature routes need a slope without jumps: '" + c.origin +
                                 "' has a slope that jumps at xi = " + text(c.b) + " (use the closed forms)");
            return unit_step(xi - c.b) * z;
        }
        case Component::Kind::power_hyp:
            return c.C * pow(xi, c.alpha);
        case Component::Kind::sympower_hyp: {  // |t|^alpha by sides: GiNaC's d/dt |t| is not real code
            const ex t = xi - p.a / 2;
            return c.C * (unit_step(t) * pow(t, c.alpha) + unit_step(-t) * pow(-t, c.alpha));
        }
        case Component::Kind::general:
            return c.z;
        case Component::Kind::flat:
            break;
    }
    return 0;
}

// Every component but the flat punches as one formula per orientation and start (Routes::quadrature):
// the pieces that start at b (a rounding) keep b as their gate, the other terms start at 0, so that
// p'(s) switches on where the closed forms' does and the growth routes know where growth starts.
void integrate_all(Decomposition& d, const Profile& p) {
    std::vector<Component> kept, integrated;
    for (const Component& c : d.components) {
        if (c.kind == Component::Kind::flat) {
            kept.push_back(c);
            continue;
        }
        const ex b = c.kind == Component::Kind::piece && !c.whole_line ? c.b : ex(0);
        auto same = [&](const Component& g) { return g.mirrored == c.mirrored && normal(g.b - b).is_zero(); };
        auto it = std::find_if(integrated.begin(), integrated.end(), same);
        if (it == integrated.end()) {
            Component g;
            g.kind = Component::Kind::general;
            g.coeff = 1;
            g.mirrored = c.mirrored;
            g.z = 0;
            g.xi = p.xi;
            g.b = b;
            g.route = "the quadrature routes: integrated from its slope (theory.md §11)";
            it = integrated.insert(integrated.end(), g);
        }
        it->z += c.coeff * component_formula(c, p);
        it->origin += (it->origin.empty() ? "" : " + ") + c.origin;
    }
    for (const Component& g : integrated)
        if (!g.z.is_zero()) kept.push_back(g);
    d.components = std::move(kept);
}

}  // namespace

Decomposition decompose_gap(const Profile& p, const std::map<std::string, numeric>& values, Routes routes) {
    Decomposer d(p, values);
    d.add(p.gap, 1, false);
    Decomposition r = d.result();
    if (routes == Routes::quadrature) integrate_all(r, p);
    return r;
}

}  // namespace punchline::detail
