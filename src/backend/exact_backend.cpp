#include "punchline/exact_backend.hpp"

#include <cln/cln.h>

#include <algorithm>
#include <functional>
#include <sstream>

#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"
#include "punchline/special.hpp"
#include "runtime/limit_root.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

std::string show(const numeric& v) { return short_number(v); }

constexpr int guard_digits = 15;

numeric ipow10(int e) { return numeric(10).power(numeric(e)); }

}  // namespace

ExactBackend::ExactBackend(Derivation& d, const ValueMap& values, int digits) : d_(d), digits_(digits) {
    Digits = std::max(digits, 17) + guard_digits;
    for (const ParamDecl& p : d.profile().params) {
        auto it = values.find(p.name);
        params_[p.symbol] = it != values.end() ? it->second : p.value;
    }
    if (auto it = values.find("a"); it != values.end()) a_ = it->second;
}

const numeric& ExactBackend::contact_length() const {
    if (!a_) throw UsageError("this field needs the contact length: --set a=VALUE");
    return *a_;
}

numeric ExactBackend::evaluate(const ex& e, const exmap& m, const char* what) {
    const ex exact = e.subs(m);
    if (is_a<numeric>(exact)) return ex_to<numeric>(exact);  // rational inputs stay exact (edges compare exactly)
    const ex v = evalf_special(exact);
    if (!is_a<numeric>(v)) {
        std::ostringstream os;
        os << "cannot evaluate " << what << ": no value for the symbols in " << v;
        throw UsageError(os.str());
    }
    return ex_to<numeric>(v);
}

numeric ExactBackend::sum(const GatedSum& g, const exmap& m, numeric* magnitude) {
    numeric total = 0;
    if (magnitude) *magnitude = 0;
    for (const GatedTerm& t : g) {
        const numeric gate = evaluate(t.gate, m, "a term's support");
        if (!gate.is_real() || !gate.is_positive()) continue;
        const numeric v = evaluate(t.value, m, "a field");
        total += v;
        if (magnitude) *magnitude += abs(v);
    }
    return total;
}

void ExactBackend::check_constraints(const exmap& m) {
    for (const Constraint& c : d_.constraints()) {
        const ex v = evalf_special(c.value.subs(m));
        if (!is_a<numeric>(v)) continue;  // depends on something not fixed yet (checked later)
        const numeric n = ex_to<numeric>(v);
        const bool ok = n.is_real() && (c.strict ? n.is_positive() : !n.is_negative());
        if (!ok) throw AdmissibilityError("non-physical parameter: " + c.message + " (it is " + show(n) + ")");
    }
}

numeric ExactBackend::frame_x0(const numeric& a) { return evaluate(d_.profile().frame_x0, at(a), "the frame x0"); }

numeric ExactBackend::unknown(const numeric& a) {
    const UnknownDecl& u = *d_.profile().unknown;
    const auto key = std::make_pair(a, static_cast<long>(Digits));
    if (auto it = roots_.find(key); it != roots_.end()) return it->second;
    exmap m = params_;
    m[d_.a()] = a;
    check_constraints(m);
    const GatedSum& R = d_.field(FieldKind::residual);
    numeric lo = evaluate(u.lo, m, "the solve interval"), hi = evaluate(u.hi, m, "the solve interval");
    auto where = [&] {
        return "for '" + u.name + "' in (" + show(lo) + ", " + show(hi) + ") at a = " + show(a) + " (" +
               d_.profile().file + ":" + std::to_string(u.where.line) + ")";
    };
    if (!(lo < hi)) throw AdmissibilityError("empty solve interval " + where());
    auto f = [&](const numeric& v) {
        exmap mm = m;
        mm[u.symbol] = v;
        return sum(R, mm).real();
    };
    // Endpoints are often where a rounding just starts; step inside if they are singular.
    auto safe = [&](numeric& v, const numeric& toward) {
        try {
            return f(v);
        } catch (const std::exception&) {
            v = v + (toward - v) * ipow10(-static_cast<int>(Digits) / 2);
            return f(v);
        }
    };
    numeric flo = safe(lo, hi), fhi = safe(hi, lo);
    if (flo.is_zero()) return roots_[key] = lo;
    if (fhi.is_zero()) return roots_[key] = hi;
    if ((flo > 0) == (fhi > 0))
        throw AdmissibilityError("no root of the limit condition K_left = K_right " + where() + ": it is " + show(flo) +
                                 " and " + show(fhi) + " at the ends");
    // to the working precision, by the compiled back end's iteration (runtime/limit_root.hpp)
    const numeric tol = (hi - lo) * ipow10(-static_cast<int>(Digits) + 3);
    auto done = [&](const numeric& l, const numeric& h) { return h - l <= tol; };
    const numeric x = punchline_runtime::illinois(f, lo, hi, flo, fhi, done, 400);
    // kept as the exact rational value of the float root: the contact edges x0(a), x0(a) + a are
    // then exact, and points next to them (quadrature nodes) keep their distance to them
    return roots_[key] = numeric(cln::rational(cln::the<cln::cl_R>(x.to_cl_N())));
}

