#include "punchline/compiled_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <cln/cln.h>

#include "gauss_legendre.hpp"
#include "punchline/errors.hpp"
#include "runtime/limit_root.hpp"

namespace punchline {

namespace {
std::vector<FieldKind> with_dependencies(std::vector<FieldKind> f) {
    // the pressure at a contact edge needs the edge factors, and near a smooth one p'(s)
    if (std::find(f.begin(), f.end(), FieldKind::pressure) != f.end()) {
        f.push_back(FieldKind::edge_left);
        f.push_back(FieldKind::edge_right);
        f.push_back(FieldKind::dforce);
    }
    // the potentials near a smooth edge and while the growth is short need p'(s)
    for (const FieldKind k : {FieldKind::potential, FieldKind::dpotential})
        if (std::find(f.begin(), f.end(), k) != f.end()) f.push_back(FieldKind::dforce);
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    return f;
}
}  // namespace

CompiledBackend::CompiledBackend(Derivation& d, const ValueMap& values, std::vector<FieldKind> fields) {
    solve_ = d.profile().unknown.has_value();
    GiNaC::exmap at_values;  // the parameters' values (defaults and overrides)
    for (const ParamDecl& p : d.profile().params) {
        auto it = values.find(p.name);
        const GiNaC::numeric v = it != values.end() ? it->second : p.value;
        at_values[p.symbol] = v;
        P_.push_back(v.to_double());
    }
    auto real_value = [&](const GiNaC::ex& e) -> std::optional<double> {
        const GiNaC::ex v = e.subs(at_values).evalf();
        if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real()) return std::nullopt;
        return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    };
    if (auto it = values.find("a"); it != values.end()) a_ = it->second.to_double();
    compliance_ = real_value(d.A()).value_or(0);
    const GiNaC::ex x0 = d.profile().frame_x0;
    if (GiNaC::diff(x0, d.a(), 2).is_zero() && d.punch_fixed_in_frame()) frame_slope_ = real_value(GiNaC::diff(x0, d.a()));
    if (frame_slope_) {
        // where terms of p'(s) switch on: roots of gates rising linearly in s. If every term has
        // such a gate, p'(s) = 0 below the first and the growth starts there (P = 0), unless a flat
        // punch of its own carries load from the start (square-square profiles)
        bool all_switch_on = true;
        for (const GatedTerm& t : d.field(FieldKind::dforce)) {
            const GiNaC::ex g = t.gate.subs(at_values);
            const auto rise = g.is_polynomial(d.s) && g.degree(d.s) == 1 ? real_value(g.coeff(d.s, 1)) : std::nullopt;
            const auto root = rise ? real_value(-g.coeff(d.s, 0) / g.coeff(d.s, 1)) : std::nullopt;
            if (root && *rise > 0) dforce_breaks_.push_back(*root);
            else all_switch_on = false;  // e.g. a term on from s = 0
        }
        if (all_switch_on && !dforce_breaks_.empty() &&
            !(d.profile().left == Edge::square && d.profile().right == Edge::square)) {
            const double first = *std::min_element(dforce_breaks_.begin(), dforce_breaks_.end());
            if (first > 0) growth_start_ = first;
        }
    }
    if (solve_) {
        // where the solve interval opens: hi(a) = lo(a), when that is linear in a
        const GiNaC::ex gap = (d.profile().unknown->hi - d.profile().unknown->lo).subs(at_values).expand();
        if (gap.is_polynomial(d.a()) && gap.degree(d.a()) == 1)
            if (const auto root = real_value(-gap.coeff(d.a(), 0) / gap.coeff(d.a(), 1)); root && *root > 0)
                solve_start_ = *root;
        derivation_ = &d;
        values_ = values;
    }
    smooth_left_ = d.profile().left == Edge::smooth;
    smooth_right_ = d.profile().right == Edge::smooth;
    fields = with_dependencies(std::move(fields));
    const std::string profile_key = kernel_profile_key(d);
    if (const BuiltinKernels* b = find_builtin_kernels(profile_key)) {
        lib_ = std::make_unique<KernelLibrary>(*b);  // a shipped profile: compiled into the library
    } else {
        std::string key = profile_key;
        for (const FieldKind f : fields) key += std::string("field ") + field_name(f) + "\n";
        lib_ = std::make_unique<KernelLibrary>(key, [&] { return generate_kernels(d, fields); });
    }
    // absent symbols stay null: `need` names the missing field when one is used
    auto sym = [&](const char* name) { return lib_->symbol(name); };
    frame_ = reinterpret_cast<Scalar>(sym("pl_frame_x0"));
    force_ = reinterpret_cast<Scalar>(sym("pl_force"));
    dforce_ = reinterpret_cast<Scalar>(sym("pl_dforce"));
    edge_left_ = reinterpret_cast<Scalar>(sym("pl_edge_left"));
    edge_right_ = reinterpret_cast<Scalar>(sym("pl_edge_right"));
    pressure_ = reinterpret_cast<Point>(sym("pl_pressure"));
    gap_ = reinterpret_cast<Point>(sym("pl_gap"));
    potential_ = reinterpret_cast<Complex>(sym("pl_potential"));
    dpotential_ = reinterpret_cast<Complex>(sym("pl_dpotential"));
    if (solve_) {
        residual_ = reinterpret_cast<Scalar>(sym("pl_residual"));
        solve_lo_ = reinterpret_cast<Scalar>(sym("pl_solve_lo"));
        solve_hi_ = reinterpret_cast<Scalar>(sym("pl_solve_hi"));
        force_du_ = reinterpret_cast<Scalar>(sym("pl_force_du"));
        residual_da_ = reinterpret_cast<Scalar>(sym("pl_residual_da"));
        residual_du_ = reinterpret_cast<Scalar>(sym("pl_residual_du"));
    }
}

