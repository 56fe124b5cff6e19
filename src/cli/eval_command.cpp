// `punchline eval FILE --field F --at LIST`: CSV of one field at a list of points.
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "punchline/admissibility.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/fields.hpp"
#include "punchline/grid.hpp"
#include "punchline/material.hpp"
#include "punchline/mechanics.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"

namespace punchline::cli {

using namespace GiNaC;

namespace {

struct Options : EvalRequest {
    std::string out;
    bool force = false;
    bool with_error = false;
};

// "LO:HI:N": N equally spaced exact values from LO to HI (N >= 2), or N = 1: LO alone.
std::vector<numeric> parse_range(const std::string& tok, const std::vector<std::string>& parts,
                                 const std::string& option) {
    const auto lo = parse_exact_number(parts[0]), hi = parse_exact_number(parts[1]);
    const auto n = parse_exact_number(parts[2]);
    for (const auto& [value, text] : {std::pair{lo, parts[0]}, std::pair{hi, parts[1]}})
        if (!value) throw UsageError("bad " + option + " range '" + tok + "': '" + text + "' is not a number");
    if (!n || !n->is_pos_integer() || *n > numeric(static_cast<long>(max_points)))
        throw UsageError("bad " + option + " range '" + tok + "': the count '" + parts[2] +
                         "' must be an integer from 1 to " + std::to_string(max_points));
    return equally_spaced(*lo, *hi, n->to_long());
}

}  // namespace

std::vector<Item> parse_items(const std::string& list, bool pairs, const std::string& option) {
    std::vector<Item> items;
    const std::vector<std::string> toks = split_text(list, ',');
    auto check_size = [&](size_t n) {
        if (n > max_points)
            throw UsageError(option + " has " + std::to_string(n) + " items: at most " + std::to_string(max_points));
    };
    if (pairs && toks.size() == 2 && split_text(toks[0], ':').size() == 3 && split_text(toks[1], ':').size() == 3) {
        const std::vector<numeric> xs = parse_range(toks[0], split_text(toks[0], ':'), option);
        const std::vector<numeric> zs = parse_range(toks[1], split_text(toks[1], ':'), option);
        check_size(xs.size() * zs.size());
        for (const numeric& z : zs)
            for (const numeric& x : xs) items.push_back({exact_text(x) + ":" + exact_text(z), {x, z}});
        return items;
    }
    for (const std::string& tok : toks) {
        const std::vector<std::string> parts = split_text(tok, ':');
        if (!pairs && parts.size() == 3) {
            for (const numeric& v : parse_range(tok, parts, option)) items.push_back({exact_text(v), {v}});
            check_size(items.size());
            continue;
        }
        if (parts.size() != (pairs ? 2 : 1))
            throw UsageError("bad " + option + " item '" + tok + "': expected " +
                             (pairs ? "x:z (or a grid X1:X2:NX,Z1:Z2:NZ)" : "a number or a range LO:HI:N"));
        Item it{tok, {}};
        for (const std::string& p : parts) {
            const auto v = parse_exact_number(p);
            if (!v) throw UsageError("bad " + option + " item '" + tok + "': '" + p + "' is not a number");
            it.values.push_back(*v);
        }
        items.push_back(it);
        check_size(items.size());
    }
    if (items.empty()) throw UsageError(option + " needs at least one item");
    return items;
}

namespace {

const FieldSpec& checked_field(const EvalRequest& o) {
    const FieldSpec* spec = find_field(o.field);
    if (!spec) throw UsageError("unknown --field '" + o.field + "' (one of " + field_names() + ")");
    if (!o.backend.empty() && o.backend != "exact" && o.backend != "compiled" && o.backend != "quadrature")
        throw UsageError("unknown --backend '" + o.backend + "' (available: exact, compiled, quadrature)");
    const bool quadrature = o.backend == "quadrature";
    if ((o.backend == "compiled" || quadrature) && o.digits > 17)
        throw UsageError("the " + o.backend + " backend computes in double precision: --digits <= 17");
    if (o.tol != -1 && !quadrature) throw UsageError("--tol is the quadrature backend's: --backend quadrature");
    if (o.digits != -1 && (o.digits < 1 || o.digits > max_digits))
        throw UsageError("--digits must be between 1 and " + std::to_string(max_digits));
    if (o.plane != "strain" && o.plane != "stress") throw UsageError("--plane must be 'strain' or 'stress'");
    return *spec;
}

// One eval request, read and checked: its field, points, profile and values, admissible, with the
// exact backend that checks admissibility and evaluates what a compiled backend does not. Its rows
// can then be evaluated on several compiled backends (--with-error: two tolerances).
class Evaluation {
public:
    Evaluation(const EvalRequest& o, const std::function<void(const Profile&)>& ready)
        : o_(o),
          spec_(checked_field(o)),
          f_(spec_.name),
          items_(parse_items(o.at, spec_.point, "--at")),
          p_(loaded(o.file, ready)),
          compiled_(o.backend == "compiled" || o.backend == "quadrature" || (o.backend.empty() && o.digits <= 17)),
          digits_(o.digits > 0 ? o.digits : (compiled_ ? 17 : 20)),
          shown_(std::max(digits_, 17)),
          values_(parse_sets(p_, o.sets, {"astar", "f", "xref", "nu", "beta"})),
          d_(p_, values_),
          backend_(d_, values_, digits_),
          mech_(backend_) {
        check_admissible();
    }