std::vector<numeric> ExactBackend::pressure_kinks(const numeric& a) {
    const exmap m = at(a);
    const numeric x0 = frame_x0(a);
    std::vector<numeric> out;
    for (const GatedTerm& t : d_.field(FieldKind::gap)) {
        const ex g = t.gate.subs(m).expand();
        if (!g.is_polynomial(d_.x) || g.degree(d_.x) != 1) continue;
        const ex root = (-g.coeff(d_.x, 0) / g.coeff(d_.x, 1)).evalf();
        if (!is_a<numeric>(root) || !ex_to<numeric>(root).is_real()) continue;
        const numeric xi = ex_to<numeric>(root);
        if (xi.is_positive() && xi < a) out.push_back(x0 + xi);
    }
    return out;
}

std::vector<numeric> ExactBackend::dforce_breakpoints(const numeric& a, int samples) {
    // where a term of p'(s) switches on (a rounding reached): sign changes of the gates, bisected;
    // for a 'solve' profile also where its solve interval opens (p'(s) = 0 below it, no contact
    // of that length): a kink that quadratures over s would otherwise converge on slowly
    std::vector<numeric> out;
    if (const auto opening = d_.solve_opening()) {
        // where hi(a) = lo(a), exactly when that is linear in a (as for flat_rounded_asym)
        const ex rise = opening->rise.subs(params_).normal();
        const ex root = is_a<numeric>(rise) && !rise.is_zero() ? opening->root.subs(params_).normal() : ex(0);
        if (is_a<numeric>(root) && ex_to<numeric>(root).is_rational() && ex_to<numeric>(root).is_positive() &&
            ex_to<numeric>(root) < a)
            out.push_back(ex_to<numeric>(root));
    }
    if (d_.profile().unknown && out.empty()) {
        // else bisected between samples, kept on the solvable side: a node of a quadrature over
        // s must not fall where there is no contact of that length
        numeric prev_s = 0;
        bool prev = false;
        for (int i = 1; i <= samples; ++i) {
            const numeric s = a * numeric(i, samples);
            const bool now = solvable(s);
            if (i > 1 && now != prev) {
                numeric lo = prev_s, hi = s;
                for (int it = 0; it < 60; ++it) {
                    const numeric mid = (lo + hi) / 2;
                    (solvable(mid) == now ? hi : lo) = mid;
                }
                out.push_back(now ? hi : lo);
            }
            prev_s = s;
            prev = now;
        }
    }
    const GatedSum& g = d_.field(FieldKind::dforce);
    auto gate = [&](size_t k, const numeric& s) {
        exmap m = at(s);
        m[d_.s] = s;
        return evaluate(g[k].gate, m, "a term's support").real();
    };
    for (size_t k = 0; k < g.size(); ++k) {
        numeric prev_s = 0, prev = 0;
        bool have = false;
        for (int i = 1; i <= samples; ++i) {
            const numeric s = a * numeric(i, samples);
            if (!solvable(s)) continue;
            const numeric v = gate(k, s);
            if (have && (prev > 0) != (v > 0)) {
                numeric lo = prev_s, hi = s;
                for (int it = 0; it < 60; ++it) {
                    const numeric mid = (lo + hi) / 2;
                    ((gate(k, mid) > 0) == (v > 0) ? hi : lo) = mid;
                }
                out.push_back((lo + hi) / 2);
            }
            prev_s = s;
            prev = v;
            have = true;
        }
    }
    std::sort(out.begin(), out.end(), [](const numeric& x, const numeric& y) { return x < y; });
    return out;
}

