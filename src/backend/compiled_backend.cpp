#include "punchline/compiled_backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <cln/cln.h>

#include "kernel_generator.hpp"
#include "punchline/errors.hpp"
#include "runtime/simd_double.hpp"
#include "runtime/gauss_legendre.hpp"
#include "runtime/growth_double.hpp"
#include "runtime/limit_root.hpp"
#include "runtime/coulomb.hpp"
#include "runtime/panels_double.hpp"
#include "runtime/march.hpp"
#include "runtime/mechanics_double.hpp"
#include "runtime/stresses.hpp"
#include "runtime/routes_double.hpp"

namespace punchline {

namespace rt = punchline_runtime;

namespace {
std::vector<FieldKind> with_dependencies(std::vector<FieldKind> f) {
    // the pressure at a contact edge needs the edge factors, and near a smooth one p'(s)
    if (std::find(f.begin(), f.end(), FieldKind::pressure) != f.end()) {
        f.push_back(FieldKind::edge_left);
        f.push_back(FieldKind::edge_right);
        f.push_back(FieldKind::dforce);
    }
    // displacements (the gap, with the potential outside) take the square-edge singularity of
    // the slope out analytically, with its edge factor
    if (std::find(f.begin(), f.end(), FieldKind::gap) != f.end()) {
        f.push_back(FieldKind::edge_left);
        f.push_back(FieldKind::edge_right);
        f.push_back(FieldKind::pressure);  // the coupling terms: the force left of a point
        f.push_back(FieldKind::dforce);
    }
    // the force and the potentials while the growth is short (and the potentials near a smooth
    // edge) need p'(s)
    for (const FieldKind k : {FieldKind::force, FieldKind::potential, FieldKind::dpotential})
        if (std::find(f.begin(), f.end(), k) != f.end()) f.push_back(FieldKind::dforce);
    std::sort(f.begin(), f.end());
    f.erase(std::unique(f.begin(), f.end()), f.end());
    return f;
}
}  // namespace

namespace {
Profile with_quadrature_tolerance(Profile p) {
    p.add_quadrature_tolerance();
    return p;
}
}  // namespace

QuadratureRoutes::QuadratureRoutes(const Profile& p, const ValueMap& v, std::optional<double> tol)
    : derivation(with_quadrature_tolerance(p), v, Routes::quadrature), values(v) {
    if (tol) values[quadrature_tolerance_name] = GiNaC::numeric(cln::rational(cln::cl_DF(*tol)));
}

CompiledBackend::CompiledBackend(Derivation& d, const ValueMap& values, std::vector<FieldKind> fields,
                                 const CompiledBackend* same_kernels) {
    solve_ = d.profile().unknown.has_value();
    left_square_ = d.profile().left == Edge::square;
    right_square_ = d.profile().right == Edge::square;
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
    if (const auto slope = d.growth_frame_slope())
        if (const auto beta = real_value(*slope)) {
            // where terms of p'(s) switch on (roots of gates rising linearly in s)
            std::vector<std::pair<double, double>> gates;
            for (const auto& line : d.dforce_switch_on()) {
                const auto root = line ? real_value(line->root) : std::nullopt;
                const auto rise = line ? real_value(line->rise) : std::nullopt;
                gates.push_back({root.value_or(NAN), rise.value_or(NAN)});
            }
            growth_ = std::make_shared<const punchline_runtime::Growth>(punchline_runtime::make_growth(
                *beta, gates, d.profile().left == Edge::square && d.profile().right == Edge::square,
                d.profile().left == Edge::smooth, d.profile().right == Edge::smooth));
        }
    if (solve_) {
        // where the solve interval opens: hi(a) = lo(a), when that is linear in a
        if (const auto opening = d.solve_opening())
            if (const auto rise = real_value(opening->rise); rise && *rise != 0)
                if (const auto root = real_value(opening->root); root && *root > 0) solve_start_ = *root;
    }
    derivation_ = &d;  // for the exact fallbacks
    values_ = values;
    // kinks of the pressure (the gap's gates linear in x), as lines in a and the unknown
    if (std::find(fields.begin(), fields.end(), FieldKind::gap) != fields.end()) {
        const GiNaC::symbol& ua = d.a();
        for (const GiNaC::ex& kink : d.pressure_kinks()) {
            const GiNaC::ex root = GiNaC::normal(kink.subs(at_values)).expand();
            std::vector<GiNaC::symbol> vars = {ua};
            if (solve_) vars.push_back(d.profile().unknown->symbol);
            std::array<double, 3> line{0, 0, 0};
            GiNaC::ex rest = root;
            bool linear = true;
            for (size_t i = 0; i < vars.size() && linear; ++i) {
                linear = rest.is_polynomial(vars[i]) && rest.degree(vars[i]) <= 1;
                if (!linear) break;
                const auto c = real_value(rest.coeff(vars[i], 1));
                linear = c.has_value();
                if (linear) line[i + 1] = *c;
                rest = rest.coeff(vars[i], 0);
            }
            const auto c0 = linear ? real_value(rest) : std::nullopt;
            if (!c0) kinks_linear_ = false;
            else line[0] = *c0, kink_lines_.push_back(line);
        }
    }
    fields = with_dependencies(std::move(fields));
    const std::string profile_key = kernel_profile_key(d);
    if (same_kernels) {
        lib_ = same_kernels->lib_;
    } else if (const BuiltinKernels* b = find_builtin_kernels(profile_key)) {
        lib_ = std::make_shared<KernelLibrary>(*b);  // a shipped profile: compiled into the library
    } else {
        lib_ = std::make_shared<KernelLibrary>(kernel_request(d, fields));
    }
    // absent symbols stay null: `need` names the missing field when one is used
    auto sym = [&](Kernel k, size_t j = 0) { return lib_->symbol(kernel_name(k, j).c_str()); };
    frame_ = reinterpret_cast<Scalar>(sym(Kernel::frame_x0));
    force_ = reinterpret_cast<Scalar>(sym(Kernel::force));
    dforce_ = reinterpret_cast<Scalar>(sym(Kernel::dforce));
    dforce_block_ = reinterpret_cast<DensityBlock>(sym(Kernel::dforce_block));
    // the density from the growth's start: the kernel whose width is where the growth starts (the
    // kernels number their widths in the order of the process that generated them)
    if (growth_ && growth_->has_start) {
        double best = HUGE_VAL;
        for (size_t j = 0;; ++j) {
            const auto start = reinterpret_cast<Scalar>(sym(Kernel::dforce_start, j));
            if (!start) break;
            const double off = std::abs(start(P_.data(), growth_->start) - growth_->start);
            if (off < best && off <= 1e-12 * growth_->start) {
                best = off;
                from_start_ = reinterpret_cast<Scalar>(sym(Kernel::dforce_from_start, j));
                from_start_block_ = reinterpret_cast<DensityBlock>(sym(Kernel::dforce_from_start_block, j));
            }
        }
    }
    edge_left_ = reinterpret_cast<Scalar>(sym(Kernel::edge_left));
    edge_right_ = reinterpret_cast<Scalar>(sym(Kernel::edge_right));
    pressure_ = reinterpret_cast<Point>(sym(Kernel::pressure));
    pressure_block_ = reinterpret_cast<Block>(sym(Kernel::pressure_block));
    shift_outside_ = reinterpret_cast<decltype(shift_outside_)>(lib_->symbol(shift_outside_entry));
    any_nan_ = reinterpret_cast<decltype(any_nan_)>(lib_->symbol(any_nan_entry));
    coulomb_ = reinterpret_cast<decltype(coulomb_)>(lib_->symbol(coulomb_entry));
    chebyshev_ = reinterpret_cast<decltype(chebyshev_)>(lib_->symbol(chebyshev_entry));
    gap_ = reinterpret_cast<Point>(sym(Kernel::gap));
    gap_block_ = reinterpret_cast<Block>(sym(Kernel::gap_block));
    potential_ = reinterpret_cast<Complex>(sym(Kernel::potential));
    potential_block_ = reinterpret_cast<Block2>(sym(Kernel::potential_block));
    dpotential_block_ = reinterpret_cast<Block2>(sym(Kernel::dpotential_block));
    potentials_block_ = reinterpret_cast<Block2>(sym(Kernel::potentials_block));
    dpotential_ = reinterpret_cast<Complex>(sym(Kernel::dpotential));
    if (solve_) {
        residual_ = reinterpret_cast<Scalar>(sym(Kernel::residual));
        solve_lo_ = reinterpret_cast<Scalar>(sym(Kernel::solve_lo));
        solve_hi_ = reinterpret_cast<Scalar>(sym(Kernel::solve_hi));
        force_du_ = reinterpret_cast<Scalar>(sym(Kernel::force_du));
        residual_da_ = reinterpret_cast<Scalar>(sym(Kernel::residual_da));
        residual_du_ = reinterpret_cast<Scalar>(sym(Kernel::residual_du));
    }
}

// libpunchline's loops around the block kernels, or the kernel module's where it has them
rt::LaneLoops CompiledBackend::lane_loops() const {
    rt::LaneLoops l;
    if (shift_outside_) l.shift_outside = shift_outside_;
    if (any_nan_) l.any_nan = any_nan_;
    if (coulomb_) l.coulomb_difference = coulomb_;
    if (chebyshev_) l.chebyshev_series = chebyshev_;
    return l;
}

namespace {

template <class F>
F need(F f, const char* field) {
    if (!f) throw UsageError(std::string("the compiled kernels were generated without ") + field);
    return f;
}
}  // namespace

double CompiledBackend::frame_x0(double a) const { return need(frame_, "frame_x0")(at(a).get(), a); }

// The compiled fields as the runtime's mechanics read them (runtime/mechanics_double.hpp).
struct CompiledBackend::MechanicsFields {
    const CompiledBackend* b;
    double frame_x0(double a) const { return b->frame_x0(a); }
    void pressure_line(double a, const double* x, double* out, size_t n) const { b->pressure_line(a, x, out, n); }
    void pressure_nodes(double a, const double* x, double* out, size_t n) const {
        b->pressure_line(a, x, out, n, true);
    }
    double force(double a) const { return b->force(a); }
    std::pair<double, double> edge_factors(double a) const { return b->edge_factors(a); }
    void potentials(double a, const std::complex<double>* w, std::complex<double>* phi, size_t n) const {
        b->potentials_line(a, w, phi, nullptr, n);
    }
    void potential_nodes(double a, const std::complex<double>* w, std::complex<double>* phi, size_t n) const {
        b->potentials_line(a, w, phi, nullptr, n, true);
    }
    void gap_line(double a, const double* xi, double* out, size_t n) const {
        const Inputs in = b->at(a);
        const Point gap = need(b->gap_, "gap");
        auto block = [&](const double* x, double* v, size_t m) {
            if (b->gap_block_) b->gap_block_(in.get(), a, x, v, static_cast<long>(m));
            else std::fill(v, v + m, std::numeric_limits<double>::quiet_NaN());  // the point kernel
        };
        rt::real_block(
            block, [&](double x) { return gap(in.get(), a, x); }, xi, out, n, b->lane_loops());
    }
    std::vector<double> pressure_kinks(double a) const { return b->pressure_kinks(a); }
    bool has_contact(double len) const { return b->has_contact(len); }
    const rt::Growth* growth() const { return b->dforce_ ? b->growth_.get() : nullptr; }
    double density(double sigma) const { return b->growth_density(sigma); }
    void density(const double* sigma, double* out, size_t n) const { b->growth_densities(sigma, out, n); }
    double compliance() const { return b->compliance_; }
    bool left_square() const { return b->left_square_; }
    bool right_square() const { return b->right_square_; }
};

double CompiledBackend::contact_length() const {
    if (!a_) throw UsageError("this field needs the contact length: --set a=VALUE");
    return *a_;
}

namespace {
std::mutex ginac_mutex;  // GiNaC and CLN are not thread-safe: one exact evaluation at a time
GiNaC::numeric exact_number(double v) { return GiNaC::numeric(cln::rational(cln::cl_DF(v))); }
}  // namespace

template <class F>
auto CompiledBackend::exact(const F& f) const {
    std::lock_guard<std::mutex> lock(ginac_mutex);
    if (!exact_) exact_ = std::make_unique<ExactBackend>(*derivation_, values_, 20);
    return f(*exact_);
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
    const double lo = need(solve_lo_, "the solve interval")(in.data(), a),
                 hi = need(solve_hi_, "the solve interval")(in.data(), a);
    const punchline_runtime::LimitRoot r = punchline_runtime::limit_root(f, lo, hi);
    if (r.status == punchline_runtime::RootStatus::empty_interval)
        throw AdmissibilityError("empty solve interval at a = " + std::to_string(a));
    if (r.status == punchline_runtime::RootStatus::no_sign_change)
        throw AdmissibilityError("no root of the limit condition K_left = K_right at a = " + std::to_string(a));
    std::lock_guard<std::mutex> lock(roots_mutex_);
    return roots_[a] = r.u;
}

bool CompiledBackend::has_contact(double len) const {
    if (!(len > 0)) return false;
    if (!solve_) return true;
    std::vector<double> in = P_;  // the interval's bounds do not depend on the unknown
    in.push_back(0);
    return need(solve_lo_, "the solve interval")(in.data(), len) <
           need(solve_hi_, "the solve interval")(in.data(), len);
}

CompiledBackend::Inputs CompiledBackend::at(double a) const {
    if (!solve_) return {{}, P_.data()};
    Inputs in{P_, nullptr};
    in.own.push_back(solve_unknown(a));
    return in;
}

double CompiledBackend::dforce(double s) const {
    if (near_solve_start(s)) return exact([&](ExactBackend& e) { return e.dforce(exact_number(s)).to_double(); });
    const Inputs in = at(s);
    double v = need(dforce_, "dforce")(in.get(), s);
    if (solve_)  // the implicit derivative through the unknown: du/da = -R_a / R_u
        v -= need(force_du_, "dP/du")(in.get(), s) * need(residual_da_, "dR/da")(in.get(), s) /
             need(residual_du_, "dR/du")(in.get(), s);
    return v;
}
double CompiledBackend::growth_density(double sigma) const {
    if (from_start_) return from_start_(P_.data(), sigma);
    return need(dforce_, "dforce")(P_.data(), growth_->origin() + sigma);
}

void CompiledBackend::growth_densities(const double* sigma, double* out, size_t n) const {
    if (!(from_start_ ? from_start_block_ : dforce_block_) || n < 2) {
        for (size_t i = 0; i < n; ++i) out[i] = growth_density(sigma[i]);
        return;
    }
    rt::block_densities(
        from_start_ ? from_start_block_ : nullptr, dforce_block_, P_.data(), growth_->origin(),
        [&](double v) { return growth_density(v); }, sigma, out, n);
}

double CompiledBackend::force(double a) const {
    if (near_solve_start(a)) return exact([&](ExactBackend& e) { return e.force(exact_number(a)).to_double(); });
    if (growth_ && growth_->short_growth(a) && dforce_)  // the closed form cancels as (a - b)/a: P = int p'(s) ds
        return punchline_runtime::force_by_growth([&](double sigma) { return growth_density(sigma); }, *growth_, a);
    return need(force_, "force")(at(a).get(), a);
}

double CompiledBackend::tforce(double a, double astar, double f) const {
    MechanicsFields F{this};
    return rt::tforce(F, a, astar, f);
}

std::pair<double, double> CompiledBackend::edge_factors(double a) const {
    if (near_solve_start(a))
        return exact([&](ExactBackend& e) {
            const auto k = e.edge_factors(exact_number(a));
            return std::pair{k.first.to_double(), k.second.to_double()};
        });
    const Inputs in = at(a);
    return {need(edge_left_, "edge_left")(in.get(), a), need(edge_right_, "edge_right")(in.get(), a)};
}

double CompiledBackend::pressure_at(double a, double x) const {
    double p;
    pressure_line(a, &x, &p, 1);
    return p;
}

void CompiledBackend::pressure_line(double a, const double* xs, double* out, size_t n, bool nodes) const {
    auto exact_at = [&](double x) {
        return exact([&](ExactBackend& e) { return e.pressure_at(exact_number(a), exact_number(x)).to_double(); });
    };
    if (near_solve_start(a)) {
        for (size_t i = 0; i < n; ++i) out[i] = exact_at(xs[i]);
        return;
    }
    const Inputs in = at(a);
    rt::PressureLine line;
    line.a = a;
    line.loops = lane_loops();
    line.x0 = need(frame_, "frame_x0")(in.get(), a);
    line.growth = growth_.get();
    line.nodes = nodes;
    // within 1e-3 a of a smooth edge the closed form cancels (1/sqrt terms summing to a sqrt: a
    // tilted Hertz profile at 1e-9 a, 1e-11 of the scale); without a growth route: exact there,
    // but for a quadrature's nodes (PressureLine::nodes)
    if (!growth_ && !nodes) {
        line.special_left = left_square_ ? 0 : rt::near_edge * a;
        line.special_right = right_square_ ? 0 : rt::near_edge * a;
    }
    std::optional<std::pair<double, double>> k;  // the edge factors, once a point is at an edge
    auto special = [&](double x, double xi) -> std::optional<double> {
        if (!nodes && near_smooth_edge_without_growth(a, line.x0, x, rt::near_edge)) return exact_at(x);
        if (xi != 0 && xi != a) return std::nullopt;
        // at an edge: 0 where its factor vanishes (smooth), else the square-root singularity
        if (!k) k = edge_factors(a);
        const double K = xi == 0 ? k->first : k->second;
        return std::abs(K) <= 1e-12 * (std::abs(k->first) + std::abs(k->second) + 1e-300)
                   ? 0.0
                   : std::numeric_limits<double>::infinity();
    };
    const Point point = need(pressure_, "pressure");
    auto block = [&](const double* xi, double* v, size_t m) {
        if (pressure_block_) pressure_block_(in.get(), a, xi, v, static_cast<long>(m));
        else std::fill(v, v + m, std::numeric_limits<double>::quiet_NaN());  // the point kernel
    };
    rt::pressure_line(
        line, block, [&](double xi) { return point(in.get(), a, xi); }, special, Density{this}, xs, out, n);
}

bool CompiledBackend::near_smooth_edge_without_growth(double a, double x0, std::complex<double> w,
                                                      double radius) const {
    if (growth_) return false;                  // the growth superposition holds there
    const double r2 = radius * a * radius * a;  // squared distances: no square root per point
    return (!left_square_ && std::norm(w - x0) < r2) || (!right_square_ && std::norm(w - (x0 + a)) < r2);
}

bool CompiledBackend::potential_needs_exact(double a, double x0, std::complex<double> w) const {
    // without a growth route (a 'solve' profile, a punch that moves in its frame), within 1e-2 a
    // of a smooth edge the closed-form potentials cancel (a 'solve' profile at 1e-9 a: 2e-8 of
    // phi, 4e-4 of phi'; a tilted Hertz profile at 1e-15 a: 6% of phi, and NaN closer)
    return near_solve_start(a) || near_smooth_edge_without_growth(a, x0, w, 1e-2);
}

std::complex<double> CompiledBackend::exact_potential(double a, std::complex<double> w, bool derivative) const {
    return exact([&](ExactBackend& e) {
        const GiNaC::numeric ea = exact_number(a);
        GiNaC::numeric ew = exact_number(w.real()) + GiNaC::I * exact_number(w.imag());
        if (w.imag() == 0) {
            // a point on the real axis next to an edge that the double-precision frame puts outside
            // the contact may lie a few ulps inside the exact one: the value just outside it
            const GiNaC::numeric x0 = e.frame_x0(ea), x1 = x0 + ea,
                                 off = ea * GiNaC::numeric(1, 1000000) * GiNaC::numeric(1, 1000000000000000LL);
            if (ew >= x0 && ew <= x1) ew = abs(ew - x0) < abs(ew - x1) ? x0 - off : x1 + off;
        }
        const GiNaC::numeric v = derivative ? e.dpotential_at(ea, ew) : e.potential_at(ea, ew);
        return std::complex<double>(GiNaC::real(v).to_double(), GiNaC::imag(v).to_double());
    });
}

std::complex<double> CompiledBackend::potential_value(double a, std::complex<double> w, bool derivative) const {
    std::complex<double> v;
    potential_line(a, &w, &v, 1, derivative);
    return v;
}

void CompiledBackend::potential_line(double a, const std::complex<double>* ws, std::complex<double>* out, size_t n,
                                     bool derivative) const {
    potentials_line(a, ws, derivative ? nullptr : out, derivative ? out : nullptr, n);
}

void CompiledBackend::potentials_line(double a, const std::complex<double>* ws, std::complex<double>* phi,
                                      std::complex<double>* dphi, size_t n, bool nodes) const {
    using cd = std::complex<double>;
    rt::PotentialLine line;
    line.a = a;
    line.nodes = nodes;
    // right past a 'solve' profile's start every point is exact: no unknown or frame in double
    const bool all_exact = near_solve_start(a);
    line.x0 = all_exact ? 0.0 : frame_x0(a);
    line.growth = growth_.get();
    const Inputs in = all_exact ? Inputs{{}, P_.data()} : at(a);
    rt::PotentialKernels k;
    k.inputs = in.get();
    k.frame = need(frame_, "frame_x0");
    if (phi) need(potential_, "potential");
    if (dphi) need(dpotential_, "dpotential");
    k.both = potentials_block_, k.value = potential_block_, k.derivative = dpotential_block_;
    k.value_point = potential_, k.derivative_point = dpotential_;
    // at a quadrature's nodes next to a smooth edge the closed forms hold (PotentialLine::nodes)
    auto special = [&](cd w, bool derivative) -> std::optional<cd> {
        if (nodes ? !all_exact : !potential_needs_exact(a, line.x0, w)) return std::nullopt;
        return exact_potential(a, w, derivative);
    };
    rt::potentials_line(line, k, special, Density{this}, ws, phi, dphi, n);
}

std::complex<double> CompiledBackend::potential_at(double a, std::complex<double> w) const {
    return potential_value(a, w, false);
}

std::complex<double> CompiledBackend::dpotential_at(double a, std::complex<double> w) const {
    return potential_value(a, w, true);
}

}  // namespace punchline