namespace {
template <class F>
F need(F f, const char* field) {
    if (!f) throw UsageError(std::string("the compiled kernels were generated without ") + field);
    return f;
}
}  // namespace

double CompiledBackend::contact_length() const {
    if (!a_) throw UsageError("this field needs the contact length: --set a=VALUE");
    return *a_;
}

namespace {
std::mutex ginac_mutex;  // GiNaC and CLN are not thread-safe: one exact evaluation at a time
GiNaC::numeric exact_number(double v) { return GiNaC::numeric(cln::rational(cln::cl_DF(v))); }
}  // namespace

template <class T, class F>
T CompiledBackend::exact(const F& f) const {
    std::lock_guard<std::mutex> lock(ginac_mutex);
    if (!exact_) exact_ = std::make_unique<ExactBackend>(*derivation_, values_, 20);
    const GiNaC::numeric v = f(*exact_);
    if constexpr (std::is_same_v<T, double>) return v.to_double();
    else return {GiNaC::real(v).to_double(), GiNaC::imag(v).to_double()};
}

double CompiledBackend::solve_unknown(double a) const {
    {
        std::lock_guard<std::mutex> lock(roots_mutex_);
        if (auto it = roots_.find(a); it != roots_.end()) return it->second;
    }
    std::vector<double> in = P_;
    in.push_back(0);
    auto f = [&](double u) {
        in.back() = u;
        return need(residual_, "the limit condition")(in.data(), a);
    };
    const double lo = need(solve_lo_, "the solve interval")(in.data(), a), hi = need(solve_hi_, "the solve interval")(in.data(), a);
    const punchline_runtime::LimitRoot r = punchline_runtime::limit_root(f, lo, hi);
    if (r.status == punchline_runtime::RootStatus::empty_interval)
        throw AdmissibilityError("empty solve interval at a = " + std::to_string(a));
    if (r.status == punchline_runtime::RootStatus::no_sign_change)
        throw AdmissibilityError("no root of the limit condition K_left = K_right at a = " + std::to_string(a));
    std::lock_guard<std::mutex> lock(roots_mutex_);
    return roots_[a] = r.u;
}