bool ExactBackend::solvable(const numeric& a, const numeric& margin) {
    const auto& u = d_.profile().unknown;
    if (!u) return true;
    exmap m = params_;
    m[d_.a()] = a;
    return evaluate(u->lo, m, "the solve interval") + margin * a < evaluate(u->hi, m, "the solve interval");
}

exmap ExactBackend::at(const numeric& a) {
    exmap m = params_;
    m[d_.a()] = a;
    check_constraints(m);
    if (d_.profile().unknown) m[d_.profile().unknown->symbol] = unknown(a);
    check_constraints(m);
    return m;
}

void ExactBackend::check_limit_conditions(const exmap& m, const numeric& a) {
    const Profile& p = d_.profile();
    if (!(p.left == Edge::smooth && p.right == Edge::smooth) || p.unknown) return;
    numeric scale;
    const numeric r = sum(d_.field(FieldKind::residual), m, &scale);
    if (abs(r) > scale * ipow10(-static_cast<int>(Digits) + 8) && !r.is_zero())
        throw AdmissibilityError("'edges smooth smooth' cannot hold at a = " + show(a) +
                                 ": the edge factors differ (K_left - K_right = " + show(r) +
                                 "); add a 'solve' unknown that makes them equal");
}

numeric ExactBackend::dforce_once(const numeric& s) {
    if (!s.is_real() || !s.is_positive()) throw UsageError("dforce: s must be > 0");
    exmap m = at(s);
    m[d_.s] = s;
    numeric v = sum(d_.field(FieldKind::dforce), m).real();
    if (const auto& u = d_.profile().unknown; u && !d_.abel_dforce()) {
        // implicit derivative through the unknown: du/da = -R_a / R_u at the root
        if (implicit_dforce_.empty())
            for (const auto& [k, by] : {std::pair{FieldKind::force, u->symbol}, std::pair{FieldKind::residual, d_.a()},
                                        std::pair{FieldKind::residual, u->symbol}}) {
                GatedSum g = d_.partial(k, by);
                for (GatedTerm& t : g) {
                    t.gate = t.gate.subs(d_.a() == d_.s);
                    t.value = t.value.subs(d_.a() == d_.s);
                }
                implicit_dforce_.push_back(std::move(g));
            }
        const numeric Pu = sum(implicit_dforce_[0], m).real();
        const numeric Ra = sum(implicit_dforce_[1], m).real(), Ru = sum(implicit_dforce_[2], m).real();
        v += Pu * (-Ra / Ru);
    }
    return v;
}

numeric ExactBackend::force_once(const numeric& a) {
    if (!a.is_real() || !a.is_positive()) throw UsageError("force: a must be > 0");
    const exmap m = at(a);
    check_limit_conditions(m, a);
    return sum(d_.field(FieldKind::force), m).real();
}

std::pair<numeric, numeric> ExactBackend::edge_factors_once(const numeric& a) {
    if (!a.is_real() || !a.is_positive()) throw UsageError("edge: a must be > 0");
    const exmap m = at(a);
    check_limit_conditions(m, a);
    // A factor cancelled by the regularising flat punch (or by the solved unknown) is zero to the
    // working precision; print it as 0 rather than as rounding noise.
    auto factor = [&](FieldKind k) {
        numeric scale;
        const numeric v = sum(d_.field(k), m, &scale).real();
        return abs(v) <= scale * ipow10(-static_cast<int>(Digits) + 8) ? numeric(0) : v;
    };
    return {factor(FieldKind::edge_left), factor(FieldKind::edge_right)};
}

