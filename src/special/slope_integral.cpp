// The slope integrals of gap terms that have no closed form (special.hpp, theory.md §11).
//
// With u = sin^2(theta) the weights become smooth: sqrt(u/(1-u)) du = 2 sin^2(theta) d theta and
// du / sqrt(u (1-u)) = 2 d theta, so a smooth slope gives a smooth integrand on (0, pi/2). Near the
// segment the Cauchy kernel 1/(u - zeta)^n is almost singular; there the Taylor polynomial T of G of
// degree n - 1 at x0 = Re zeta is subtracted, whose integrals against the kernel are exact:
//     int w(u) (u - x0)^k / (u - zeta)^n du = sum_j C(k, j) (zeta - x0)^(k-j) m_(n-j)(zeta),
//     m_m(zeta) = int w(u) / (u - zeta)^m du = M^(m-1)(zeta) / (m-1)!,  M(zeta) = pi (1 - sqrt(zeta)/sqrt(zeta - 1)),
// and on the segment m_1 = pi (M's principal value), m_m = 0 for m > 1 (derivatives of a constant).
// What is left, (G - T)/(u - zeta)^n, is bounded; the quadrature is split at x0, so that its
// remaining feature of width |Im zeta| sits at an end, where tanh-sinh resolves it.
#include <cln/cln.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

const symbol& slope_variable() {
    static const symbol u("u");
    return u;
}

const symbol& quadrature_tolerance() {
    static const symbol t("quadrature_tol");
    return t;
}

std::vector<ex> breakpoints(const ex& e, const symbol& u) {
    std::vector<ex> points;
    for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it) {
        if (!is_a<function>(*it)) continue;
        const std::string name = ex_to<function>(*it).get_name();
        if (name != "unit_step" && name != "abs") continue;
        const ex arg = it->op(0).expand();
        if (!arg.has(u) || !arg.is_polynomial(u) || arg.degree(u) != 1) continue;
        const ex at = normal(-arg.coeff(u, 0) / arg.coeff(u, 1)).expand();
        if (std::none_of(points.begin(), points.end(), [&](const ex& p) { return p.is_equal(at); }))
            points.push_back(at);
    }
    return points;
}

namespace {

numeric half_pi() { return pi_value() / 2; }

// unit_step: a number for a real number, else held
ex step_eval(const ex& x) {
    if (is_exactly_a<numeric>(x) && ex_to<numeric>(x).is_real()) {
        const numeric& v = ex_to<numeric>(x);
        return v.is_positive() ? ex(1) : v.is_zero() ? ex(numeric(1, 2)) : ex(0);
    }
    return unit_step(x).hold();
}
ex step_evalf(const ex& x) {
    const ex v = x.evalf();
    return is_a<numeric>(v) ? step_eval(v) : unit_step(v).hold();
}
ex step_derivative(const ex&, unsigned) { return 0; }  // see special.hpp: no slope jumps
void step_latex(const ex& x, const print_context& c) {
    c.s << "H\\left(";
    x.print(c);
    c.s << "\\right)";
}

ex grouped_eval(const ex& x) { return is_a<numeric>(x) || is_a<symbol>(x) ? x : grouped(x).hold(); }
ex grouped_evalf(const ex& x) { return x.evalf(); }
ex grouped_derivative(const ex&, unsigned) { return 1; }

// Whether the expression has no symbol other than the integration variable.
bool only_variable(const ex& e) {
    for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
        if (is_a<symbol>(*it) && !it->is_equal(slope_variable())) return false;
    return true;
}

std::optional<numeric> number(const ex& e) {
    const ex v = evalf_special(e);
    if (is_a<numeric>(v)) return ex_to<numeric>(v);
    return std::nullopt;
}

numeric at(const ex& G, const numeric& u) {
    const auto v = number(G.subs(slope_variable() == u));
    if (!v) throw std::domain_error("slope integral: the slope has no value at u = " + std::to_string(u.to_double()));
    return *v;
}

// The angles theta = asin(sqrt(u)) in (0, pi/2) where G is not smooth (its breakpoints), sorted:
// tanh-sinh converges exponentially on each smooth part, and only slowly across a kink.
std::vector<numeric> theta_cuts(const ex& G) {
    std::vector<numeric> cuts;
    for (const ex& b : slope_breakpoints(G))
        if (const auto v = number(b); v && v->is_real() && v->is_positive() && *v < 1) cuts.push_back(asin(sqrt(*v)));
    std::sort(cuts.begin(), cuts.end(), [](const numeric& x, const numeric& y) { return x < y; });
    return cuts;
}

// G on one smooth part, the one holding u: each unit_step and abs of an argument linear in u fixed
// to its side there. Nodes next to a cut then see the part's own function, not the other side's
// through the rounding of sin^2 (noise that a relative tolerance would never see converge).
struct OnPart : map_function {
    numeric u;
    explicit OnPart(const numeric& at) : u(at) {}
    ex operator()(const ex& e) override {
        if (is_a<function>(e)) {
            const std::string name = ex_to<function>(e).get_name();
            if ((name == "unit_step" || name == "abs") && e.op(0).has(slope_variable())) {
                const ex arg = e.op(0).map(*this);
                const auto side = number(arg.subs(slope_variable() == u));
                if (side && side->is_real()) {
                    const bool positive = side->is_positive();
                    if (name == "unit_step") return positive ? 1 : 0;
                    return positive ? arg : -arg;
                }
            }
        }
        return e.map(*this);
    }
};

using Integrand = std::function<numeric(const ex& G, const numeric& theta)>;

// int_lo^hi F(G, theta) d theta over the part of (0, pi/2) given, F including the weight's
// Jacobian, split at the cuts inside it, each part with its own G. The widest part first: the
// others are then converged relative to what it carries too, not to themselves alone. A part
// next to a cut that is nearly at Re zeta is as narrow as their distance, and its remainder the
// difference of terms that cancel to the value there: relative to itself it would never converge.
numeric over(const Integrand& F, const ex& G, const numeric& lo, const numeric& hi, const numeric& scale,
             const std::vector<numeric>& cuts, numeric* magnitude = nullptr) {
    std::vector<numeric> ends = {lo};
    for (const numeric& c : cuts)
        if (c > lo && c < hi) ends.push_back(c);
    ends.push_back(hi);
    std::vector<size_t> order(ends.size() - 1);
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t i, size_t j) { return ends[i + 1] - ends[i] > ends[j + 1] - ends[j]; });
    numeric sum = 0, carried = 0;  // carried: the integral of |F| over the parts done
    const bool sided = G.has(unit_step(wild())) || G.has(abs(wild()));
    for (const size_t i : order) {
        numeric m;
        const numeric mid = sin((ends[i] + ends[i + 1]) / 2);
        // (also without a cut inside: a step that stays off on the whole part must drop its terms
        // exactly, not leave their cancellation to rounding, which no relative tolerance resolves)
        OnPart on(mid * mid);
        const ex Gp = sided ? expand(G.map(on)) : G;
        const numeric floor = std::max(scale.is_negative() ? numeric(0) : scale, carried);
        const numeric part_scale = floor.is_zero() ? scale : floor;
        sum += tanh_sinh([&](const numeric& th) { return F(Gp, th); }, ends[i], ends[i + 1], std::nullopt, 12, true,
                         part_scale, &m);
        carried += m;
    }
    if (magnitude) *magnitude = carried;
    return sum;
}