namespace punchline {

double CompiledBackend::traction_at(double a, double astar, double f, double x) const {
    double q;
    traction_line(a, astar, f, &x, &q, 1);
    return q;
}

void CompiledBackend::traction_line(double a, double astar, double f, const double* xs, double* out, size_t n) const {
    MechanicsFields F{this};
    rt::traction_line(F, a, astar, f, xs, out, n, lane_loops());
}

std::vector<double> CompiledBackend::pressure_kinks(double a) const {
    std::vector<double> out;
    if (!kinks_linear_) {
        const std::vector<GiNaC::numeric> k = exact([&](ExactBackend& e) { return e.pressure_kinks(exact_number(a)); });
        const double x0 = frame_x0(a);
        for (const GiNaC::numeric& v : k) out.push_back(v.to_double() - x0);
        return out;
    }
    const double u = solve_ ? solve_unknown(a) : 0.0;
    for (const auto& [r0, r1, r2] : kink_lines_)
        if (const double xi = r0 + r1 * a + r2 * u; xi > 0 && xi < a) out.push_back(xi);
    return out;
}

std::vector<double> CompiledBackend::cumulative_force(double len, const std::vector<double>& xs) const {
    MechanicsFields F{this};
    std::vector<double> out(xs.size());
    rt::cumulative_force(F, len, xs.data(), xs.size(), out.data(), lane_loops());
    return out;
}

void CompiledBackend::uz_line(double a, double astar, double f, double beta, const double* x, size_t n, double xref,
                              double* out) const {
    MechanicsFields F{this};
    rt::surface_displacements(F, a, astar, f, beta, false, x, n, xref, out, lane_loops());
}

void CompiledBackend::ux_line(double a, double astar, double f, double beta, const double* x, size_t n, double xref,
                              double* out) const {
    MechanicsFields F{this};
    rt::surface_displacements(F, a, astar, f, beta, true, x, n, xref, out, lane_loops());
}

void CompiledBackend::separation_line(double a, const double* x, size_t n, double* out) const {
    MechanicsFields F{this};
    rt::separation_line(F, a, x, n, out);
}

std::vector<double> CompiledBackend::uz_line(double a, double astar, double f, double beta,
                                             const std::vector<double>& xs, double xref) const {
    std::vector<double> out(xs.size());
    uz_line(a, astar, f, beta, xs.data(), xs.size(), xref, out.data());
    return out;
}

std::vector<double> CompiledBackend::ux_line(double a, double astar, double f, double beta,
                                             const std::vector<double>& xs, double xref) const {
    std::vector<double> out(xs.size());
    ux_line(a, astar, f, beta, xs.data(), xs.size(), xref, out.data());
    return out;
}

std::array<double, 4> CompiledBackend::stress_at(double a, double astar, double f, double x, double z, double nu,
                                                 bool plane_strain) const {
    std::array<double, 4> out;
    stress_line(a, astar, f, &x, &z, 1, nu, plane_strain, out.data());
    return out;
}

void CompiledBackend::traction_line(const FrictionMemory<double>& m, const double* xs, double* out, size_t n) const {
    MechanicsFields F{this};
    rt::traction_line(F, rt::memory_of(m.width, m.g), xs, out, n, lane_loops());
}

double CompiledBackend::tforce(const FrictionMemory<double>& m) const {
    MechanicsFields F{this};
    return rt::tforce(F, rt::memory_of(m.width, m.g));
}

void CompiledBackend::uz_line(double a, const FrictionMemory<double>& m, double beta, const double* x, size_t n,
                              double xref, double* out) const {
    MechanicsFields F{this};
    rt::surface_displacements(F, a, rt::memory_of(m.width, m.g), beta, false, x, n, xref, out, lane_loops());
}

void CompiledBackend::ux_line(double a, const FrictionMemory<double>& m, double beta, const double* x, size_t n,
                              double xref, double* out) const {
    MechanicsFields F{this};
    rt::surface_displacements(F, a, rt::memory_of(m.width, m.g), beta, true, x, n, xref, out, lane_loops());
}

void CompiledBackend::stress_line(double a, const FrictionMemory<double>& m, const double* x, const double* z, size_t n,
                                  double nu, bool plane_strain, double* out) const {
    auto potentials = [&](double len, const std::complex<double>* w, std::complex<double>* phi,
                          std::complex<double>* dphi, size_t k) { potentials_line(len, w, phi, dphi, k); };
    rt::stress_line(
        potentials, [&](double len) { return has_contact(len); }, a, rt::memory_of(m.width, m.g), x, z, n, nu,
        plane_strain, out);
}

void CompiledBackend::stress_line(double a, double astar, double f, const double* x, const double* z, size_t n,
                                  double nu, bool plane_strain, double* out) const {
    const bool stick = f != 0 && has_contact(astar);
    auto potentials = [&](double len, const std::complex<double>* w, std::complex<double>* phi,
                          std::complex<double>* dphi, size_t m) { potentials_line(len, w, phi, dphi, m); };
    rt::stress_line(potentials, a, astar, f, stick, x, z, n, nu, plane_strain, out);
}

}  // namespace punchline
