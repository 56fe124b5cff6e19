#include "expression_printer.hpp"

#include "runtime/simd_double.hpp"
#include "runtime/cauchy_double.hpp"
#include "runtime/slope_double.hpp"
#include "punchline/special.hpp"

#include <algorithm>
#include <iterator>
#include <optional>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace punchline::codegen {

using namespace GiNaC;

std::string double_literal(double v) {
    char buf[40];
    for (int digits = 15; digits <= 17; ++digits) {  // shortest of 15..17 digits that round-trips
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    std::string s = buf;
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

namespace {

bool leaf(const ex& e) { return is_a<numeric>(e) || is_a<symbol>(e) || is_a<constant>(e); }

std::string text(const ex& e) {
    std::ostringstream os;
    os << e;
    return os.str();
}

// G(1 - r) in a form whose double evaluation keeps the digits of a distance to u = 1: each sum
// polynomial in r (a unit step's argument, a piece's polynomial) as sum_k c_k r^k with each c_k
// brought to one fraction and grouped, so that s (1 - r) - b is computed as (s - b) - s r.
// Products and powers are kept as they are, factor by factor ((s - b - s r)^2 is not expanded).
ex in_rest(const ex& e, const symbol& r) {
    if (!e.has(r)) return e;
    if (!is_a<mul>(e) && !is_a<power>(e) && e.is_polynomial(r)) {
        const ex p = e.expand();
        ex out = 0;
        for (int k = p.ldegree(r); k <= p.degree(r); ++k) {
            const ex c = normal(p.coeff(r, k));
            out += (is_a<add>(c) ? grouped(c) : c) * pow(r, k);
        }
        return out;
    }
    struct Parts : map_function {
        const symbol& r;
        explicit Parts(const symbol& v) : r(v) {}
        ex operator()(const ex& x) override { return in_rest(x, r); }
    } parts(r);
    return e.map(parts);
}

// Dialect::real_roots: every square root of a ratio of the point's quantities (sqrt(v/u)^n) in the
// orientation first in GiNaC's order, the other as its reciprocal (sqrt(u/v)^-n). A numeric factor
// under the root is negative (GiNaC takes positive ones out), as a - x = -(x - a) has it.
class OrientedRoots : public map_function {
public:
    explicit OrientedRoots(std::vector<ex> points) : points_(std::move(points)) {}
    ex operator()(const ex& e) override {
        const ex m = e.map(*this);
        if (!is_a<power>(m) || !is_a<numeric>(m.op(1)) || ex_to<numeric>(m.op(1)).denom() != 2) return m;
        const ex base = m.op(0);
        if (!ratio(base) || !std::any_of(points_.begin(), points_.end(), [&](const ex& p) { return base.has(p); }))
            return m;
        const ex inverse = pow(base, -1);
        if (!ex_is_less()(inverse, base)) return m;
        const ex r = pow(inverse, -m.op(1));
        return is_a<power>(r) && r.op(0).is_equal(inverse) ? r : m;
    }

private:
    // a product of powers with both signs of exponent (and a numeric factor)
    static bool ratio(const ex& e) {
        if (!is_a<mul>(e)) return false;
        bool over = false, under = false;
        for (size_t i = 0; i < e.nops(); ++i) {
            const ex f = e.op(i);
            if (is_a<numeric>(f)) continue;
            const bool negative = is_a<power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative();
            (negative ? under : over) = true;
        }
        return over && under;
    }
    std::vector<ex> points_;
};

class CsePrinter {
public:
    // `points`: the symbols that change from point to point of a block (none: a single point)
    CsePrinter(const Dialect& d, std::map<ex, std::string, ex_is_less> names, std::vector<ex> points,
               std::string prefix = "t")
        : d_(d), names_(std::move(names)), points_(std::move(points)), prefix_(std::move(prefix)) {}

    void count(const ex& e) {
        if (leaf(e)) return;
        if (++uses_[e] > 1) return;
        for (size_t i = 0; i < e.nops(); ++i) count(e.op(i));
        if (const std::optional<ex> root = pv_root(e)) count(*root);
    }

    std::string operator()(const ex& e) {
        if (auto it = names_.find(e); it != names_.end()) return it->second;
        if (is_a<numeric>(e)) return d_.number(ex_to<numeric>(e));
        if (is_a<constant>(e)) {
            if (e.is_equal(Pi)) return d_.pi();
            throw std::invalid_argument("codegen: no code form for the constant " + text(e));
        }
        if (is_a<symbol>(e)) throw std::invalid_argument("codegen: unbound symbol " + text(e));
        // the largest subexpressions free of the point go to the set-up, named even if used once
        const bool hoist = !in_setup_ && !points_.empty() && !of_point(e);
        const bool was_in_setup = in_setup_;
        in_setup_ = in_setup_ || hoist;
        const std::string code = node(e);
        in_setup_ = was_in_setup;
        if (!hoist && uses_[e] < 2) return "(" + code + ")";
        const std::string name = prefix_ + std::to_string(temps_++);
        (in_setup_ || hoist ? setup_ : statements_) += d_.temporary(name, code);
        names_[e] = name;
        return name;
    }

    std::string statements() const { return statements_; }
    std::string setup() const { return setup_; }

private:
    std::string node(const ex& e) {
        if (is_a<mul>(e) && !points_.empty() && !in_setup_) return product(e);
        if (is_a<add>(e)) return sum(e);
        if (is_a<mul>(e)) {
            std::string s;
            for (size_t i = 0; i < e.nops(); ++i) s += (i ? (is_a<add>(e) ? " + " : " * ") : "") + (*this)(e.op(i));
            return s;
        }
        if (is_a<power>(e)) return power_of(e.op(0), e.op(1));
        if (is_a<function>(e)) return call(e);
        throw std::invalid_argument("codegen: no code form for " + text(e));
    }

    // A sum, a term with a negative coefficient (not shared) as a subtraction: x - y, not x + (-1 * y).
    std::string sum(const ex& e) {
        std::string s;
        for (size_t i = 0; i < e.nops(); ++i) {
            const ex t = e.op(i);
            const ex c = is_a<mul>(t) ? t.op(t.nops() - 1) : ex(1);
            const bool negated =
                i > 0 && is_a<numeric>(c) && ex_to<numeric>(c).is_negative() && !names_.count(t) && uses_[t] < 2;
            s += (i ? (negated ? " - " : " + ") : "") + (*this)(negated ? ex(-t) : t);
        }
        return s;
    }

    // A product over the block: its factors free of the point as one set-up value (one pass over the
    // points for all of them, not one each), then the point's factors, and its negative powers of
    // the point as one quotient (one division for all of them, not a reciprocal each), but for a
    // reciprocal that is shared: named, it is multiplied.
    std::string product(const ex& e) {
        ex fixed = 1;
        std::vector<ex> over, under;
        for (size_t i = 0; i < e.nops(); ++i) {
            const ex f = e.op(i);
            if (!of_point(f)) {
                fixed *= f;
            } else if (is_a<power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative() &&
                       !names_.count(f) && uses_[f] < 2) {
                const ex positive = pow(f.op(0), -f.op(1));
                uses_[positive] += uses_[f];  // shared as the reciprocal was
                under.push_back(positive);
            } else {
                over.push_back(f);
            }
        }
        std::string s = fixed.is_equal(1) ? "" : (*this)(fixed);
        for (const ex& f : over) s += (s.empty() ? "" : " * ") + (*this)(f);
        if (under.empty()) return s;
        std::string d;
        for (const ex& f : under) d += (d.empty() ? "" : " * ") + (*this)(f);
        return d_.quotient(s.empty() ? d_.number(1) : s, under.size() > 1 ? "(" + d + ")" : d);
    }

    std::string power_of(const ex& base, const ex& expo) {
        const std::string b = (*this)(base);
        if (is_a<numeric>(expo)) {
            const numeric n = ex_to<numeric>(expo);
            auto signed_power = [&](const std::string& r, long k) {
                return k > 0 ? d_.int_power(r, k) : d_.reciprocal(d_.int_power(r, -k));
            };
            if (n.is_integer()) return signed_power(b, n.to_long());
            // half-integer: the principal square root, then an integer power; the root named once
            // for every power of the same base (b^(1/2), b^(-1/2), b^(3/2) share one square root)
            if (n.is_rational() && n.denom() == 2) {
                if (n == numeric(1, 2)) return d_.sqrt(b);
                const ex root = pow(base, numeric(1, 2));
                uses_[root] = std::max(uses_[root], 2);
                return signed_power((*this)(root), n.numer().to_long());
            }
        }
        return d_.power(b, (*this)(expo));
    }

    std::string call(const ex& e) {
        const std::string f = ex_to<function>(e).get_name();
        auto arg = [&](size_t i) { return (*this)(e.op(i)); };
        if (f == "abs") return d_.abs(arg(0));
        if (f == "tgamma") return d_.gamma(d_.real(arg(0)));
        if (f == "hyp2f1") return d_.hyp2f1(arg(0), arg(1), arg(2), arg(3));
        if (f == "cauchy" || f == "dcauchy" || f == "cauchy_pv") {
            if (e.op(0).nops() > size_t(punchline_runtime::max_piece_terms))
                throw std::invalid_argument("codegen: a polynomial piece of degree above " +
                                            std::to_string(punchline_runtime::max_piece_terms - 1));
            // the coefficients, the rounding start b and a: the piece's set-up, free of the point
            const bool was_in_setup = in_setup_;
            in_setup_ =
                in_setup_ || (!points_.empty() && !of_point(e.op(0)) && !of_point(e.op(1)) && !of_point(e.op(2)));
            std::vector<std::string> items;  // first: their temporaries go before the array
            for (size_t i = 0; i < e.op(0).nops(); ++i) items.push_back(d_.real((*this)(e.op(0).op(i))));
            const std::string b = d_.real(arg(1)), a = d_.real(arg(2));
            std::string key = b + ";" + a;  // a piece set up once for every integral over it
            for (const std::string& item : items) key += ";" + item;
            std::string c, q;
            bool once = false;
            if (auto it = pieces_.find(key); in_setup_ && it != pieces_.end()) {
                c = it->second, once = true;
            } else {
                q = "q" + std::to_string(temps_++);
                (in_setup_ ? setup_ : statements_) += d_.real_array(q, items);
                if (in_setup_) {
                    c = "c" + std::to_string(temps_++);
                    const std::string set_up = d_.piece(c, q, items.size(), b, a);
                    once = !set_up.empty();
                    setup_ += set_up;
                    if (once) pieces_[key] = c;
                }
            }
            in_setup_ = was_in_setup;
            const std::string z = arg(3);
            if (!once) return d_.cauchy(f, q, items.size(), b, a, z);
            if (const std::optional<ex> root = pv_root(e)) return d_.cauchy_pv_given(c, z, (*this)(*root));
            const std::string shared = f == "cauchy_pv" ? "" : d_.cauchy_shared(c, z);
            if (shared.empty()) return d_.cauchy_at(f, c, z);
            auto [it, fresh] = shared_.emplace(c + "@" + z, "m" + std::to_string(temps_));
            if (fresh) ++temps_, (in_setup_ ? setup_ : statements_) += d_.temporary(it->second, shared);
            return d_.cauchy_with(f, c, z, it->second);
        }
        if (f == "slope_abel" || f == "slope_edge" || f == "slope_cauchy") return slope(e, f);
        if (f == "unit_step") return d_.step(arg(0));
        if (f == "grouped") return "(" + arg(0) + ")";
        if (e.nops() == 1) {
            const std::string code = d_.elementary(f, arg(0));
            if (!code.empty()) return code;
        }
        throw std::invalid_argument("codegen: no code form for the function " + f);
    }

    // A slope integral (theory.md §11): the slope G(u) and its derivatives, which the runtime asks
    // for by order, as one callable; its subexpressions free of u computed before it, once.
    std::string slope(const ex& e, const std::string& f) {
        const bool cauchy = f == "slope_cauchy";
        const ex order = cauchy ? e.op(2) : ex(0);
        if (cauchy && (!is_a<numeric>(order) || !ex_to<numeric>(order).is_pos_integer() ||
                       ex_to<numeric>(order).to_int() > punchline_runtime::max_slope_order))
            throw std::invalid_argument("codegen: slope_cauchy of order " + text(order) + " has no code form");
        const int n = cauchy ? ex_to<numeric>(order).to_int() : 0;
        const int derivatives = cauchy ? n + punchline_runtime::slope_series_terms : 1;
        const symbol& u = slope_variable();
        static const symbol r("r");  // 1 - u
        auto names = names_;
        names[u] = "U_", names[r] = "R_";
        const std::string g = "g" + std::to_string(temps_++);
        std::string before;
        Dialect::SlopeCases near, far;  // per order: statements, value
        // a slope with breakpoints also in 1 - u, expanded: a breakpoint next to u = 1 is then
        // as far from a node as 1 - u and the breakpoint's own 1 - u_b say, not u - u_b
        const std::vector<ex> cuts = slope_breakpoints(e.op(0));
        const bool two_sided = !cuts.empty();
        ex G = e.op(0);
        for (int k = 0; k < derivatives; ++k, G = G.diff(u)) {
            for (const bool from_one : {false, true}) {
                if (from_one && !two_sided) continue;
                const std::string tag = g + "_" + std::to_string(k) + (from_one ? "r_" : "_");
                const ex Gk = from_one ? in_rest(G.subs(u == 1 - r), r) : G;
                CsePrinter sub(d_, names, {u, r}, tag);
                sub.count(Gk);
                const std::string v = sub(Gk);
                before += sub.setup();
                (from_one ? far : near).emplace_back(sub.statements(), d_.real(v));
            }
        }
        // where the slope's code goes: with the set-up unless it changes with the point
        const bool fixed = in_setup_ || (!points_.empty() && !of_point(e.op(0)));
        (fixed ? setup_ : statements_) += before + d_.slope_integrand(g, near, far);
        const std::string rest = slope_options(cuts, g, fixed);
        if (!cauchy) return d_.slope_integral(f, g, "", "", 0, rest);
        // zeta - 1 in its own form, (w - a)/a: where zeta is near 1 it has the digits zeta has not
        const std::string zeta = (*this)(e.op(1)), zm1 = (*this)((e.op(1) - 1).normal());
        return d_.slope_integral(f, g, zeta, zm1, n, rest);
    }

    // The slope integral's optional arguments: the quadrature tolerance when it is a kernel input
    // (the quadrature backend's kernels), and the breakpoints `cuts` of G (an array named after g); ""
    // when neither is needed.
    std::string slope_options(const std::vector<ex>& cuts, const std::string& g, bool fixed) {
        const bool tolerance = names_.count(quadrature_tolerance()) != 0;
        if (cuts.empty() && !tolerance) return "";
        if (cuts.size() > size_t(punchline_runtime::max_slope_cuts))
            throw std::invalid_argument("codegen: a slope with more than " +
                                        std::to_string(punchline_runtime::max_slope_cuts) + " breakpoints");
        const std::string tol = tolerance ? d_.real((*this)(quadrature_tolerance()))
                                          : double_literal(punchline_runtime::slope_default_tolerance);
        if (cuts.empty()) return ", " + tol;
        std::vector<std::string> items;  // pairs (u_b, 1 - u_b), each with its digits
        for (const ex& c : cuts) {
            items.push_back(d_.real((*this)(c)));
            items.push_back(d_.real((*this)(normal(1 - c))));
        }
        (fixed ? setup_ : statements_) += d_.real_array(g + "_cuts", items);
        return ", " + tol + ", " + g + "_cuts, " + std::to_string(cuts.size());
    }

    // The root sqrt(x/(a - x)) a principal value over a set-up piece at a point x is given, oriented
    // as the kernel's other roots (Dialect::cauchy_pv_given); none where the dialect takes none, the
    // piece starts at b = 0 (no root needed) or the point is not the block's.
    std::optional<ex> pv_root(const ex& e) {
        if (!is_a<function>(e) || ex_to<function>(e).get_name() != "cauchy_pv" || points_.empty()) return std::nullopt;
        if (d_.cauchy_pv_given("c", "x", "r").empty() || e.op(1).is_zero()) return std::nullopt;
        if (of_point(e.op(0)) || of_point(e.op(1)) || of_point(e.op(2)) || !of_point(e.op(3))) return std::nullopt;
        const ex x = e.op(3), a = e.op(2);
        return OrientedRoots(points_)(pow(x / (a - x), numeric(1, 2)));
    }

    bool of_point(const ex& e) {
        auto it = of_point_.find(e);
        if (it != of_point_.end()) return it->second;
        const bool r = std::any_of(points_.begin(), points_.end(), [&](const ex& p) { return e.has(p); });
        of_point_.emplace(e, r);
        return r;
    }

    const Dialect& d_;
    std::map<ex, std::string, ex_is_less> names_;
    std::map<ex, int, ex_is_less> uses_;
    std::vector<ex> points_;
    std::string prefix_;  // of the temporaries' names
    std::map<ex, bool, ex_is_less> of_point_;
    std::map<std::string, std::string> pieces_;  // a set-up piece's name by its printed arguments
    std::map<std::string, std::string> shared_;  // cauchy_shared's temporary by piece and point
    bool in_setup_ = false;                      // printing a subexpression of the set-up
    std::string statements_, setup_;
    int temps_ = 0;
};

class Cpp : public Dialect {
public:
    std::string number(const numeric& n) const override {
        if (n.is_real()) return "cplx(" + double_literal(n.to_double()) + ")";
        return "cplx(" + double_literal(n.real().to_double()) + ", " + double_literal(n.imag().to_double()) + ")";
    }
    std::string pi() const override { return "cplx(3.14159265358979323846)"; }
    std::string int_power(const std::string& b, long k) const override {
        return "ipow(" + b + ", " + std::to_string(k) + ")";
    }
    std::string reciprocal(const std::string& v) const override { return "1.0 / " + v; }
    std::string sqrt(const std::string& b) const override { return "punchline_runtime::sqrt_c(" + b + ")"; }
    std::string power(const std::string& b, const std::string& e) const override {
        return "std::pow(" + b + ", " + e + ")";
    }
    std::string elementary(const std::string& f, const std::string& arg) const override {
        return has_elementary(f) ? "std::" + f + "(" + arg + ")" : "";
    }
    std::string abs(const std::string& a) const override { return "cplx(std::abs(" + a + "))"; }
    std::string gamma(const std::string& a) const override { return "cplx(std::tgamma(" + a + "))"; }
    std::string hyp2f1(const std::string& a, const std::string& b, const std::string& c,
                       const std::string& z) const override {
        return "rt_hyp2f1(" + a + ", " + b + ", " + c + ", " + z + ")";
    }
    std::string cauchy(const std::string& f, const std::string& q, size_t n, const std::string& b, const std::string& a,
                       const std::string& z) const override {
        return "rt_" + f + "(" + q + ", " + std::to_string(n) + ", " + b + ", " + a + ", " + z + ")";
    }
    std::string piece(const std::string& name, const std::string& q, size_t n, const std::string& b,
                      const std::string& a) const override {
        return "    const punchline_runtime::Piece " + name + " = punchline_runtime::piece(" + q + ", " +
               std::to_string(n) + ", " + b + ", " + a + ");\n";
    }
    std::string cauchy_at(const std::string& f, const std::string& piece, const std::string& z) const override {
        return "rt_" + f + "_at(" + piece + ", " + z + ")";
    }
    std::string cauchy_shared(const std::string& piece, const std::string& z) const override {
        return "rt_m0_excess_at(" + piece + ", " + z + ")";
    }
    std::string cauchy_with(const std::string& f, const std::string& piece, const std::string& z,
                            const std::string& shared) const override {
        return "rt_" + f + "_with(" + piece + ", " + z + ", " + shared + ")";
    }
    std::string real(const std::string& v) const override { return "std::real(" + v + ")"; }
    std::string temporary(const std::string& name, const std::string& code) const override {
        return "    const cplx " + name + " = " + code + ";\n";
    }
    std::string slope_integrand(const std::string& name, const SlopeCases& near, const SlopeCases& far) const override {
        auto orders = [](const SlopeCases& cases, const std::string& indent) {
            std::string s;
            for (size_t k = 0; k < cases.size(); ++k)
                s += indent + "if (k_ == " + std::to_string(k) + ") {\n" + indented(cases[k].first, indent) + indent +
                     "    return " + cases[k].second + ";\n" + indent + "}\n";
            return s;
        };
        std::string s = "    const auto " + name + " = [&](double u_, double r_, int k_) -> double {\n";
        s += "        const cplx U_(u_), R_(r_);\n        (void)U_, (void)R_;\n";
        if (!far.empty())
            s += "        if (u_ > 0.5) {\n" + orders(far, "            ") + "            return NAN;\n        }\n";
        return s + orders(near, "        ") + "        return NAN;\n    };\n";
    }
    std::string slope_integral(const std::string& f, const std::string& g, const std::string& zeta,
                               const std::string& zm1, int n, const std::string& rest) const override {
        if (f == "slope_cauchy")
            return "punchline_runtime::slope_cauchy(" + g + ", " + std::to_string(n) + ", " + zeta + ", " + zm1 + rest +
                   ")";
        return "cplx(punchline_runtime::" + f + "(" + g + rest + "))";
    }
    std::string step(const std::string& v) const override {
        return "cplx(punchline_runtime::slope_step(std::real(" + v + ")))";
    }
    std::string real_array(const std::string& name, const std::vector<std::string>& items) const override {
        std::string s = "    const double " + name + "[] = {";
        for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
        return s + "};\n";
    }

protected:
    // the elementary functions <cmath> and <complex> (and runtime/simd_double.hpp's vm) provide
    static bool has_elementary(const std::string& f) {
        static const char* known[] = {"acos", "asin", "atan", "atanh", "log",  "exp",   "sin",
                                      "cos",  "tan",  "sinh", "cosh",  "tanh", "asinh", "acosh"};
        return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return f == k; });
    }
};

// The block kernels' C++: the functions of runtime/simd_double.hpp's namespace vm, one spelling
// for a scalar in the set-up and a SIMD vector in the loop, and temporaries `const auto` (either).
class LanesCpp : public Cpp {
public:
    std::string power(const std::string& b, const std::string& e) const override {
        return "vm::pow(" + b + ", " + e + ")";
    }
    std::string elementary(const std::string& f, const std::string& arg) const override {
        return has_elementary(f) ? "vm::" + f + "(" + arg + ")" : "";
    }
    std::string temporary(const std::string& name, const std::string& code) const override {
        return "    const auto " + name + " = " + code + ";\n";
    }
    // a slope integral has no form in lanes (the block kernel takes one complex point at a time)
    std::string slope_integrand(const std::string&, const SlopeCases&, const SlopeCases&) const override {
        throw std::invalid_argument("codegen: a slope integral has no form in SIMD lanes");
    }
    std::string step(const std::string&) const override {
        throw std::invalid_argument("codegen: the unit step has no form in SIMD lanes");
    }
};

// a double in the set-up, a vreal (every lane's point) in the loop
class RealCpp final : public LanesCpp {
public:
    std::string number(const numeric& n) const override {
        if (!n.is_real()) throw std::invalid_argument("codegen: a complex number has no real form");
        return double_literal(n.to_double());
    }
    std::string pi() const override { return "3.14159265358979323846"; }
    std::string sqrt(const std::string& b) const override { return "vm::sqrt(" + b + ")"; }
    std::string abs(const std::string& a) const override { return "vm::abs(" + a + ")"; }
    std::string gamma(const std::string& a) const override { return "vm::tgamma(" + a + ")"; }
    std::string hyp2f1(const std::string& a, const std::string& b, const std::string& c,
                       const std::string& z) const override {
        return "rt_hyp2f1_real(" + a + ", " + b + ", " + c + ", " + z + ")";
    }
    std::string cauchy(const std::string& f, const std::string& q, size_t n, const std::string& b, const std::string& a,
                       const std::string& z) const override {
        if (f != "cauchy_pv") throw std::invalid_argument("codegen: " + f + " has no real form");
        return Cpp::cauchy(f, q, n, b, a, z);
    }
    std::string cauchy_at(const std::string& f, const std::string& piece, const std::string& z) const override {
        if (f != "cauchy_pv") throw std::invalid_argument("codegen: " + f + " has no real form");
        return Cpp::cauchy_at(f, piece, z);
    }
    bool real_roots() const override { return true; }
    std::string cauchy_pv_given(const std::string& piece, const std::string& x,
                                const std::string& root) const override {
        return "rt_cauchy_pv_at(" + piece + ", " + x + ", " + root + ")";
    }
    std::string real(const std::string& v) const override { return v; }
};

// Complex, in SIMD lanes where the point varies: a cplx in the set-up, a vcplx (every lane's point)
// in the loop. A Cauchy piece that depends on the point has no vector form (std::invalid_argument:
// the scalar complex block).
class VectorCpp final : public LanesCpp {
public:
    std::string sqrt(const std::string& b) const override { return "vm::sqrt_c(" + b + ")"; }
    std::string abs(const std::string& a) const override { return "vm::abs_c(" + a + ")"; }
    std::string gamma(const std::string& a) const override { return "vm::gamma_c(" + a + ")"; }
    std::string cauchy(const std::string& f, const std::string&, size_t, const std::string&, const std::string&,
                       const std::string&) const override {
        throw std::invalid_argument("codegen: " + f + " of a piece that varies over the block has no vector form");
    }
    std::string real(const std::string& v) const override { return "vm::re(" + v + ")"; }
};

class Python : public Dialect {
public:
    std::string number(const numeric& n) const override {
        if (n.is_real()) return double_literal(n.to_double());
        return "complex(" + double_literal(n.real().to_double()) + ", " + double_literal(n.imag().to_double()) + ")";
    }
    std::string pi() const override { return "np.pi"; }
    std::string int_power(const std::string& b, long k) const override {
        return k == 1 ? b : b + "**" + std::to_string(k);
    }
    std::string reciprocal(const std::string& v) const override { return "1.0 / " + v; }
    std::string sqrt(const std::string& b) const override { return "np.sqrt(" + b + ")"; }
    std::string power(const std::string& b, const std::string& e) const override {
        return "np.power(" + b + ", " + e + ")";
    }
    std::string elementary(const std::string& f, const std::string& arg) const override {
        static const std::map<std::string, std::string> known = {
            {"acos", "np.arccos"},   {"asin", "np.arcsin"},  {"atan", "np.arctan"}, {"atanh", "np.arctanh"},
            {"log", "np.log"},       {"exp", "np.exp"},      {"sin", "np.sin"},     {"cos", "np.cos"},
            {"tan", "np.tan"},       {"sinh", "np.sinh"},    {"cosh", "np.cosh"},   {"tanh", "np.tanh"},
            {"asinh", "np.arcsinh"}, {"acosh", "np.arccosh"}};
        auto it = known.find(f);
        return it == known.end() ? "" : it->second + "(" + arg + ")";
    }
    std::string abs(const std::string& a) const override { return "np.abs(" + a + ")"; }
    std::string gamma(const std::string& a) const override { return "_sp.gamma(" + a + ")"; }
    std::string hyp2f1(const std::string& a, const std::string& b, const std::string& c,
                       const std::string& z) const override {
        return "_rt_hyp2f1(" + a + ", " + b + ", " + c + ", " + z + ")";
    }
    std::string cauchy(const std::string& f, const std::string& q, size_t, const std::string& b, const std::string& a,
                       const std::string& z) const override {
        return "_rt_" + f + "(" + q + ", " + b + ", " + a + ", " + z + ")";
    }
    std::string real(const std::string& v) const override { return "np.real(" + v + ")"; }
    std::string temporary(const std::string& name, const std::string& code) const override {
        return "        " + name + " = " + code + "\n";
    }
    std::string real_array(const std::string& name, const std::vector<std::string>& items) const override {
        std::string s = "        " + name + " = (";
        for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
        return s + (items.size() == 1 ? ",)\n" : ")\n");
    }
};

// The printer's rewrites, for forms that keep their digits in double where a rounding starts
// (b -> s, b -> a). They act on the square roots and arccosines of ratios of parameters and
// lengths (no point x or w in them):
// - sqrt(1 - b/s) and the like: the sum under the root is normalised symbolically when that gives
//   a linear numerator, (s - b)/s: a difference of nearby doubles is exact (Sterbenz) where
//   1 - b/s would lose digits like 1/(1 - b/s);
// - arccos(sqrt(Y)), Y = b/s in (0, 1] (the angle where a rounding starts, with any positive
//   factor pulled out of the root): atan(sqrt((1 - Y)/Y)) is the same angle, with (1 - Y)/Y
//   normalised to (s - b)/b, accurate both as b -> s and as b -> 0.
class StableForms : public map_function {
public:
    explicit StableForms(std::vector<ex> points) : points_(std::move(points)) {}
    ex operator()(const ex& e) override {
        const bool of_point = std::any_of(points_.begin(), points_.end(), [&](const ex& p) { return e.has(p); });
        if (!of_point && is_a<power>(e) && is_a<add>(e.op(0)) && is_a<numeric>(e.op(1)) &&
            ex_to<numeric>(e.op(1)).denom() == 2) {
            const ex base = e.op(0).normal();
            if (linear_numerator(base)) return pow(base, e.op(1));
        }
        if (!of_point && is_a<function>(e) && ex_to<function>(e).get_name() == "acos") {
            const ex y = pow(e.op(0), 2).expand().normal();  // arg = sqrt(y) if it is a product of roots
            if (root_product(e.op(0)) && linear_numerator(((1 - y) / y).normal()))
                return atan(sqrt(((1 - y) / y).normal()));
        }
        return e.map(*this);
    }

private:
    // a positive number times square roots: the principal root of its square
    static bool root_product(const ex& e) {
        auto root = [](const ex& f) { return is_a<power>(f) && f.op(1).is_equal(numeric(1, 2)); };
        if (root(e)) return true;
        if (!is_a<mul>(e)) return false;
        for (size_t i = 0; i < e.nops(); ++i) {
            const ex f = e.op(i);
            if (is_a<numeric>(f) ? !ex_to<numeric>(f).is_positive() : !root(f)) return false;
        }
        return true;
    }
    // numerator of degree <= 1: a difference of nearby values, not of their powers
    static bool linear_numerator(const ex& q) {
        const ex n = q.numer().expand();
        auto linear = [](const ex& t) {
            int symbols = 0;
            const ex m = is_a<mul>(t) ? t : ex(lst{t});
            for (size_t i = 0; i < m.nops(); ++i) {
                const ex f = m.op(i);
                if (is_a<symbol>(f)) ++symbols;
                else if (!is_a<numeric>(f) && !is_a<constant>(f)) return false;
            }
            return symbols <= 1;
        };
        if (!is_a<add>(n)) return linear(n);
        for (size_t i = 0; i < n.nops(); ++i)
            if (!linear(n.op(i))) return false;
        return true;
    }
    std::vector<ex> points_;
};

// NumPy float arrays for real fields, as RealCpp for C++: NaN where a real function leaves its
// domain (errstate ignores the warnings), the caller's sign to take the complex printing.
class PythonReal final : public Python {
public:
    std::string number(const numeric& n) const override {
        if (!n.is_real()) throw std::invalid_argument("codegen: a complex number has no real form");
        return double_literal(n.to_double());
    }
    std::string hyp2f1(const std::string& a, const std::string& b, const std::string& c,
                       const std::string& z) const override {
        return "_rt_hyp2f1_real(" + a + ", " + b + ", " + c + ", " + z + ")";
    }
    std::string cauchy(const std::string& f, const std::string& q, size_t, const std::string& b, const std::string& a,
                       const std::string& z) const override {
        if (f != "cauchy_pv") throw std::invalid_argument("codegen: " + f + " has no real form");
        return "_rt_cauchy_pv_real(" + q + ", " + b + ", " + a + ", " + z + ")";
    }
    bool real_roots() const override { return true; }
    std::string real(const std::string& v) const override { return v; }
};

}  // namespace

