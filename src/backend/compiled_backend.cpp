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
    std::string key = d.profile().text + "\n";
    for (const auto& [name, v] : d.fixed_parameters()) key += "fixed " + name + "=" + format_number(v, 40) + "\n";
    for (const FieldKind f : fields) key += std::string("field ") + field_name(f) + "\n";
    lib_ = std::make_unique<KernelLibrary>(key, [&] { return generate_kernels(d, fields); });
    frame_ = get<double (*)(const double*, double)>("pl_frame_x0");
}

template <class F>
F CompiledBackend::get(const char* name) const {
    void* s = lib_->symbol(name);
    if (!s) throw UsageError(std::string("the compiled kernels have no ") + name);
    return reinterpret_cast<F>(s);
}

double CompiledBackend::contact_length() const {
    if (!a_) throw UsageError("this field needs the contact length: --set a=VALUE");
    return *a_;
}

double CompiledBackend::dforce(double s) const { return get<double (*)(const double*, double)>("pl_dforce")(P_.data(), s); }
double CompiledBackend::force(double a) const { return get<double (*)(const double*, double)>("pl_force")(P_.data(), a); }

std::pair<double, double> CompiledBackend::edge_factors(double a) const {
    return {get<double (*)(const double*, double)>("pl_edge_left")(P_.data(), a),
            get<double (*)(const double*, double)>("pl_edge_right")(P_.data(), a)};
}

double CompiledBackend::pressure_at(double a, double x) const {
    double xi = x - frame_(P_.data(), a);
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
    return get<double (*)(const double*, double, double)>("pl_pressure")(P_.data(), a, xi);
}

std::complex<double> CompiledBackend::potential_at(double a, std::complex<double> w) const {
    double out[2];
    const std::complex<double> wl = w - frame_(P_.data(), a);
    get<void (*)(const double*, double, double, double, double*)>("pl_potential")(P_.data(), a, wl.real(), wl.imag(), out);
    return {out[0], out[1]};
}

std::complex<double> CompiledBackend::dpotential_at(double a, std::complex<double> w) const {
    double out[2];
    const std::complex<double> wl = w - frame_(P_.data(), a);
    get<void (*)(const double*, double, double, double, double*)>("pl_dpotential")(P_.data(), a, wl.real(), wl.imag(), out);
    return {out[0], out[1]};
}

}  // namespace punchline
