// One field at many points on the backend asked for (evaluation.hpp): the dispatcher that `eval`,
// `plot` and the Python module share.
#include "punchline/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <sstream>

#include "punchline/admissibility.hpp"
#include "punchline/grid.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"

namespace punchline {

using namespace GiNaC;

ValueMap parse_sets(const Profile& p, const std::vector<std::string>& sets, const std::set<std::string>& extra) {
    ValueMap values;
    for (const std::string& s : sets) {
        const size_t eq = s.find('=');
        if (eq == std::string::npos || eq == 0) throw UsageError("bad --set '" + s + "': expected NAME=VALUE");
        const std::string name = s.substr(0, eq), text = s.substr(eq + 1);
        if (name != "a" && !extra.count(name) && !p.find_param(name)) {
            std::vector<std::string> names(extra.begin(), extra.end());
            names.push_back("a");
            for (const ParamDecl& q : p.params) names.push_back(q.name);
            const std::string near = nearest_name(name, names);
            throw UsageError("bad --set '" + s + "': " + p.file + " has no parameter '" + name + "'" +
                             (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
        const auto v = parse_exact_number(text);
        if (!v) throw UsageError("bad --set '" + s + "': '" + text + "' is not a number");
        // the names the CLI adds have ranges of their own (the profile's parameters are checked by
        // its constraints)
        if (name == "a" && !v->is_positive())
            throw UsageError("bad --set '" + s + "': the contact length a must be > 0");
        if ((name == "astar" || name == "f") && v->is_negative())
            throw UsageError("bad --set '" + s + "': " + name + " must be >= 0");
        if (name == "beta" && (*v < numeric(-1, 2) || *v > numeric(1, 2)))
            throw UsageError("bad --set '" + s + "': Dundurs' beta lies in [-1/2, 1/2]");
        if (name == "nu") check_poisson(*v, "bad --set '" + s + "'");  // also a profile's own nu (the stresses use it)
        // given twice: neither silently wins
        if (const auto it = values.find(name); it != values.end())
            throw UsageError("bad --set '" + s + "': " + name + " is already set (to " + exact_text(it->second) +
                             "); give each name once");
        values[name] = *v;
    }
    return values;
}

const std::set<std::string>& evaluation_value_names() {
    static const std::set<std::string> names = {"astar", "f", "xref", "nu", "beta"};
    return names;
}

const FieldSpec& check_settings(const EvalSettings& o) {
    const FieldSpec* spec = find_field(o.field);
    if (!spec) throw UsageError("unknown --field '" + o.field + "' (one of " + field_names() + ")");
    if (!o.backend.empty() && o.backend != "exact" && o.backend != "compiled" && o.backend != "quadrature")
        throw UsageError("unknown --backend '" + o.backend + "' (available: exact, compiled, quadrature)");
    const bool quadrature = o.backend == "quadrature";
    if ((o.backend == "compiled" || quadrature) && o.digits > 17)
        throw UsageError("the " + o.backend + " backend computes in double precision: --digits <= 17");
    if (o.tol != -1 && !quadrature) throw UsageError("--tol is the quadrature backend's: --backend quadrature");
    if (o.tol != -1 && !(o.tol >= 1e-16 && o.tol <= 1e-2)) throw UsageError("--tol must be from 1e-16 to 1e-2");
    if (o.digits != -1 && (o.digits < 1 || o.digits > max_digits))
        throw UsageError("--digits must be between 1 and " + std::to_string(max_digits));
    if (o.plane != "strain" && o.plane != "stress") throw UsageError("--plane must be 'strain' or 'stress'");
    return *spec;
}

namespace {

std::vector<std::string> output_columns(const FieldSpec& spec, const Profile& p) {
    std::vector<std::string> names = split_text(spec.outputs, ',');
    if (spec.name == "frame" && p.unknown) names.push_back(p.unknown->name);  // a 'solve' frame's unknown
    return names;
}

}  // namespace

bool AdmissibleContacts::contains(const std::string& key) const {
    const std::lock_guard<std::mutex> lock(m_);
    return keys_.count(key) > 0;
}

void AdmissibleContacts::add(const std::string& key) {
    const std::lock_guard<std::mutex> lock(m_);
    keys_.insert(key);
}

Evaluation::Evaluation(const Profile& p, const ValueMap& values, const EvalSettings& s, EvalPoints points,
                       AdmissibleContacts* known, std::optional<FrictionMemory<numeric>> memory)
    : s_(s),
      spec_(check_settings(s)),
      f_(spec_.name),
      points_(std::move(points)),
      p_(p),
      compiled_(s.backend == "compiled" || s.backend == "quadrature" || (s.backend.empty() && s.digits <= 17)),
      digits_(s.digits > 0 ? s.digits : (compiled_ ? 17 : 20)),
      shown_(std::max(digits_, 17)),
      values_(values),
      d_(p_, values_),
      backend_(d_, values_, digits_),
      mech_(backend_),
      memory_(std::move(memory)) {
    if (memory_) {  // a load history's state (as load_history.hpp gives it): checked as a user's input
        if (values_.count("astar") || values_.count("f"))
            throw UsageError(f_ + ": a load history's memory or astar and f, not both");
        if (f_ == "tforce") throw UsageError("tforce: a load history gives Q at each step itself");
        const std::vector<numeric>& w = memory_->width;
        bool ordered = memory_->g.size() + 1 == w.size() || (w.empty() && memory_->g.empty());
        for (size_t k = 0; ordered && k < w.size(); ++k)
            ordered = !w[k].is_negative() && (k == 0 || w[k - 1] < w[k]) && !(w[k] > backend_.contact_length());
        if (!ordered) throw UsageError(f_ + ": the memory's widths must increase within [0, a], one coefficient fewer");
    }
    if (points_.size() == 0) throw UsageError("--at needs at least one item");
    if (points_.size() > max_points)
        throw UsageError("--at has " + std::to_string(points_.size()) + " items: at most " +
                         std::to_string(max_points));
    if (spec_.point != (points_.z.size() == points_.size()))
        throw UsageError(f_ + (spec_.point ? " is a field in the body: points x:z" : " takes one number per point"));
    check_admissible(known);
}

Evaluation::~Evaluation() = default;

std::unique_ptr<CompiledBackend> Evaluation::compiled(double tol) {
    if (s_.backend == "quadrature") {
        routes_.push_back(
            std::make_unique<QuadratureRoutes>(p_, values_, tol == -1 ? std::nullopt : std::optional<double>(tol)));
        return std::make_unique<CompiledBackend>(routes_.back()->derivation, routes_.back()->values,
                                                 spec_.closed_forms);
    }
    if (compiled_) try {
            return std::make_unique<CompiledBackend>(d_, values_, spec_.closed_forms);
        } catch (const CompileError& e) {
            if (s_.backend == "compiled") throw;  // asked for: the error; else the exact backend
            warn(std::string(e.what()) + "\nusing the exact backend instead");
        }
    return nullptr;
}

EvalTable Evaluation::table(const CompiledBackend* cb) {
    EvalTable t;
    t.columns = output_columns(spec_, p_);
    t.rows = points_.size();
    t.values.resize(t.rows * t.columns.size());
    if (!cb) exact_rows(t);
    else if (f_ == "uz" || f_ == "ux") compiled_displacements(*cb, t);
    else if (is_point_field()) compiled_points(*cb, t);
    else compiled_scalars(*cb, t);
    if (cb) retake_non_finite(t);
    return t;
}

// A double route that overflows gives inf or NaN where the field is finite (the pressure of
// flat_rounded.prof at a = 1e154 was -inf, at 1e308 NaN, exit status 0): every row with a value
// that is not finite is evaluated again on the exact backend, which also says where the field is
// infinite indeed (at a square edge). Beyond max_retaken rows that would take minutes: refused.
void Evaluation::retake_non_finite(EvalTable& t) {
    constexpr size_t max_retaken = 1000;
    const size_t width = t.columns.size();
    std::vector<size_t> rows;
    for (size_t r = 0; r < t.rows; ++r)
        if (!std::all_of(&t.values[r * width], &t.values[r * width] + width, [](double v) { return std::isfinite(v); }))
            rows.push_back(r);
    if (rows.empty()) return;
    if (rows.size() > max_retaken)
        throw UsageError("--field " + f_ + ": the compiled backend's doubles overflow at " +
                         std::to_string(rows.size()) + " of the " + std::to_string(t.rows) +
                         " points (a value or an intermediate beyond 1e308 at these parameters): --backend exact "
                         "evaluates them");
    EvalPoints some;
    for (const size_t r : rows) {
        some.x.push_back(points_.x[r]);
        if (!points_.z.empty()) some.z.push_back(points_.z[r]);
        if (!points_.exact_x.empty()) some.exact_x.push_back(points_.exact_x[r]);
        if (!points_.exact_z.empty()) some.exact_z.push_back(points_.exact_z[r]);
    }
    EvalTable exact;
    exact.columns = t.columns;
    exact.rows = rows.size();
    exact.values.resize(rows.size() * width);
    std::swap(points_, some);  // exact_rows reads the points of the request
    try {
        exact_rows(exact);
    } catch (...) {
        std::swap(points_, some);
        throw;
    }
    std::swap(points_, some);
    size_t finite = 0;
    for (size_t k = 0; k < rows.size(); ++k) {
        bool now_finite = true;
        for (size_t c = 0; c < width; ++c) {
            const double v = exact.values[k * width + c];
            const std::string& text = exact.text[k * width + c];
            if (!std::isfinite(v) && text != "inf" && text != "-inf")  // finite, but no double holds it
                throw UsageError("--field " + f_ + ": " + t.columns[c] + " = " + text + " at point " +
                                 std::to_string(rows[k] + 1) +
                                 " is beyond the range of doubles: --backend exact prints it");
            t.values[rows[k] * width + c] = v;
            now_finite = now_finite && std::isfinite(v);
        }
        finite += now_finite;
    }
    if (finite > 0)
        warn("--field " + f_ + ": the compiled backend's doubles overflowed at " + std::to_string(finite) +
             (finite == 1 ? " point" : " points") + " (an intermediate beyond 1e308 at these parameters); " +
             (finite == 1 ? "it was" : "they were") + " evaluated on the exact backend");
}

std::pair<double, double> Evaluation::contact() {
    const numeric a = backend_.contact_length(), x0 = backend_.frame_x0(a);
    return {x0.to_double(), (x0 + a).to_double()};
}

bool Evaluation::is_point_field() const {
    return f_ == "pressure" || f_ == "traction" || f_ == "stress" || f_ == "potential" || f_ == "dpotential";
}

numeric Evaluation::need(const std::string& name) const {
    if (auto it = values_.find(name); it != values_.end()) return it->second;
    if (const ParamDecl* q = p_.find_param(name)) {  // e.g. the profile's own nu
        if (name == "nu") check_poisson(q->value, p_.file + ": the parameter nu");
        return q->value;
    }
    throw UsageError("--field " + f_ + " needs " + name + ": --set " + name + "=VALUE");
}

Tangential Evaluation::tangential() const {
    const Tangential t{need("astar"), need("f")};
    check_tangential(backend_.contact_length(), t);
    return t;
}

FrictionMemory<numeric> Evaluation::friction_state(bool required) const {
    if (memory_) return *memory_;
    if (required || values_.count("astar") || values_.count("f"))
        return monotonic_memory(backend_.contact_length(), tangential());
    return {};
}

// Dundurs' beta: given, or of a rigid punch on a body of Poisson's ratio nu
numeric Evaluation::coupling() const {
    if (auto it = values_.find("beta"); it != values_.end()) return it->second;
    if (!values_.count("nu") && !p_.find_param("nu"))
        throw UsageError("--field " + f_ +
                         " couples the normal and tangential problems: --set nu=VALUE (a rigid "
                         "punch on a body of Poisson's ratio nu) or --set beta=VALUE (Dundurs' beta of the pair)");
    return MaterialPair{{1, need("nu")}, std::nullopt, plane()}.dundurs_beta();
}

Plane Evaluation::plane() const { return s_.plane == "stress" ? Plane::stress : Plane::strain; }

// the exact value of point i's first (or second) number: as given, else the double's shortest decimal
numeric Evaluation::exact(size_t i, bool second) const {
    const std::vector<numeric>& given = second ? points_.exact_z : points_.exact_x;
    if (given.size() == points_.size()) return given[i];
    const double v = (second ? points_.z : points_.x)[i];
    if (!std::isfinite(v)) throw UsageError(f_ + ": a point is not a finite number");
    return shortest_decimal(v);
}

// Admissibility first (p'(s) >= 0, p >= 0, separation), so that no partial output is written.
void Evaluation::check_admissible(AdmissibleContacts* known) {
    auto check = [&](const numeric& a) {
        const std::string key = known ? contact_key(a) : "";
        if (known && known->contains(key)) return;
        check_contact(backend_, a, 16);
        if (known) known->add(key);
    };
    if (f_ == "force" || f_ == "edge" || f_ == "frame") {
        for (size_t i = 0; i < points_.size(); ++i) {
            const numeric a = exact(i, false);
            if (!a.is_positive()) throw UsageError(f_ + ": a must be > 0");
            check(a);
        }
    } else if (f_ != "dforce") {
        check(backend_.contact_length());
    }
}

// what the check reads: the profile's parameter values and the contact length (exactly)
std::string Evaluation::contact_key(const numeric& a) const {
    std::ostringstream key;
    for (const ParamDecl& q : p_.params) {
        const auto it = values_.find(q.name);
        key << q.name << "=" << (it != values_.end() ? it->second : q.value) << ";";
    }
    key << "a=" << a;
    return key.str();
}

// displacements are lines (marched out from the edges): all points in one go
void Evaluation::compiled_displacements(const CompiledBackend& cb, EvalTable& t) const {
    const FrictionMemory<double> m = in_doubles(friction_state(false));
    const double beta =
        f_ == "ux" || !m.empty() ? coupling().to_double() : 0;  // uz alone: no tangential load to couple
    const double a = cb.contact_length(), xref = need("xref").to_double();
    t.values.assign(points_.size(), 0);
    if (f_ == "uz") cb.uz_line(a, m, beta, points_.x.data(), points_.size(), xref, t.values.data());
    else cb.ux_line(a, m, beta, points_.x.data(), points_.size(), xref, t.values.data());
}

// the point fields of a compiled backend: all points through its block kernels, on all cores
void Evaluation::compiled_points(const CompiledBackend& cb, EvalTable& t) const {
    const size_t n = points_.size();
    const double *x = points_.x.data(), *z = points_.z.data();
    if (spec_.point)
        for (size_t i = 0; i < n; ++i)
            if (!(z[i] < 0)) throw UsageError(f_ + ": z must be < 0 (the body is z < 0)");
    const double a = cb.contact_length();
    double* v = t.values.data();
    std::function<void(Eigen::Index, Eigen::Index)> block;
    if (f_ == "pressure") {
        block = [&](Eigen::Index b, Eigen::Index e) { cb.pressure_line(a, &x[b], &v[b], size_t(e - b)); };
    } else if (f_ == "traction") {
        const FrictionMemory<double> m = in_doubles(friction_state(true));
        block = [&, m](Eigen::Index b, Eigen::Index e) { cb.traction_line(m, &x[b], &v[b], size_t(e - b)); };
    } else if (f_ == "stress") {
        const FrictionMemory<double> m = in_doubles(friction_state(false));
        const double nu = need("nu").to_double();
        const bool strain = plane() == Plane::strain;
        block = [&, m, nu, strain](Eigen::Index b, Eigen::Index e) {
            cb.stress_line(a, m, &x[b], &z[b], size_t(e - b), nu, strain, &v[4 * b]);
        };
    } else {
        block = [&](Eigen::Index b, Eigen::Index e) {
            std::vector<std::complex<double>> w(size_t(e - b)), r(size_t(e - b));
            for (Eigen::Index i = b; i < e; ++i) w[size_t(i - b)] = {x[i], z[i]};
            cb.potential_line(a, w.data(), r.data(), w.size(), f_ == "dpotential");
            for (Eigen::Index i = b; i < e; ++i)
                v[2 * i] = r[size_t(i - b)].real(), v[2 * i + 1] = r[size_t(i - b)].imag();
        };
    }
    parallel_ranges(static_cast<Eigen::Index>(n), block, 0, f_, points_per_block);
}

// a field of the contact length (or of a* for tforce) on a compiled backend
void Evaluation::compiled_scalars(const CompiledBackend& cb, EvalTable& t) const {
    double* v = t.values.data();
    const size_t width = t.columns.size();
    for (size_t i = 0; i < points_.size(); ++i, v += width) {
        const double x = points_.x[i];
        if (f_ == "dforce") {
            v[0] = cb.dforce(x);
        } else if (f_ == "force") {
            v[0] = cb.force(x);
        } else if (f_ == "edge") {
            std::tie(v[0], v[1]) = cb.edge_factors(x);
        } else if (f_ == "frame") {
            v[0] = cb.frame_x0(x), v[1] = v[0] + x;
            if (p_.unknown) v[2] = cb.unknown(x);
        } else {  // tforce
            const Tangential tg{exact(i, false), need("f")};
            check_tangential(cb.contact_length(), tg);
            v[0] = cb.tforce(cb.contact_length(), x, tg.f.to_double());
        }
    }
}

void Evaluation::exact_rows(EvalTable& t) {
    t.text.resize(t.values.size());
    size_t k = 0;  // the next cell
    auto value = [&](const std::function<numeric()>& g) {
        std::tie(t.values[k], t.text[k]) = value_and_text(g, shown_);
        ++k;
    };
    auto number = [&](const numeric& v) { value([&] { return v; }); };
    if (f_ == "uz" || f_ == "ux") {  // a line, marched out from the edges
        const FrictionMemory<numeric> m = friction_state(false);
        const numeric beta = f_ == "ux" || !m.empty() ? coupling() : numeric(0);
        std::vector<numeric> xs;
        for (size_t i = 0; i < points_.size(); ++i) xs.push_back(exact(i, false));
        const numeric a = backend_.contact_length(), xref = need("xref");
        for (const numeric& v : f_ == "uz" ? mech_.uz_line(a, m, xs, xref, beta) : mech_.ux_line(a, m, xs, xref, beta))
            number(v);
        return;
    }
    for (size_t i = 0; i < points_.size(); ++i) {
        check_interrupt();  // exact points take up to seconds each: a stop is taken between them
        const numeric v0 = exact(i, false);
        if (f_ == "dforce") {
            value([&] { return backend_.dforce(v0); });
        } else if (f_ == "force") {
            value([&] { return backend_.force(v0); });
        } else if (f_ == "pressure") {
            value([&] { return backend_.pressure(v0); });
        } else if (f_ == "traction") {
            const FrictionMemory<numeric> m = friction_state(true);
            value([&] { return mech_.traction(m, v0); });
        } else if (f_ == "tforce") {
            value([&] { return mech_.tforce(backend_.contact_length(), {v0, need("f")}); });
        } else if (f_ == "stress") {
            const StressState st =
                mech_.stress(backend_.contact_length(), friction_state(false), v0, exact(i, true), need("nu"), plane());
            for (const numeric& c : {st.sigma_x, st.sigma_z, st.tau_xz, st.von_mises}) number(c);
        } else if (f_ == "frame") {
            const numeric x0 = backend_.frame_x0(v0);
            number(x0), number(x0 + v0);
            if (p_.unknown) number(backend_.unknown(v0));
        } else if (f_ == "edge") {
            const auto e = backend_.edge_factors(v0);
            number(e.first), number(e.second);
        } else {
            const numeric v =
                f_ == "potential" ? backend_.potential(v0, exact(i, true)) : backend_.dpotential(v0, exact(i, true));
            number(v.real()), number(v.imag());
        }
    }
}

}  // namespace punchline