CompiledBackend::Inputs CompiledBackend::at(double a) const {
    if (!solve_) return {{}, P_.data()};
    Inputs in{P_, nullptr};
    in.own.push_back(solve_unknown(a));
    return in;
}

double CompiledBackend::dforce(double s) const {
    if (near_solve_start(s)) return exact<double>([&](ExactBackend& e) { return e.dforce(exact_number(s)); });
    const Inputs in = at(s);
    double v = need(dforce_, "dforce")(in.get(), s);
    if (solve_)  // the implicit derivative through the unknown: du/da = -R_a / R_u
        v -= need(force_du_, "dP/du")(in.get(), s) * need(residual_da_, "dR/da")(in.get(), s) /
             need(residual_du_, "dR/du")(in.get(), s);
    return v;
}
double CompiledBackend::force(double a) const {
    if (near_solve_start(a)) return exact<double>([&](ExactBackend& e) { return e.force(exact_number(a)); });
    if (short_growth(a) && dforce_) {  // the closed form cancels as (a - b)/a: P = int p'(s) ds
        const double b = *growth_start_;
        std::vector<std::pair<double, double>> kinks;
        for (const double k : dforce_breaks_)
            if (k >= b && k < a) kinks.push_back({k, 0});
        return graded_integral_over<double>([&](double s) { return dforce_(P_.data(), s); }, b, a, kinks);
    }
    return need(force_, "force")(at(a).get(), a);
}

std::pair<double, double> CompiledBackend::edge_factors(double a) const {
    if (near_solve_start(a)) {
        const double l = exact<double>([&](ExactBackend& e) { return e.edge_factors(exact_number(a)).first; });
        return {l, exact<double>([&](ExactBackend& e) { return e.edge_factors(exact_number(a)).second; })};
    }
    const Inputs in = at(a);
    return {need(edge_left_, "edge_left")(in.get(), a), need(edge_right_, "edge_right")(in.get(), a)};
}

double CompiledBackend::pressure_at(double a, double x) const {
    if (near_solve_start(a))
        return exact<double>([&](ExactBackend& e) { return e.pressure_at(exact_number(a), exact_number(x)); });
    const Inputs in = at(a);
    double xi = x - need(frame_, "frame_x0")(in.get(), a);
    const double tol = 64 * std::numeric_limits<double>::epsilon() * a;
    if (std::abs(xi) <= tol) xi = 0;
    if (std::abs(xi - a) <= tol) xi = a;
    if (xi < 0 || xi > a) return 0;
    if (xi == 0 || xi == a) {
        const auto k = edge_factors(a);
        const double K = xi == 0 ? k.first : k.second;
        return std::abs(K) <= 1e-12 * (std::abs(k.first) + std::abs(k.second) + 1e-300) ? 0.0
                                                                                       : std::numeric_limits<double>::infinity();
    }
    if (frame_slope_) {
        const double beta = *frame_slope_;
        // the distances to the edges from punch-frame positions (a - xi would round twice)
        const double x0 = need(frame_, "frame_x0")(P_.data(), a), dl = x - x0, dr = (x0 + a) - x;
        // near a smooth edge that moves as the contact grows (the left one if beta < 0, the right
        // one if beta > -1), or anywhere while the contact has grown little beyond where p'
        // starts (the closed forms cancel as (a - b)/a there)
        const bool near = std::min(dl, dr) < 1e-3 * a &&
                          ((dl < dr && smooth_left_ && beta < 0) || (dl >= dr && smooth_right_ && beta > -1));
        if (near || short_growth(a))
            if (const auto p = pressure_by_growth(a, dl, dr)) return *p;
    }
    return need(pressure_, "pressure")(in.get(), a, xi);
}

