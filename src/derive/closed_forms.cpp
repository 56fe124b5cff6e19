#include "closed_forms.hpp"

#include "master_integrals.hpp"
#include "punchline/special.hpp"

namespace punchline::detail {

using namespace GiNaC;

namespace {

using Kind = Component::Kind;

int degree(const Component& c) { return static_cast<int>(c.q.nops()); }

// kappa = sqrt(pi) Gamma(alpha + 1/2) / (A Gamma(alpha)):  P = kappa C a^alpha  (A.5, A.6)
ex power_kappa(const ex& alpha, const ex& A) { return sqrt(Pi) * tgamma(alpha + numeric(1, 2)) / (A * tgamma(alpha)); }

// Symmetric power law on |xc| < l: P = 2 sqrt(pi) Gamma((alpha+1)/2) / (A Gamma(alpha/2)) C l^alpha  (A.11)
ex sympower_force(const Component& c, const LocalFrame& f) {
    const ex l = f.a / 2;
    return 2 * sqrt(Pi) * tgamma((c.alpha + 1) / 2) / (f.A * tgamma(c.alpha / 2)) * c.C * pow(l, c.alpha);
}

// A general component's slope on the contact of length v as G(u) = z'(v u), 0 < u < 1, the
// integrand of the slope integrals (special.hpp)
ex slope_on(const Component& c, const ex& v) {
    return c.z.diff(ex_to<symbol>(c.xi)).subs(c.xi == v * slope_variable());
}

// P = (1/A) int_0^a sqrt(t/(a - t)) z'(t) dt = (a/A) slope_abel(z'(a u))  (theory.md §2, §11)
ex general_force(const Component& c, const ex& a, const ex& A) { return a / A * slope_abel(slope_on(c, a)); }

}  // namespace

ex native_gate(const Component& c, const ex& v) {
    if (c.kind == Kind::piece) return v - c.b;
    return c.kind == Kind::general && !c.b.is_zero() ? v - c.b : ex(1);
}

ex native_force(const Component& c, const LocalFrame& f) {
    switch (c.kind) {
        case Kind::piece: {
            ex P = 0;  // (1/A) int_b^a sqrt(x) z'(x) / sqrt(a - x) dx
            for (int k = 0; k < degree(c); ++k) P += c.q.op(k) * abel_moment(k, c.b, f.a);
            return P / f.A;
        }
        case Kind::power_hyp:
            return power_kappa(c.alpha, f.A) * c.C * pow(f.a, c.alpha);
        case Kind::sympower_hyp:
            return sympower_force(c, f);
        case Kind::flat:
            return c.F;
        case Kind::general:
            return general_force(c, f.a, f.A);
    }
    return 0;
}

ex native_edge_left(const Component& c, const LocalFrame& f) {
    switch (c.kind) {
        case Kind::piece: {
            ex K = 0;  // (sqrt(a)/(pi A)) int_b^a z'(t) / sqrt(t (a - t)) dt
            for (int k = 0; k < degree(c); ++k) K += c.q.op(k) * edge_moment(k, c.b, f.a);
            return sqrt(f.a) / (Pi * f.A) * K;
        }
        case Kind::power_hyp: {
            // (1/pi) int_0^a p'(s)/sqrt(s) ds; finite only for alpha > 1/2 (otherwise p ~ xi^(alpha-1))
            if (!(is_a<numeric>(c.alpha) && ex_to<numeric>(c.alpha) > numeric(1, 2)))
                throw AdmissibilityError(c.origin +
                                         ": the edge factor is unbounded for alpha <= 1/2 (p ~ xi^(alpha-1))");
            return c.alpha * c.C * pow(f.a, c.alpha - numeric(1, 2)) * tgamma(c.alpha - numeric(1, 2)) /
                   (sqrt(Pi) * f.A * tgamma(c.alpha));
        }
        case Kind::sympower_hyp:
            return 0;
        case Kind::flat:
            return flat_edge(c.F, f);
        case Kind::general:  // (sqrt(a)/(pi A)) int_0^a z'(t) / sqrt(t (a - t)) dt
            return sqrt(f.a) / (Pi * f.A) * slope_edge(slope_on(c, f.a));
    }
    return 0;
}

ex native_edge_right(const Component& c, const LocalFrame& f) {
    return c.kind == Kind::flat ? flat_edge(c.F, f) : ex(0);
}

ex native_pressure(const Component& c, const LocalFrame& f) {
    const ex& x = f.x;
    switch (c.kind) {
        case Kind::piece:
            // direct form (theory.md §2): (1/(pi A)) sqrt((a-x)/x) PV int_b^a sqrt(t/(a-t)) z'(t)/(t-x) dt
            return sqrt((f.a - x) / x) / (Pi * f.A) * cauchy_pv(c.q, c.b, f.a, x);
        case Kind::power_hyp:  // (A.7)
            return native_force(c, f) * 2 * c.alpha / (Pi * f.a) * sqrt((f.a - x) / x) *
                   hyp2f1(1, 1 - c.alpha, numeric(3, 2), (f.a - x) / f.a);
        case Kind::sympower_hyp: {  // (A.13), centred coordinate xc = x - l
            // u = 1 - xc^2/l^2 written as x (a - x) / l^2: no cancellation at the edges in double
            const ex l = f.a / 2, u = x * (f.a - x) / pow(l, 2);
            return sympower_force(c, f) * c.alpha / (Pi * l) * sqrt(u) * hyp2f1(1, (2 - c.alpha) / 2, numeric(3, 2), u);
        }
        case Kind::flat:
            return flat_pressure(c.F, f);
        case Kind::general:  // the direct form, PV int_0^a ... dt / (t - x) = PV int_0^1 ... du / (u - x/a)
            return sqrt((f.a - x) / x) / (Pi * f.A) * slope_cauchy(slope_on(c, f.a), x / f.a, 1);
    }
    return 0;
}

ex native_potential(const Component& c, const LocalFrame& f) {
    const ex& w = f.w;
    switch (c.kind) {
        case Kind::piece:
            // (-i/(2 pi A)) (sqrt(w - a)/sqrt(w)) int_b^a sqrt(t/(a-t)) z'(t)/(t-w) dt, principal roots
            return -I / (2 * Pi * f.A) * sqrt(w - f.a) / sqrt(w) * cauchy(c.q, c.b, f.a, w);
        case Kind::power_hyp:  // (A.8)
            return I * native_force(c, f) / (2 * Pi * w) * hyp2f1(c.alpha, numeric(1, 2), c.alpha + 1, f.a / w);
        case Kind::sympower_hyp: {  // (A.14)
            const ex l = f.a / 2, wc = w - l;
            return I * sympower_force(c, f) / (2 * Pi * wc) *
                   hyp2f1(c.alpha / 2, numeric(1, 2), (c.alpha + 2) / 2, pow(l / wc, 2));
        }
        case Kind::flat:
            return flat_potential(c.F, f);
        case Kind::general:
            return -I / (2 * Pi * f.A) * sqrt(w - f.a) / sqrt(w) * slope_cauchy(slope_on(c, f.a), w / f.a, 1);
    }
    return 0;
}

std::optional<ex> native_abel(const Component& c, const LocalFrame& f) {
    const ex& s = f.s;
    switch (c.kind) {
        case Kind::piece: {
            // p'(s) = (1/A) d/ds int_b^s sqrt(x) z'(x)/sqrt(s - x) dx, integrated by parts:
            //       = (1/(A s)) int_b^s sqrt(x) (x z')'/sqrt(s - x) dx + (1/A) q(b) b^{3/2}/(s sqrt(s - b))
            ex p = 0;
            for (int k = 0; k < degree(c); ++k) p += c.q.op(k) * (k + 1) * abel_moment(k, c.b, s);
            p = p / (f.A * s);
            const ex jump = normal(piece_slope(c, c.b));
            if (!jump.is_zero()) p += jump * pow(c.b, numeric(3, 2)) / (f.A * s * sqrt(s - c.b));
            return p;
        }
        case Kind::power_hyp:  // (A.5)
            return power_kappa(c.alpha, f.A) * c.alpha * c.C * pow(s, c.alpha - 1);
        case Kind::sympower_hyp:
            return std::nullopt;
        case Kind::flat:
            return std::nullopt;
        case Kind::general:  // J10: d/ds of the force of the contact (0, s), under the integral sign
            return general_force(c, s, f.A).diff(f.s);
    }
    return std::nullopt;
}

ex piece_growth_density(const Component& c, const LocalFrame& f, bool corrected) {
    // With t = a u both master integrals run over (b/a, 1) with a-free weights, so
    //   d/da sum q_k J_k = (1/a) sum (k+1) q_k J_k + sum q_k' J_k - a r' sqrt(r) q(b)/sqrt(1 - r),
    //   d/da sum q_k E_k = (1/a) sum k q_k E_k     + sum q_k' E_k - r' q(b)/sqrt(r (1 - r)),
    // r = b/a, ' = d/da; J_k = int_b^a x^(k+1/2)/sqrt(a - x) dx, E_k = int_b^a t^k/sqrt(t (a - t)) dt.
    // q(b) = 0 where the piece joins its flat smoothly (a rounding): those terms, singular as
    // b -> a, are then absent instead of cancelling.
    const ex& a = f.a;
    ex J = 0, dJ = 0, E = 0, dE = 0;
    for (int k = 0; k < degree(c); ++k) {
        const ex qk = c.q.op(k), dqk = qk.diff(ex_to<symbol>(a));
        const ex Jk = abel_moment(k, c.b, a);
        J += qk * Jk;
        dJ += ((k + 1) * qk / a + dqk) * Jk;
        if (corrected) {
            const ex Ek = edge_moment(k, c.b, a);
            E += qk * Ek;
            dE += (k * qk / a + dqk) * Ek;
        }
    }
    const ex qb = normal(piece_slope(c, c.b));
    const ex r = c.b / a, dr = normal(r.diff(ex_to<symbol>(a)));  // dr = 0: b = 0, or b fixed at a constant ratio
    if (!qb.is_zero() && !dr.is_zero()) {
        dJ -= a * dr * sqrt(r) * qb / sqrt(1 - r);
        if (corrected) dE -= dr * qb / sqrt(r * (1 - r));
    }
    // P_c = coeff (J - a E [corrected]) / A
    const ex P = (J - (corrected ? a * E : ex(0))) / f.A;
    const ex dP = (dJ - (corrected ? E + a * dE : ex(0))) / f.A;
    return c.coeff.diff(ex_to<symbol>(a)) * P + c.coeff * dP;
}

ex piece_slope(const Component& c, const ex& t) {
    ex r = 0;  // Horner form: no 0^0 at t = 0
    for (int k = degree(c); k-- > 0;) r = r * t + c.q.op(k);
    return r;
}

ex piece_gap(const Component& c, const ex& xi) {
    ex z = 0;
    for (int k = 0; k < degree(c); ++k) z += c.q.op(k) * (pow(xi, k + 1) - pow(c.b, k + 1)) / (k + 1);
    return z;
}

GatedTerm native_gap(const Component& c, const LocalFrame& f, const ex& xi) {
    switch (c.kind) {
        case Kind::piece: {
            // z = int_b^xi q(t) dt: for xi > b, or on the whole line where q is the punch's slope
            // everywhere (the punch continued beyond the contact edges, for the separation check)
            return {c.whole_line ? ex(1) : xi - c.b, piece_gap(c, xi)};
        }
        // C xi^alpha has no real value for xi < 0: continued there by its mirror image C |xi|^alpha
        // (what the polynomial is for even integer alpha)
        case Kind::power_hyp:
            return {1, c.C * pow(abs(xi), c.alpha)};
        case Kind::sympower_hyp:
            return {1, c.C * pow(abs(xi - f.a / 2), c.alpha)};
        case Kind::flat:
            return {1, 0};
        case Kind::general:  // the formula itself, continued beyond the edges as written
            return {1, c.z.subs(c.xi == xi)};
    }
    return {1, 0};
}

ex flat_pressure(const ex& F, const LocalFrame& f) { return F / (Pi * sqrt(f.x) * sqrt(f.a - f.x)); }
ex flat_potential(const ex& F, const LocalFrame& f) { return I * F / (2 * Pi * sqrt(f.w) * sqrt(f.w - f.a)); }
ex flat_edge(const ex& F, const LocalFrame& f) { return F / (Pi * sqrt(f.a)); }

}  // namespace punchline::detail