    // The compiled backend of the request (quadrature: at tolerance tol, -1 its default), or null:
    // the exact one (asked for, or no compiler where the kernels are not built in).
    std::unique_ptr<CompiledBackend> compiled(double tol) {
        if (o_.backend == "quadrature") {
            routes_.push_back(
                std::make_unique<QuadratureRoutes>(p_, values_, tol == -1 ? std::nullopt : std::optional<double>(tol)));
            return std::make_unique<CompiledBackend>(routes_.back()->derivation, routes_.back()->values,
                                                     spec_.closed_forms);
        }
        if (compiled_) try {
                return std::make_unique<CompiledBackend>(d_, values_, spec_.closed_forms);
            } catch (const CompileError& e) {
                if (o_.backend == "compiled") throw;  // asked for: the error; else the exact backend
                warn(std::string(e.what()) + "\nusing the exact backend instead");
            }
        return nullptr;
    }

    std::string csv(const CompiledBackend* cb) {
        std::vector<std::string> line;  // cells of the fields evaluated a line at a time
        if (f_ == "uz" || f_ == "ux") line = cb ? compiled_displacements(*cb) : exact_displacements();
        if (cb && is_point_field()) line = compiled_points(*cb);
        std::ostringstream out;
        const auto& unknown = p_.unknown;  // the frame of a 'solve' profile comes with its unknown
        out << spec_.inputs << "," << spec_.outputs << (f_ == "frame" && unknown ? "," + unknown->name : "") << "\n";
        for (size_t i = 0; i < items_.size(); ++i) {
            const std::string& t = items_[i].text;
            out << (spec_.point ? t.substr(0, t.find(':')) + "," + t.substr(t.find(':') + 1) : t);
            out << (!line.empty() ? line[i] : cb ? compiled_cells(*cb, items_[i].values[0]) : exact_cells(items_[i]));
            out << "\n";
        }
        return out.str();
    }

    // where the contact lies at the request's a: x0 < x < x0 + a
    std::pair<double, double> contact() {
        const numeric a = backend_.contact_length(), x0 = backend_.frame_x0(a);
        return {x0.to_double(), (x0 + a).to_double()};
    }

private:
    static Profile loaded(const std::string& file, const std::function<void(const Profile&)>& ready) {
        Profile p = load_profile(file);
        if (ready) ready(p);
        return p;
    }

    bool is_point_field() const {
        return f_ == "pressure" || f_ == "traction" || f_ == "stress" || f_ == "potential" || f_ == "dpotential";
    }