// The same over all of (0, pi/2), 0 where the integral is below what the quadrature resolves
// (10^-(Digits - 12) of the integral of |F|): an edge factor that cancels by symmetry is then 0,
// not rounding noise that a limit condition would have to be told apart from.
numeric whole(const Integrand& F, const ex& G) {
    numeric magnitude;
    const numeric v = over(F, G, 0, half_pi(), -1, theta_cuts(G), &magnitude);
    return abs(v) <= magnitude * numeric(10).power(-static_cast<long>(Digits) + 12) ? numeric(0) : v;
}

// m_m(zeta) for m >= 1 (see the top of the file); `on_segment`: zeta real in (0, 1)
numeric kernel_moment(int m, const numeric& zeta, bool on_segment) {
    if (on_segment) return m == 1 ? pi_value() : numeric(0);
    static const symbol z("z");
    const ex M = Pi * (1 - sqrt(z) / sqrt(z - 1));
    return *number(M.diff(z, m - 1).subs(z == zeta) / factorial(numeric(m - 1)));
}

numeric binomial_number(int k, int j) { return ex_to<numeric>(binomial(numeric(k), numeric(j))); }

ex abel_evalf(const ex& G) {
    if (!only_variable(G)) return slope_abel(G).hold();
    auto F = [&](const ex& Gp, const numeric& th) {
        const numeric s = sin(th), s2 = s * s;
        return 2 * s2 * at(Gp, s2);
    };
    return whole(F, G);
}

ex edge_evalf(const ex& G) {
    if (!only_variable(G)) return slope_edge(G).hold();
    auto F = [&](const ex& Gp, const numeric& th) {
        const numeric s = sin(th);
        return 2 * at(Gp, s * s);
    };
    return whole(F, G);
}

