#include "punchline/compiled_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

namespace {
std::vector<FieldKind> with_dependencies(std::vector<FieldKind> f) {
    // the pressure at a contact edge needs the edge factors
    if (std::find(f.begin(), f.end(), FieldKind::pressure) != f.end()) {
        f.push_back(FieldKind::edge_left);
        f.push_back(FieldKind::edge_right);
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
    return need(pressure_, "pressure")(P_.data(), a, xi);
}

std::complex<double> CompiledBackend::potential_at(double a, std::complex<double> w) const {
    double out[2];
    const std::complex<double> wl = w - need(frame_, "frame_x0")(P_.data(), a);
    need(potential_, "potential")(P_.data(), a, wl.real(), wl.imag(), out);
    return {out[0], out[1]};
}

std::complex<double> CompiledBackend::dpotential_at(double a, std::complex<double> w) const {
    double out[2];
    const std::complex<double> wl = w - need(frame_, "frame_x0")(P_.data(), a);
    need(dpotential_, "dpotential")(P_.data(), a, wl.real(), wl.imag(), out);
    return {out[0], out[1]};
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