numeric ExactBackend::pressure_once(const numeric& a, const numeric& xp) {
    exmap m = at(a);
    check_limit_conditions(m, a);
    numeric xi = xp - evaluate(d_.profile().frame_x0, m, "the frame x0");
    // a point within rounding error of an edge is that edge (x0 may be a float when an unknown is solved)
    const numeric edge_tol = a * ipow10(-static_cast<int>(Digits) + 5);
    if (abs(xi) <= edge_tol) xi = 0;
    if (abs(xi - a) <= edge_tol) xi = a;
    if (xi.is_negative() || xi > a) return 0;
    if (xi.is_zero() || xi == a) {
        // at an edge: infinite where the edge is square and its factor nonzero, else 0
        const numeric K = sum(d_.field(xi.is_zero() ? FieldKind::edge_left : FieldKind::edge_right), m).real();
        if (abs(K) <= ipow10(-static_cast<int>(Digits) + 8) * (1 + abs(K))) return 0;
        throw pole_error("pressure: square-edge singularity", 1);
    }
    const GatedSum& p = d_.field(FieldKind::pressure);
    auto f = [&](const numeric& v) {
        m[d_.x] = v;
        return sum(p, m).real();
    };
    try {
        return f(xi);
    } catch (const std::exception&) {
        // A removable singularity of the closed form (e.g. (x - b) log|x - b| where a rounding
        // starts): the limit from both sides, accepted only if it has converged.
        const numeric h = a * ipow10(-(digits_ + 6));
        const numeric v1 = (f(xi + h) + f(xi - h)) / 2, v2 = (f(xi + h / 1000) + f(xi - h / 1000)) / 2;
        if (abs(v1 - v2) <= ipow10(-(digits_ + 1)) * (abs(v2) + 1)) return v2;
        throw pole_error("pressure: singular point", 1);
    }
}

numeric ExactBackend::potential_field(FieldKind k, const numeric& a, const numeric& w) {
    exmap m = at(a);
    check_limit_conditions(m, a);
    const numeric wl = w - evaluate(d_.profile().frame_x0, m, "the frame x0");
    if (wl.imag().is_zero() && !wl.real().is_negative() && wl.real() <= a)
        throw std::domain_error("potential: the contact segment is a branch cut");
    m[d_.w] = wl;
    return sum(d_.field(k), m);
}

numeric ExactBackend::gap_once(const numeric& a, const numeric& xp) {
    exmap m = at(a);
    m[d_.x] = xp - evaluate(d_.profile().frame_x0, m, "the frame x0");
    return sum(d_.field(FieldKind::gap), m).real();
}

numeric ExactBackend::compliance() { return evaluate(d_.A(), params_, "the compliance A"); }

// The closed forms cancel at some extremes (b -> a: O(1) terms for an O((a-b)^{5/2}) force), so a
// value is accepted only when raising the working precision by 20, 40, ... digits no longer
// changes it in the digits that are printed.
std::vector<numeric> ExactBackend::converged_all(const std::function<std::vector<numeric>()>& f,
                                                 const std::vector<numeric>* scale) {
    const long base = Digits;
    const numeric tol = ipow10(-(std::max(digits_, 17) + 2));
    struct Restore {
        long d;
        ~Restore() { Digits = d; }
    } restore{base};
    std::vector<numeric> previous = f();
    std::vector<bool> settled(previous.size(), false);
    // A difference of fields that vanishes exactly (e.g. ux(x) - ux(xref) at mirror-image points)
    // never converges relatively: with a scale, give up after 40 extra digits and call it zero if
    // it is below the rounding noise of its terms.
    const long last = scale ? 40 : 1280;
    for (long extra = 20; extra <= last; extra *= 2) {
        Digits = base + extra;
        const std::vector<numeric> next = f();
        bool all = true;
        for (size_t i = 0; i < next.size(); ++i) {
            const numeric diff = abs(next[i] - previous[i]);
            settled[i] = diff.is_zero() || diff <= abs(next[i]) * tol;
            all = all && settled[i];
        }
        previous = next;
        if (all) return previous;
    }
    for (size_t i = 0; i < previous.size(); ++i) {
        if (settled[i]) continue;
        const numeric noise =
            scale ? (*scale)[i] * ipow10(-static_cast<int>(base) + 8) : ipow10(-static_cast<int>(base) - 1000);
        if (abs(previous[i]) > noise)
            throw std::runtime_error("exact backend: no convergence with increasing precision");
        previous[i] = 0;
    }
    return previous;
}