    numeric need(const std::string& name) const {
        if (auto it = values_.find(name); it != values_.end()) return it->second;
        if (const ParamDecl* q = p_.find_param(name)) {  // e.g. the profile's own nu
            if (name == "nu") check_poisson(q->value, p_.file + ": the parameter nu");
            return q->value;
        }
        throw UsageError("--field " + f_ + " needs " + name + ": --set " + name + "=VALUE");
    }
    Tangential tangential() const {
        const Tangential t{need("astar"), need("f")};
        check_tangential(backend_.contact_length(), t);
        return t;
    }
    std::optional<Tangential> optional_tangential() const {
        if (values_.count("astar") || values_.count("f")) return tangential();
        return std::nullopt;
    }
    // Dundurs' beta: given, or of a rigid punch on a body of Poisson's ratio nu
    numeric coupling() const {
        if (auto it = values_.find("beta"); it != values_.end()) return it->second;
        if (!values_.count("nu") && !p_.find_param("nu"))
            throw UsageError("--field " + f_ +
                             " couples the normal and tangential problems: --set nu=VALUE (a rigid "
                             "punch on a body of Poisson's ratio nu) or --set beta=VALUE (Dundurs' beta of the pair)");
        return MaterialPair{{1, need("nu")}, std::nullopt, plane()}.dundurs_beta();
    }
    Plane plane() const { return o_.plane == "stress" ? Plane::stress : Plane::strain; }

    // Admissibility first (p'(s) >= 0, p >= 0, separation), so that no partial output is written.
    void check_admissible() {
        if (f_ == "force" || f_ == "edge" || f_ == "frame") {
            for (const Item& it : items_) {
                if (!it.values[0].is_positive()) throw UsageError(f_ + ": a must be > 0");
                check_contact(backend_, it.values[0], 16);
            }
        } else if (f_ != "dforce") {
            check_contact(backend_, backend_.contact_length(), 16);
        }
    }

    static std::string dbl(double v) { return format_double(v, 17); }

    // displacements are lines (marched out from the edges): all points in one go
    std::vector<std::string> compiled_displacements(const CompiledBackend& cb) const {
        const std::optional<Tangential> t = optional_tangential();
        const double beta = f_ == "ux" || t ? coupling().to_double() : 0;  // uz alone: no tangential load to couple
        std::vector<double> xs;
        for (const Item& it : items_) xs.push_back(it.values[0].to_double());
        const double a = cb.contact_length(), as = t ? t->astar.to_double() : 0, fr = t ? t->f.to_double() : 0;
        const double xref = need("xref").to_double();
        std::vector<std::string> cells;
        for (const double v :
             f_ == "uz" ? cb.uz_line(a, as, fr, beta, xs, xref) : cb.ux_line(a, as, fr, beta, xs, xref))
            cells.push_back("," + dbl(v));
        return cells;
    }
    std::vector<std::string> exact_displacements() {
        const std::optional<Tangential> t = optional_tangential();
        const numeric beta = f_ == "ux" || t ? coupling() : numeric(0);
        std::vector<numeric> xs;
        for (const Item& it : items_) xs.push_back(it.values[0]);
        const numeric a = backend_.contact_length(), xref = need("xref");
        std::vector<std::string> cells;
        for (const numeric& v : f_ == "uz" ? mech_.uz_line(a, xs, xref, t, beta) : mech_.ux_line(a, t, xs, xref, beta))
            cells.push_back("," + format_number(v, shown_));
        return cells;
    }