std::optional<double> CompiledBackend::pressure_by_growth(double a, double dl, double dr) const {
    // Contact at width s: [x0(s), x0(s) + s], x0(s) = x0(a) - beta (a - s). With tau = a - s the
    // flat punch of width s sees the point at distances dl + beta tau (left) and
    // dr - (1 + beta) tau (right). The growth is integrated back to tau_end: where the point
    // leaves the contact (a distance closes: it is then c (tau_end - tau) exactly, no difference
    // of nearby numbers) or the width below which p' vanishes, whichever comes first.
    // tau = tau_end (1 - v^2) removes the inverse square root: the integrand is smooth in v.
    const double beta = *frame_slope_;
    double tau_end = HUGE_VAL;
    int closing = 0;  // -1: the left distance closes at tau_end, 1: the right one, 0: neither
    if (beta < 0 && dl / -beta < tau_end) tau_end = dl / -beta, closing = -1;
    if (beta > -1 && dr / (1 + beta) < tau_end) tau_end = dr / (1 + beta), closing = 1;
    if (growth_start_ && a - *growth_start_ < tau_end) tau_end = a - *growth_start_, closing = 0;
    if (!(tau_end < HUGE_VAL) || tau_end <= 0) return std::nullopt;
    auto dforce = need(dforce_, "dforce");
    auto integrand = [&](double v) {
        const double tau = tau_end * (1 - v * v);
        const double nl = closing == -1 ? -beta * tau_end * v * v : dl + beta * tau;
        const double nr = closing == 1 ? (1 + beta) * tau_end * v * v : dr - (1 + beta) * tau;
        // p'(s) / (pi sqrt(nl nr)) dtau, dtau = 2 tau_end v dv
        return dforce(P_.data(), a - tau) * 2 * tau_end * v / (3.14159265358979323846 * std::sqrt(nl * nr));
    };
    // where a term of p'(s) switches on among the widths integrated, p' is not smooth: grade there
    std::vector<std::pair<double, double>> kinks;
    for (const double b : dforce_breaks_)
        if (b > a - tau_end && b < a) kinks.push_back({std::sqrt(1 - (a - b) / tau_end), 0});
    if (kinks.empty()) {
        const QuadratureRule& g = gauss_legendre01(24);
        double sum = 0;
        for (size_t i = 0; i < g.nodes.size(); ++i) sum += g.weights[i] * integrand(g.nodes[i]);
        return sum;
    }
    return graded_integral_over<double>(integrand, 0, 1, kinks);
}

std::complex<double> CompiledBackend::closed_potential(double a, std::complex<double> w, bool derivative) const {
    double out[2];
    const Inputs in = at(a);
    const std::complex<double> wl = w - need(frame_, "frame_x0")(in.get(), a);
    need(derivative ? dpotential_ : potential_, derivative ? "dpotential" : "potential")(in.get(), a, wl.real(),
                                                                                    wl.imag(), out);
    return {out[0], out[1]};
}

std::complex<double> CompiledBackend::potential_at(double a, std::complex<double> w) const {
    if (near_solve_start(a))
        return exact<std::complex<double>>([&](ExactBackend& e) {
            return e.potential_at(exact_number(a), exact_number(w.real()) + GiNaC::I * exact_number(w.imag()));
        });
    if (auto v = potential_by_growth(a, w, false)) return *v;
    return closed_potential(a, w, false);
}

std::complex<double> CompiledBackend::dpotential_at(double a, std::complex<double> w) const {
    if (near_solve_start(a))
        return exact<std::complex<double>>([&](ExactBackend& e) {
            return e.dpotential_at(exact_number(a), exact_number(w.real()) + GiNaC::I * exact_number(w.imag()));
        });
    if (auto v = potential_by_growth(a, w, true)) return *v;
    return closed_potential(a, w, true);
}