numeric ExactBackend::converged(const std::function<numeric()>& f) {
    return converged_all([&] { return std::vector<numeric>{f()}; })[0];
}

numeric ExactBackend::dforce(const numeric& s) {
    return converged([&] { return dforce_once(s); });
}
numeric ExactBackend::force(const numeric& a) {
    return converged([&] { return force_once(a); });
}
std::pair<numeric, numeric> ExactBackend::edge_factors(const numeric& a) {
    const std::vector<numeric> k = converged_all([&] {
        const auto f = edge_factors_once(a);
        return std::vector<numeric>{f.first, f.second};
    });
    return {k[0], k[1]};
}
numeric ExactBackend::pressure_at(const numeric& a, const numeric& x) {
    return converged([&] { return pressure_once(a, x); });
}
numeric ExactBackend::pressure(const numeric& x) { return pressure_at(contact_length(), x); }
numeric ExactBackend::gap_at(const numeric& a, const numeric& x) {
    return converged([&] { return gap_once(a, x); });
}
numeric ExactBackend::potential_at(const numeric& a, const numeric& w) {
    return converged([&] { return potential_field(FieldKind::potential, a, w); });
}
numeric ExactBackend::dpotential_at(const numeric& a, const numeric& w) {
    return converged([&] { return potential_field(FieldKind::dpotential, a, w); });
}
numeric ExactBackend::potential(const numeric& x, const numeric& z) {
    if (!z.is_real() || !z.is_negative()) throw UsageError("potential: z must be < 0 (the body is z < 0)");
    return potential_at(contact_length(), x + ex_to<numeric>(I) * z);
}
numeric ExactBackend::dpotential(const numeric& x, const numeric& z) {
    if (!z.is_real() || !z.is_negative()) throw UsageError("potential: z must be < 0 (the body is z < 0)");
    return dpotential_at(contact_length(), x + ex_to<numeric>(I) * z);
}

namespace {

// The abs() of a formula term whose argument changes sign (or vanishes) between the samples inside
// the contact: a ProfileError naming it.
template <class RealAt>
void check_kinks(const Derivation& d, const Component& c, const ex& value, const numeric& a,
                 const std::vector<numeric>& samples, const RealAt& real_at) {
    for (const_preorder_iterator it = value.preorder_begin(); it != value.preorder_end(); ++it) {
        if (!is_a<function>(*it) || ex_to<function>(*it).get_name() != "abs") continue;
        std::optional<numeric> before;
        numeric where = 0;
        for (const numeric& t : samples) {
            const auto v = real_at(it->op(0), t);
            if (!v) break;  // not real: the value check reports it
            if (v->is_zero() || (before && before->is_positive() != v->is_positive())) {
                std::ostringstream arg;
                arg << it->op(0);
                throw ProfileError(
                    d.profile().gap_where,
                    "the formula term '" + c.origin + "' has a kink inside the contact: abs(" + arg.str() +
                        ") changes sign " +
                        (v->is_zero() ? "at xi = " + show(t) : "between xi = " + show(where) + " and " + show(t)) +
                        " (a = " + show(a) +
                        "). Its integrals need a slope that is smooth on the "
                        "contact; write the kink as a primitive (rounded, power) or smooth it");
            }
            before = v, where = t;
        }
    }
}

}  // namespace