    // the point fields of a compiled backend: all points through its block kernels, on all cores
    std::vector<std::string> compiled_points(const CompiledBackend& cb) const {
        const size_t n = items_.size();
        const bool complex_point = f_ == "stress" || f_ == "potential" || f_ == "dpotential";
        std::vector<double> x(n), z(complex_point ? n : 0);
        for (size_t i = 0; i < n; ++i) {
            x[i] = items_[i].values[0].to_double();
            if (complex_point && !((z[i] = items_[i].values[1].to_double()) < 0))
                throw UsageError(f_ + ": z must be < 0 (the body is z < 0)");
        }
        const double a = cb.contact_length();
        const int width = f_ == "stress" ? 4 : complex_point ? 2 : 1;
        std::vector<double> v(n * size_t(width));
        std::function<void(Eigen::Index, Eigen::Index)> block;
        if (f_ == "pressure") {
            block = [&](Eigen::Index b, Eigen::Index e) { cb.pressure_line(a, &x[b], &v[b], size_t(e - b)); };
        } else if (f_ == "traction") {
            const Tangential t = tangential();
            const double as = t.astar.to_double(), fr = t.f.to_double();
            block = [&, as, fr](Eigen::Index b, Eigen::Index e) {
                cb.traction_line(a, as, fr, &x[b], &v[b], size_t(e - b));
            };
        } else if (f_ == "stress") {
            const std::optional<Tangential> t = optional_tangential();
            const double as = t ? t->astar.to_double() : 0, fr = t ? t->f.to_double() : 0;
            const double nu = need("nu").to_double();
            const bool strain = plane() == Plane::strain;
            block = [&, as, fr, nu, strain](Eigen::Index b, Eigen::Index e) {
                cb.stress_line(a, as, fr, &x[b], &z[b], size_t(e - b), nu, strain, &v[4 * b]);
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
        parallel_ranges(static_cast<Eigen::Index>(n), block, 0, f_);
        std::vector<std::string> cells(n);
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < width; ++c) cells[i] += "," + dbl(v[i * size_t(width) + size_t(c)]);
        return cells;
    }

    // a field of the contact length (or of a* for tforce) on a compiled backend
    std::string compiled_cells(const CompiledBackend& cb, const numeric& v0) const {
        const double x = v0.to_double();
        if (f_ == "dforce") return "," + dbl(cb.dforce(x));
        if (f_ == "force") return "," + dbl(cb.force(x));
        if (f_ == "edge") {
            const auto k = cb.edge_factors(x);
            return "," + dbl(k.first) + "," + dbl(k.second);
        }
        if (f_ == "frame") {
            const double x0 = cb.frame_x0(x);
            return "," + dbl(x0) + "," + dbl(x0 + x) + (p_.unknown ? "," + dbl(cb.unknown(x)) : "");
        }
        const Tangential t{v0, need("f")};  // tforce
        check_tangential(cb.contact_length(), t);
        return "," + dbl(cb.tforce(cb.contact_length(), x, t.f.to_double()));
    }

    std::string exact_cells(const Item& it) {
        const numeric& v0 = it.values[0];
        auto number = [&](const numeric& v) { return "," + format_number(v, shown_); };
        auto value = [&](const std::function<numeric()>& g) { return "," + format_value(g, shown_); };
        if (f_ == "dforce") return value([&] { return backend_.dforce(v0); });
        if (f_ == "force") return value([&] { return backend_.force(v0); });
        if (f_ == "pressure") return value([&] { return backend_.pressure(v0); });
        if (f_ == "traction") {
            const Tangential t = tangential();
            return value([&] { return mech_.traction(backend_.contact_length(), t, v0); });
        }
        if (f_ == "tforce") return value([&] { return mech_.tforce(backend_.contact_length(), {v0, need("f")}); });
        if (f_ == "stress") {
            const StressState st =
                mech_.stress(backend_.contact_length(), optional_tangential(), v0, it.values[1], need("nu"), plane());
            return number(st.sigma_x) + number(st.sigma_z) + number(st.tau_xz) + number(st.von_mises);
        }
        if (f_ == "frame") {
            const numeric x0 = backend_.frame_x0(v0);
            return number(x0) + number(x0 + v0) + (p_.unknown ? number(backend_.unknown(v0)) : "");
        }
        if (f_ == "edge") {
            const auto k = backend_.edge_factors(v0);
            return number(k.first) + number(k.second);
        }
        const numeric v =
            f_ == "potential" ? backend_.potential(v0, it.values[1]) : backend_.dpotential(v0, it.values[1]);
        return number(v.real()) + number(v.imag());
    }

    const EvalRequest& o_;
    const FieldSpec& spec_;
    const std::string f_;
    const std::vector<Item> items_;
    const Profile p_;
    const bool compiled_;
    const int digits_, shown_;
    const ValueMap values_;
    Derivation d_;
    ExactBackend backend_;
    ExactMechanics mech_;
    std::vector<std::unique_ptr<QuadratureRoutes>> routes_;  // the derivations the quadrature backends use
};

}  // namespace

std::string evaluate_csv(const EvalRequest& o, const std::function<void(const Profile&)>& ready,
                         std::pair<double, double>* contact) {
    Evaluation e(o, ready);
    const std::unique_ptr<CompiledBackend> cb = e.compiled(o.tol);
    if (contact) *contact = e.contact();
    return e.csv(cb.get());
}

namespace {

// The quadrature backend's error estimate: the same request at a tolerance 1000 times tighter, and
// per output column err_NAME = |value - that value|, both on one derivation and one admissibility
// check. Where the quadrature has converged the tighter value has about twice the digits, so the difference is the
// error of the first (a bound in practice, not a proof). It is the quadrature's error: double precision's rounding
// (about 1e-15 of the value, up to 1e-12 of the field's scale at the extremes) comes on top.
std::string with_error_columns(const EvalRequest& o, const std::function<void(const Profile&)>& ready) {
    if (o.backend != "quadrature") throw UsageError("--with-error is the quadrature backend's: --backend quadrature");
    Evaluation e(o, ready);
    const std::unique_ptr<CompiledBackend> cb = e.compiled(o.tol),
                                           tighter = e.compiled(1e-3 * (o.tol == -1 ? 1e-10 : o.tol));
    const std::vector<std::string> rows = split_text(e.csv(cb.get()), '\n'),
                                   ref = split_text(e.csv(tighter.get()), '\n');
    const size_t inputs = find_field(o.field)->point ? 2 : 1;
    std::string out;
    for (size_t r = 0; r < rows.size() && r < ref.size(); ++r) {
        if (rows[r].empty()) continue;
        const std::vector<std::string> cells = split_text(rows[r], ','), other = split_text(ref[r], ',');
        out += rows[r];
        for (size_t c = inputs; c < cells.size(); ++c) {
            if (r == 0) out += ",err_" + cells[c];
            else if (cells[c] == other.at(c)) out += ",0";  // also inf next to inf
            else                                            // three digits, rounded up (1% up, then to nearest)
                out += "," + format_double(1.01 * std::abs(std::stod(cells[c]) - std::stod(other.at(c))), 3);
        }
        out += "\n";
    }
    return out;
}

int run(const Options& o) {
    std::optional<OutputFile> file;  // checked before any work; written whole, then renamed
    auto ready = [&](const Profile&) {
        if (!o.out.empty()) file.emplace(o.out, o.force, std::vector<std::string>{o.file}, false);
    };
    const std::string csv = o.with_error ? with_error_columns(o, ready) : evaluate_csv(o, ready);
    if (file) {
        file->write(csv);
        file->commit();
    } else {
        std::cout << csv;
    }
    return 0;
}

}  // namespace

std::function<int()> add_eval(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand("eval", "Evaluate one derived field at a list of points (CSV on stdout)");
    c->footer("Example:\n  punchline eval profiles/flat_rounded.prof --set a=12.4 --field pressure --at 0.5,3,6");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--set", o->sets,
                  "Override a parameter: NAME=VALUE (repeatable); also a (contact length), astar (stick length), "
                  "f (friction coefficient), xref (displacement datum), nu (Poisson's ratio)");
    c->add_option("--field", o->field, field_names())->required();
    c->add_option("--plane", o->plane, "strain (default) or stress, for --field stress");
    c->add_option("--at", o->at,
                  "Comma-separated points: s, a or x (punch frame) values or LO:HI:N ranges (N equally spaced "
                  "values), or x:z pairs for the potentials and stresses, or a grid X1:X2:NX,Z1:Z2:NZ; "
                  "use --at=LIST when the list starts with '-'")
        ->required()
        ->allow_extra_args(false);
    c->add_option("--backend", o->backend,
                  "compiled (generated C++ kernels in double precision: built in for the shipped profiles, else "
                  "compiled once into a cache), exact (GiNaC/CLN at any precision) or quadrature (every term "
                  "integrated from its slope in double precision, no closed forms: a cross-check, and the "
                  "speed-accuracy trade of --tol). Default: compiled for --digits <= 17, else exact");
    c->add_option("--tol", o->tol,
                  "The quadrature backend's tolerance: the levels of each integral's tanh-sinh rule are added "
                  "until two agree to this fraction of the integral of its |integrand| (default 1e-10; from 1e-16 "
                  "to 1e-2)")
        ->check(CLI::Validator(
            [](std::string& v) {
                const double t = std::strtod(v.c_str(), nullptr);
                return t >= 1e-16 && t <= 1e-2 ? std::string() : "must be from 1e-16 to 1e-2, not " + v;
            },
            "TOL"));
    c->add_flag("--with-error", o->with_error,
                "The quadrature backend's error estimate: a column err_NAME per value, its difference to the "
                "values at a tolerance 1000 times tighter");
    c->add_option(
        "-o,--output", o->out,
        "Write the CSV to this file (default: standard output); an existing file is replaced only with --force");
    c->add_flag("--force", o->force, "Replace an existing output file");
    c->add_option("--digits", o->digits,
                  "Significant digits (exact: default 20, at least 17 are printed; compiled: 17)");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