ex cauchy_evalf(const ex& G, const ex& zeta_ex, const ex& n_ex) {
    const auto zeta = number(zeta_ex);
    if (!only_variable(G) || !zeta || !is_a<numeric>(n_ex) || !ex_to<numeric>(n_ex).is_pos_integer())
        return slope_cauchy(G, zeta_ex, n_ex).hold();
    const int n = ex_to<numeric>(n_ex).to_int();
    const numeric z = *zeta;
    const numeric x0 = z.real();
    const bool on_segment = z.imag().is_zero() && x0.is_positive() && x0 < 1;
    if (z.imag().is_zero() && (x0.is_zero() || x0 == 1)) throw pole_error("slope_cauchy: zeta at an end", 1);
    const bool near = x0.is_positive() && x0 < 1 && abs(z.imag()) < numeric(1, 2);
    const symbol& u = slope_variable();
    std::vector<numeric> taylor;  // G^(k)(x0)/k!, k < n
    numeric closed = 0;
    if (near) {
        // the Taylor polynomial of the part holding x0 (at a cut: either, the slope being
        // continuous): its terms cancel exactly where that part's G vanishes, which the remainder
        // (G - T)/(u - zeta) needs; from the unsided G they would leave rounding, a logarithm
        OnPart at_x0(x0);
        ex Gk = G.has(unit_step(wild())) || G.has(abs(wild())) ? expand(G.map(at_x0)) : G;
        for (int k = 0; k < n; ++k) {
            taylor.push_back(at(Gk, x0) / ex_to<numeric>(factorial(numeric(k))));
            Gk = Gk.diff(u);
            numeric I_kn = 0;  // int w (u - x0)^k / (u - zeta)^n du
            for (int j = 0; j <= k; ++j) {
                const numeric shift = j == k ? numeric(1) : (z - x0).power(k - j);  // GiNaC has no 0^0 (z = x0)
                I_kn += binomial_number(k, j) * shift * kernel_moment(n - j, z, on_segment);
            }
            closed += taylor.back() * I_kn;
        }
    }
    auto F = [&](const ex& Gp, const numeric& th) {
        const numeric s = sin(th), s2 = s * s;
        // a node that rounds onto x0 (theta next to the split): the bounded remainder times a
        // weight below the working precision
        if (s2 == z) return numeric(0);
        numeric g = at(Gp, s2), d = s2 - x0, dk = 1;
        for (const numeric& t : taylor) g -= t * dk, dk *= d;
        return 2 * s2 * g / (s2 - z).power(n);
    };
    // the remainder is small where the closed part carries the value, and may vanish
    const numeric scale = near && !closed.is_zero() ? abs(closed) : numeric(-1);
    if (!near) return whole(F, G);
    const std::vector<numeric> cuts = theta_cuts(G);
    const numeric split = asin(sqrt(x0));
    return closed + over(F, G, 0, split, scale, cuts) + over(F, G, split, half_pi(), scale, cuts);
}

ex abel_eval(const ex& G) { return G.is_zero() ? ex(0) : slope_abel(G).hold(); }
ex edge_eval(const ex& G) { return G.is_zero() ? ex(0) : slope_edge(G).hold(); }
ex cauchy_eval(const ex& G, const ex& z, const ex& n) { return G.is_zero() ? ex(0) : slope_cauchy(G, z, n).hold(); }

// d/dv under the integral sign: the weights of abel and edge do not depend on v
ex abel_derivative(const ex& G, const symbol& v) { return slope_abel(G.diff(v)); }
ex edge_derivative(const ex& G, const symbol& v) { return slope_edge(G.diff(v)); }
ex cauchy_derivative(const ex& G, const ex& z, const ex& n, const symbol& v) {
    return slope_cauchy(G.diff(v), z, n) + n * z.diff(v) * slope_cauchy(G, z, n + 1);
}

void abel_latex(const ex& G, const print_context& c) {
    c.s << "\\int_0^1 \\sqrt{\\frac{u}{1-u}}\\,\\left(";
    G.print(c);
    c.s << "\\right) du";
}
void edge_latex(const ex& G, const print_context& c) {
    c.s << "\\int_0^1 \\frac{";
    G.print(c);
    c.s << "}{\\sqrt{u (1-u)}}\\, du";
}
void cauchy_latex(const ex& G, const ex& z, const ex& n, const print_context& c) {
    c.s << "\\int_0^1 \\sqrt{\\frac{u}{1-u}}\\,\\frac{";
    G.print(c);
    c.s << "}{(u - ";
    z.print(c);
    c.s << ")^{";
    n.print(c);
    c.s << "}}\\, du";
}

}  // namespace

REGISTER_FUNCTION(
    unit_step,
    eval_func(step_eval).evalf_func(step_evalf).derivative_func(step_derivative).print_func<print_latex>(step_latex))
REGISTER_FUNCTION(grouped, eval_func(grouped_eval).evalf_func(grouped_evalf).derivative_func(grouped_derivative))
REGISTER_FUNCTION(slope_abel, eval_func(abel_eval)
                                  .evalf_func(abel_evalf)
                                  .expl_derivative_func(abel_derivative)
                                  .do_not_evalf_params()
                                  .print_func<print_latex>(abel_latex))
REGISTER_FUNCTION(slope_edge, eval_func(edge_eval)
                                  .evalf_func(edge_evalf)
                                  .expl_derivative_func(edge_derivative)
                                  .do_not_evalf_params()
                                  .print_func<print_latex>(edge_latex))
REGISTER_FUNCTION(slope_cauchy, eval_func(cauchy_eval)
                                    .evalf_func(cauchy_evalf)
                                    .expl_derivative_func(cauchy_derivative)
                                    .do_not_evalf_params()
                                    .print_func<print_latex>(cauchy_latex))

}  // namespace punchline