const Dialect& python_real_dialect() {
    static const PythonReal d;
    return d;
}

const Dialect& cpp_dialect() {
    static const Cpp d;
    return d;
}

const Dialect& real_cpp_dialect() {
    static const RealCpp d;
    return d;
}

const Dialect& vector_cpp_dialect() {
    static const VectorCpp d;
    return d;
}

const Dialect& python_dialect() {
    static const Python d;
    return d;
}

PrintedSum print_gated_sums(const std::vector<GatedSum>& sums, const std::map<ex, std::string, ex_is_less>& names,
                            const Dialect& dialect, const std::vector<std::string>& point_names) {
    std::vector<ex> points;  // the symbols printed as X_ and W_
    for (const auto& [e, name] : names)
        if (name == "X_" || name == "W_") points.push_back(e);
    StableForms stable(points);
    std::vector<ex> block_points;
    for (const auto& [e, name] : names)
        if (std::find(point_names.begin(), point_names.end(), name) != point_names.end()) block_points.push_back(e);
    OrientedRoots oriented(block_points);
    auto form = [&](const ex& e) { return dialect.real_roots() ? oriented(stable(e)) : stable(e); };
    GatedSum terms;
    std::vector<size_t> sum_of;
    for (size_t k = 0; k < sums.size(); ++k)
        for (const GatedTerm& t : sums[k]) terms.push_back({form(t.gate), form(t.value)}), sum_of.push_back(k);
    CsePrinter pr(dialect, names, block_points);
    for (const GatedTerm& t : terms) {
        pr.count(t.gate);
        pr.count(t.value);
    }
    // every temporary at function scope (terms share them), then the gated sums
    PrintedSum out;
    for (const GatedTerm& t : terms) {
        const std::string g = pr(t.gate);
        out.terms.emplace_back(g, pr(t.value));
    }
    out.statements = pr.statements();
    out.setup = pr.setup();
    out.sum = sum_of;
    return out;
}

PrintedSum print_gated_sum(const GatedSum& given, const std::map<ex, std::string, ex_is_less>& names,
                           const Dialect& dialect, const std::vector<std::string>& point_names) {
    return print_gated_sums({given}, names, dialect, point_names);
}

std::string indented(const std::string& statements, const std::string& by) {
    std::string s;
    for (size_t at = 0, next; at < statements.size(); at = next + 1) {
        next = statements.find('\n', at);
        s += by + statements.substr(at, next - at + 1);
    }
    return s;
}

bool uses_identifier(const PrintedSum& s, const std::string& id) {
    auto in = [&](const std::string& code) {
        auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
        for (size_t at = code.find(id); at != std::string::npos; at = code.find(id, at + 1))
            if ((at == 0 || !word(code[at - 1])) && (at + id.size() == code.size() || !word(code[at + id.size()])))
                return true;
        return false;
    };
    if (in(s.setup) || in(s.statements)) return true;
    for (const auto& [g, v] : s.terms)
        if (in(g) || in(v)) return true;
    return false;
}

}  // namespace punchline::codegen