std::optional<std::complex<double>> CompiledBackend::potential_by_growth(double a, std::complex<double> w,
                                                                         bool derivative) const {
    using cd = std::complex<double>;
    if (!frame_slope_) return std::nullopt;
    const double beta = *frame_slope_, x0 = need(frame_, "frame_x0")(P_.data(), a);
    // w within 1e-3 a of the nearer edge, if that one is smooth and moves with the growth; or any
    // w while the growth is short
    const cd eps_l = w - x0, eps_r = w - (x0 + a);  // formed once: small and exact to rounding
    const bool left = std::abs(eps_l) < std::abs(eps_r);
    const cd eps = left ? eps_l : eps_r;
    const bool shortg = short_growth(a);
    if (!shortg && (std::abs(eps) >= 1e-3 * a || !(left ? smooth_left_ && beta < 0 : smooth_right_ && beta > -1)))
        return std::nullopt;
    // phi(a, w) = phi(a1, w) + int_{a1}^{a} p'(s) phi_flat(s, w) ds (the growth from a1 to a): at
    // a1 = a - tau0 the edges are 1e-2 a away from w and the closed form is accurate (below the
    // first width where p'(s) switches on it is 0, which it also is)
    const double tau0 = shortg ? a - *growth_start_ : 0.05 * a, a1 = a - tau0;
    const cd base = shortg ? cd(0) : closed_potential(a1, w, derivative);  // no load at the growth's start
    // At tau = a - s: w - l(s) = eps_l + beta tau, w - r(s) = eps_r + (1 + beta) tau. Sums keep
    // the imaginary part of w as it is (its sign of zero picks the side of a cut on the real axis).
    auto shifted = [](cd e, double d) { return cd(e.real() + d, e.imag()); };
    auto dforce = need(dforce_, "dforce");
    const double pi = 3.14159265358979323846;
    const cd i(0, 1);
    auto integrand = [&](double tau) -> cd {
        const cd nl = shifted(eps_l, beta * tau), nr = shifted(eps_r, (1 + beta) * tau);
        const cd rl = std::sqrt(nl), rr = std::sqrt(nr);
        const cd f = derivative ? -i / (4 * pi) * (1.0 / (nl * rl * rr) + 1.0 / (rl * nr * rr)) : i / (2 * pi * rl * rr);
        return dforce(P_.data(), a - tau) * f;
    };
    // the factor of each moving edge is singular at tau_s = -eps / kappa, off the real axis by
    // |Im eps| / kappa: graded towards its nearest real point from both sides
    std::vector<std::pair<double, double>> points;
    for (const auto& [e, kappa] : {std::pair<cd, double>{eps_l, beta}, std::pair<cd, double>{eps_r, 1 + beta}}) {
        if (kappa == 0) continue;  // an edge fixed in the punch frame: its factor is constant
        const cd ts = -e / kappa;
        const double tc = std::clamp(ts.real(), 0.0, tau0);
        points.push_back({tc, std::max(std::abs(ts - tc), 1e-300)});
    }
    for (const double b : dforce_breaks_)  // p'(s) is not smooth where a term switches on
        if (b >= a1 && b < a) points.push_back({a - b, 0});
    return base + graded_integral_over<cd>(integrand, 0, tau0, points);
}

}  // namespace punchline

