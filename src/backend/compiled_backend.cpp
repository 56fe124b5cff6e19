#include "punchline/compiled_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gauss_legendre.hpp"
#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

namespace {
std::vector<FieldKind> with_dependencies(std::vector<FieldKind> f) {
    // the pressure at a contact edge needs the edge factors, and near a smooth one p'(s)
    if (std::find(f.begin(), f.end(), FieldKind::pressure) != f.end()) {
        f.push_back(FieldKind::edge_left);
        f.push_back(FieldKind::edge_right);
        f.push_back(FieldKind::dforce);
    }
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    return f;
}
}  // namespace

CompiledBackend::CompiledBackend(Derivation& d, const ValueMap& values, std::vector<FieldKind> fields) {
    if (d.profile().unknown)
        throw UsageError("--backend compiled does not handle profiles with a 'solve' unknown yet; use --backend exact");
    for (const ParamDecl& p : d.profile().params) {
        auto it = values.find(p.name);
        P_.push_back((it != values.end() ? it->second : p.value).to_double());
    }
    if (auto it = values.find("a"); it != values.end()) a_ = it->second.to_double();
    const GiNaC::ex x0 = d.profile().frame_x0;
    if (GiNaC::diff(x0, d.a(), 2).is_zero() && d.punch_fixed_in_frame()) {
        GiNaC::exmap m;
        for (const ParamDecl& p : d.profile().params) {
            auto it = values.find(p.name);
            m[p.symbol] = it != values.end() ? it->second : p.value;
        }
        const GiNaC::ex beta = GiNaC::diff(x0, d.a()).subs(m).evalf();
        if (GiNaC::is_a<GiNaC::numeric>(beta)) frame_slope_ = GiNaC::ex_to<GiNaC::numeric>(beta).to_double();
    }
    if (frame_slope_) {  // where a term of p'(s) switches on: roots of gates linear in s
        GiNaC::exmap m;
        for (const ParamDecl& p : d.profile().params) {
            auto it = values.find(p.name);
            m[p.symbol] = it != values.end() ? it->second : p.value;
        }
        for (const GatedTerm& t : d.field(FieldKind::dforce)) {
            const GiNaC::ex g = t.gate.subs(m);
            if (!g.is_polynomial(d.s) || g.degree(d.s) != 1) continue;
            const GiNaC::ex root = (-g.coeff(d.s, 0) / g.coeff(d.s, 1)).evalf();
            if (GiNaC::is_a<GiNaC::numeric>(root) && GiNaC::ex_to<GiNaC::numeric>(root).is_real())
                dforce_breaks_.push_back(GiNaC::ex_to<GiNaC::numeric>(root).to_double());
        }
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
    potential_ = reinterpret_cast<Complex>(sym("pl_potential"));
    dpotential_ = reinterpret_cast<Complex>(sym("pl_dpotential"));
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

double CompiledBackend::dforce(double s) const { return need(dforce_, "dforce")(P_.data(), s); }
double CompiledBackend::force(double a) const { return need(force_, "force")(P_.data(), a); }

std::pair<double, double> CompiledBackend::edge_factors(double a) const {
    return {need(edge_left_, "edge_left")(P_.data(), a), need(edge_right_, "edge_right")(P_.data(), a)};
}

double CompiledBackend::pressure_at(double a, double x) const {
    double xi = x - need(frame_, "frame_x0")(P_.data(), a);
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
    if (frame_slope_ && std::min(xi, a - xi) < 1e-3 * a) {
        const double beta = *frame_slope_;
        // a smooth edge that moves as the contact grows: the left one if beta < 0, the right one
        // if beta > -1 (an edge fixed in the punch frame is square or carries the whole history)
        if ((xi < a - xi && smooth_left_ && beta < 0) || (xi >= a - xi && smooth_right_ && beta > -1))
            return pressure_by_growth(a, xi);
    }
    return need(pressure_, "pressure")(P_.data(), a, xi);
}

double CompiledBackend::pressure_by_growth(double a, double xi) const {
    // Contact at width s: [x0(s), x0(s) + s], x0(s) = x0(a) - beta (a - s). With tau = a - s the
    // flat punch of width s sees the point at distances xi + beta tau (left) and
    // a - xi - (1 + beta) tau (right); the nearer edge closes at tau_max, where its distance is
    // c (tau_max - tau) exactly (no difference of nearby numbers). tau = tau_max (1 - v^2) removes
    // the inverse square root: the integrand is smooth in v.
    const double beta = *frame_slope_;
    const bool left = xi < a - xi;
    const double c = left ? -beta : 1 + beta;          // rate at which the nearer edge closes
    const double tau_max = (left ? xi : a - xi) / c;
    auto dforce = need(dforce_, "dforce");
    auto integral = [&](int n) {
        const QuadratureRule& g = gauss_legendre01(n);
        double sum = 0;
        for (size_t i = 0; i < g.nodes.size(); ++i) {
            const double v = g.nodes[i], tau = tau_max * (1 - v * v);
            const double other = left ? a - xi - (1 + beta) * tau : xi + beta * tau;  // the far edge
            // p'(s) / (pi sqrt(near * other)) dtau, near = c tau_max v^2, dtau = 2 tau_max v dv
            sum += g.weights[i] * dforce(P_.data(), a - tau) * 2 * std::sqrt(tau_max / (c * other));
        }
        return sum / 3.14159265358979323846;
    };
    return integral(24);
}

std::complex<double> CompiledBackend::potential_at(double a, std::complex<double> w) const {
    if (auto v = potential_by_growth(a, w, false)) return *v;
    double out[2];
    const std::complex<double> wl = w - need(frame_, "frame_x0")(P_.data(), a);
    need(potential_, "potential")(P_.data(), a, wl.real(), wl.imag(), out);
    return {out[0], out[1]};
}

std::complex<double> CompiledBackend::dpotential_at(double a, std::complex<double> w) const {
    if (auto v = potential_by_growth(a, w, true)) return *v;
    double out[2];
    const std::complex<double> wl = w - need(frame_, "frame_x0")(P_.data(), a);
    need(dpotential_, "dpotential")(P_.data(), a, wl.real(), wl.imag(), out);
    return {out[0], out[1]};
}

std::optional<std::complex<double>> CompiledBackend::potential_by_growth(double a, std::complex<double> w,
                                                                         bool derivative) const {
    using cd = std::complex<double>;
    if (!frame_slope_) return std::nullopt;
    const double beta = *frame_slope_, x0 = need(frame_, "frame_x0")(P_.data(), a);
    // the nearer edge, if it is smooth, moves with the growth, and w is within 1e-3 a of it
    const cd eps_l = w - x0, eps_r = w - (x0 + a);  // formed once: small and exact to rounding
    const bool left = std::abs(eps_l) < std::abs(eps_r);
    const cd eps = left ? eps_l : eps_r;
    if (std::abs(eps) >= 1e-3 * a || !(left ? smooth_left_ && beta < 0 : smooth_right_ && beta > -1)) return std::nullopt;
    // phi(a, w) = phi(a1, w) + int_{a1}^{a} p'(s) phi_flat(s, w) ds (the growth from a1 to a): at
    // a1 = a - tau0 the edges are 1e-2 a away from w and the closed form is accurate; p'(s) must be
    // smooth on (a1, a), so a1 stays above where a term of p'(s) switches on
    double tau0 = 0.05 * a;
    for (const double b : dforce_breaks_)
        if (b < a) tau0 = std::min(tau0, a - b);
    if (tau0 < 2e-2 * a) return std::nullopt;
    const double a1 = a - tau0;
    cd base;
    {
        double out[2];
        const cd wl = w - need(frame_, "frame_x0")(P_.data(), a1);
        need(derivative ? dpotential_ : potential_, derivative ? "dpotential" : "potential")(P_.data(), a1, wl.real(),
                                                                                        wl.imag(), out);
        base = {out[0], out[1]};
    }
    // At tau = a - s: w - l(s) = eps_l + beta tau, w - r(s) = eps_r + (1 + beta) tau. Sums keep
    // the imaginary part of w as it is (its sign of zero picks the side of a cut on the real axis).
    auto shifted = [](cd e, double d) { return cd(e.real() + d, e.imag()); };
    const double kappa = left ? beta : 1 + beta;
    auto dforce = need(dforce_, "dforce");
    const double pi = 3.14159265358979323846;
    auto integrand = [&](double tau) -> cd {
        const cd nl = shifted(eps_l, beta * tau), nr = shifted(eps_r, (1 + beta) * tau);
        const cd rl = std::sqrt(nl), rr = std::sqrt(nr);
        const cd i(0, 1);
        const cd f = derivative ? -i / (4 * pi) * (1.0 / (nl * rl * rr) + 1.0 / (rl * nr * rr)) : i / (2 * pi * rl * rr);
        return dforce(P_.data(), a - tau) * f;
    };
    // the factor of the nearer edge is singular at tau_s = -eps / kappa, off the real axis by
    // |Im eps| / kappa: composite Gauss-Legendre on intervals halving towards the nearest real
    // point tau_c (each is as long as its distance to tau_c, so tau_s lies at least two
    // half-lengths away and 16 nodes converge to rounding), down to a quarter of the distance to
    // tau_s, then one interval to tau_c
    const cd tau_s = -eps / kappa;
    const double tau_c = std::clamp(tau_s.real(), 0.0, tau0);
    const double dist = std::max(std::abs(tau_s - tau_c), 1e-300);
    const QuadratureRule& g = gauss_legendre01(16);
    auto gl = [&](double lo, double hi) {
        cd sum = 0;
        for (size_t k = 0; k < g.nodes.size(); ++k) sum += g.weights[k] * integrand(lo + (hi - lo) * g.nodes[k]);
        return sum * (hi - lo);
    };
    cd total = 0;
    for (const double side : {-1.0, 1.0}) {
        double far = side < 0 ? tau_c : tau0 - tau_c;  // the length from tau_c to this end
        if (far <= 0) continue;
        for (int level = 0; level < 200 && far > 0; ++level) {
            const double near = far > dist / 4 ? far / 2 : 0;  // the last interval reaches tau_c
            total += side < 0 ? gl(tau_c - far, tau_c - near) : gl(tau_c + near, tau_c + far);
            far = near;
        }
    }
    return base + total;
}

}  // namespace punchline

namespace punchline {

double CompiledBackend::traction_at(double a, double astar, double f, double x) const {
    return f * (pressure_at(a, x) - (astar > 0 ? pressure_at(astar, x) : 0.0));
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