// A formula term, its slope and its second derivative (in p'(s)) must be finite on the contact. Sampled at
// the midpoints of 64 cells: a value that is not a finite real number (log or sqrt of a negative
// number), or a denominator that changes sign between two samples (a pole in between; tan is
// written sin/cos so that its poles show in cos) is an error of the profile. So is a kink: an abs()
// whose argument changes sign inside the contact. Its integrals have a slope that is not smooth
// there, where tanh-sinh quadrature does not converge (it would need the kink as a breakpoint).
void ExactBackend::check_formula_terms(const exmap& m, const numeric& a) {
    const int n = 64;
    std::vector<numeric> samples;  // the cells' midpoints
    for (int i = 0; i < n; ++i) samples.push_back(a * numeric(2 * i + 1, 2 * n));
    for (const Component& c : d_.components()) {
        if (c.kind != Component::Kind::general) continue;
        const symbol& xi = ex_to<symbol>(c.xi);
        const ex value = c.z.subs(m), slope = value.diff(xi), curvature = slope.diff(xi);
        auto real_at = [&](const ex& e, const numeric& t) -> std::optional<numeric> {
            try {
                const ex v = evalf_special(e.subs(xi == t));
                if (is_a<numeric>(v) && ex_to<numeric>(v).is_real()) return ex_to<numeric>(v);
            } catch (const std::exception&) {}
            return std::nullopt;
        };
        check_kinks(d_, c, value, a, samples, real_at);
        // a pole of even order changes sign in one of them
        for (const auto& [f, name] : {std::pair{value, "value"}, {slope, "slope"}, {curvature, "second derivative"}}) {
            const std::string what = name;  // a lambda may not capture a structured binding in C++17 (clang says so)
            auto fail = [&](const std::string& where) {
                return ProfileError(d_.profile().gap_where, "the formula term '" + c.origin + "' has no finite real " +
                                                                what + " " + where + " of the contact (a = " + show(a) +
                                                                ")");
            };
            const ex denominator = normal(f.subs(tan(wild()) == sin(wild()) / cos(wild()))).denom();
            std::optional<bool> side;
            numeric before = 0;
            for (const numeric& t : samples) {
                const auto v = real_at(f, t), den = real_at(denominator, t);
                if (!v || !den) throw fail("at xi = " + show(t));
                if (side && *side != den->is_positive())
                    throw fail("between xi = " + show(before) + " and " + show(t) + " (a pole)");
                side = den->is_positive();
                before = t;
            }
        }
    }
}

void ExactBackend::check_admissible(const numeric& a, int samples) {
    const exmap m = at(a);
    check_formula_terms(m, a);
    check_limit_conditions(m, a);
    std::vector<std::pair<numeric, numeric>> values;
    numeric largest = 0;
    for (int i = 0; i < samples; ++i) {
        const numeric s = a * numeric(2 * i + 1, 2 * samples);
        if (!solvable(s)) continue;  // below the first contact length of a 'solve' profile: no growth yet
        numeric v;
        try {
            v = dforce(s);
        } catch (const AdmissibilityError& e) {
            if (!d_.profile().unknown) throw;
            // the unknown is solved at every width the contact grew through, not at a alone
            const std::string name = d_.profile().unknown->name;
            throw AdmissibilityError(std::string(e.what()) + ". The solution at a = " + show(a) +
                                     " superposes every contact width 0 < s < a it grew through, so the interval "
                                     "of '" +
                                     name + "' must hold a root at each of them (p'(s) is checked at " +
                                     std::to_string(samples) +
                                     "): give bounds that follow the contact length, "
                                     "such as (c, a) (an interval empty below a width c means no shorter contact)");
        }
        largest = std::max(largest, abs(v));
        values.emplace_back(s, v);
    }
    for (const auto& [s, v] : values)
        if (v < -largest * ipow10(-digits_))
            throw AdmissibilityError("p'(s) = " + show(v) + " < 0 at s = " + show(s) + " (a = " + show(a) +
                                     "): the flat-punch density must be >= 0, the contact assumption fails");
    if (const numeric P = force(a); !P.is_positive())
        throw AdmissibilityError("P(a) = " + show(P) + " at a = " + show(a) +
                                 ": the punch carries no load at this contact length (no contact of this length)");
}

}  // namespace punchline