namespace punchline {

double CompiledBackend::traction_at(double a, double astar, double f, double x) const {
    if (astar > 0 && astar < a && frame_slope_ && a - astar < 0.05 * a) {
        // a* -> a: p(a) - p(a*) cancels; it is the growth from a* to a, integrated directly
        const double beta = *frame_slope_, x0 = need(frame_, "frame_x0")(P_.data(), a);
        const double x0s = need(frame_, "frame_x0")(P_.data(), astar);
        if (x > x0s && x < x0s + astar) {  // in the stick zone (in the slip zone p(a*) = 0)
            const double span = a - astar, dl = x - x0, dr = (x0 + a) - x;
            // flat punch of width s = a - tau: distances dl + beta tau, dr - (1 + beta) tau
            auto integrand = [&](double tau) {
                return dforce_(P_.data(), a - tau) /
                       (3.14159265358979323846 * std::sqrt((dl + beta * tau) * (dr - (1 + beta) * tau)));
            };
            // the nearer edge of the stick zone: where a distance vanishes beyond tau = span
            double dist = HUGE_VAL;
            if (beta < 0) dist = std::min(dist, dl / -beta - span);
            if (beta > -1) dist = std::min(dist, dr / (1 + beta) - span);
            std::vector<std::pair<double, double>> points = {{span, std::max(dist, 0.0)}};
            for (const double b : dforce_breaks_)  // p'(s) is not smooth where a term switches on
                if (b > astar && b < a) points.push_back({a - b, 0});
            return f * graded_integral_over<double>(integrand, 0, span, points);
        }
    }
    return f * (pressure_at(a, x) - (astar > 0 ? pressure_at(astar, x) : 0.0));
}

std::vector<double> CompiledBackend::displacement_line(double a, const std::vector<double>& xs) const {
    // as ExactMechanics::displacement_line_once: u relative to the left contact edge
    const Inputs in = at(a);
    const double xl = need(frame_, "frame_x0")(in.get(), a), xr = xl + a;
    auto gap = [&](double x) { return need(gap_, "gap")(in.get(), a, x - xl); };
    const double zl = gap(xl);
    auto slope = [&](double t) { return -2 * compliance_ * potential_at(a, {t, 0.0}).imag(); };
    std::vector<size_t> order(xs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return xs[i] < xs[j]; });
    std::vector<double> out(xs.size());
    // outside: march outwards from each edge; the slope has a square-root (smooth edge) or
    // inverse square-root (square edge) singularity at the edge, graded towards
    double at = xr, value = -(gap(xr) - zl);
    for (const size_t k : order) {
        if (xs[k] <= xr) continue;
        value += graded_integral_over<double>(slope, at, xs[k], {{xr, 0}});
        at = xs[k];
        out[k] = value;
    }
    at = xl;
    value = 0;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const size_t k = *it;
        if (xs[k] >= xl) continue;
        value -= graded_integral_over<double>(slope, xs[k], at, {{xl, 0}});
        at = xs[k];
        out[k] = value;
    }
    for (size_t k = 0; k < xs.size(); ++k)
        if (xs[k] >= xl && xs[k] <= xr) out[k] = -(gap(xs[k]) - zl);  // the gap relation (J7)
    return out;
}

std::vector<double> CompiledBackend::relative_line(double a, double astar, double f, const std::vector<double>& xs,
                                                   double xref) const {
    std::vector<double> pts = xs;
    pts.push_back(xref);
    const std::vector<double> u = displacement_line(a, pts);
    const std::vector<double> us = astar > 0 ? displacement_line(astar, pts) : std::vector<double>(pts.size(), 0.0);
    std::vector<double> r(xs.size());
    for (size_t k = 0; k < xs.size(); ++k) r[k] = f * ((u[k] - u.back()) - (us[k] - us.back()));
    return r;
}

std::array<double, 4> CompiledBackend::stress_at(double a, double astar, double f, double x, double z, double nu,
                                                 bool plane_strain) const {
    using cd = std::complex<double>;
    const cd w(x, z), wbar(x, -z), i(0, 1);
    // the total potential (1 + i f) phi(a) - i f phi(a*) (J22) and its derivative
    auto total = [&](bool derivative, cd at) {
        auto one = [&](double len) { return derivative ? dpotential_at(len, at) : potential_at(len, at); };
        cd r = one(a);
        if (f != 0) {
            r *= 1.0 + i * f;
            if (astar > 0) r -= i * f * one(astar);
        }
        return r;
    };
    const cd phi = total(false, w), dphi = total(true, w), phibar = std::conj(total(false, wbar));
    const double c1 = 2 * phi.real();
    const cd d1 = (std::conj(w) - w) * dphi - phibar - phi;
    const double mean = plane_strain ? (1 - 2 * nu) * c1 : c1;
    return {c1 - d1.real(), c1 + d1.real(), d1.imag(), std::sqrt(mean * mean + 3 * std::norm(d1))};
}

}  // namespace punchline
