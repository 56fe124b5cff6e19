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

// The quadrature backend's error estimate: the same request at a tolerance 1000 times tighter, and
// per output column err_NAME = |value - that value|. Where the quadrature has
// converged the tighter value has about twice the digits, so the difference is the error of the
// first (a bound in practice, not a proof). It is the quadrature's error: double precision's rounding
// (about 1e-15 of the value, up to 1e-12 of the field's scale at the extremes) comes on top.
std::string with_error_columns(const EvalRequest& o, const std::function<void(const Profile&)>& ready) {
    if (o.backend != "quadrature") throw UsageError("--with-error is the quadrature backend's: --backend quadrature");
    const std::string csv = evaluate_csv(o, ready);
    EvalRequest tighter = o;
    tighter.tol = 1e-3 * (o.tol == -1 ? 1e-10 : o.tol);
    const std::vector<std::string> rows = split_text(csv, '\n'), ref = split_text(evaluate_csv(tighter), '\n');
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

std::string evaluate_csv(const EvalRequest& o, const std::function<void(const Profile&)>& ready) {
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
    const std::vector<Item> items = parse_items(o.at, spec->point, "--at");

    const Profile p = load_profile(o.file);
    if (ready) ready(p);
    // no --backend: compiled wherever it exists (at most 17 digits)
    const bool compiled = o.backend == "compiled" || quadrature || (o.backend.empty() && o.digits <= 17);
    const int digits = o.digits > 0 ? o.digits : (compiled ? 17 : 20);
    const ValueMap values = parse_sets(p, o.sets, {"astar", "f", "xref", "nu", "beta"});
    if (o.plane != "strain" && o.plane != "stress") throw UsageError("--plane must be 'strain' or 'stress'");
    Derivation d(p, values);
    ExactBackend backend(d, values, digits);
    ExactMechanics mech(backend);
    const int shown = std::max(digits, 17);
    const std::string f = spec->name;
    auto need = [&](const std::string& name) -> numeric {
        if (auto it = values.find(name); it != values.end()) return it->second;
        if (const ParamDecl* q = p.find_param(name)) {  // e.g. the profile's own nu
            if (name == "nu") check_poisson(q->value, p.file + ": the parameter nu");
            return q->value;
        }
        throw UsageError("--field " + f + " needs " + name + ": --set " + name + "=VALUE");
    };
    auto tangential = [&] {
        const Tangential t{need("astar"), need("f")};
        check_tangential(backend.contact_length(), t);
        return t;
    };
    auto optional_tangential = [&]() -> std::optional<Tangential> {
        if (values.count("astar") || values.count("f")) return tangential();
        return std::nullopt;
    };
    // Dundurs' beta: given, or of a rigid punch on a body of Poisson's ratio nu
    auto coupling = [&]() -> numeric {
        if (auto it = values.find("beta"); it != values.end()) return it->second;
        if (!values.count("nu") && !p.find_param("nu"))
            throw UsageError("--field " + f +
                             " couples the normal and tangential problems: --set nu=VALUE (a rigid "
                             "punch on a body of Poisson's ratio nu) or --set beta=VALUE (Dundurs' beta of the pair)");
        return MaterialPair{{1, need("nu")}, std::nullopt, o.plane == "stress" ? Plane::stress : Plane::strain}
            .dundurs_beta();
    };

    // Admissibility first (p'(s) >= 0, p >= 0, separation), so that no partial output is written.
    if (f == "force" || f == "edge" || f == "frame") {
        for (const Item& it : items) {
            if (!it.values[0].is_positive()) throw UsageError(f + ": a must be > 0");
            check_contact(backend, it.values[0], 16);
        }
    } else if (f != "dforce") {
        check_contact(backend, backend.contact_length(), 16);
    }

    std::unique_ptr<CompiledBackend> cb;
    std::unique_ptr<QuadratureRoutes> qr;
    if (quadrature) {
        qr = std::make_unique<QuadratureRoutes>(p, values, o.tol == -1 ? std::nullopt : std::optional<double>(o.tol));
        cb = std::make_unique<CompiledBackend>(qr->derivation, qr->values, spec->closed_forms);
    } else if (compiled) try {
            cb = std::make_unique<CompiledBackend>(d, values, spec->closed_forms);
        } catch (const CompileError& e) {
            if (o.backend == "compiled") throw;  // asked for: the error; else the exact backend
            warn(std::string(e.what()) + "\nusing the exact backend instead");
        }
    auto dbl = [](double v) { return format_double(v, 17); };

    // displacements are lines (marched out from the edges): all points in one go
    std::vector<std::string> line;
    if (f == "uz" || f == "ux") {
        const std::optional<Tangential> t = optional_tangential();
        const numeric beta = f == "ux" || t ? coupling() : numeric(0);  // uz alone: no tangential load to couple
        std::vector<numeric> xs;
        for (const Item& it : items) xs.push_back(it.values[0]);
        const numeric xref = need("xref");
        if (cb) {
            std::vector<double> dx;
            for (const numeric& x : xs) dx.push_back(x.to_double());
            const double a = cb->contact_length(), as = t ? t->astar.to_double() : 0, fr = t ? t->f.to_double() : 0;
            for (const double v : f == "uz" ? cb->uz_line(a, as, fr, beta.to_double(), dx, xref.to_double())
                                            : cb->ux_line(a, as, fr, beta.to_double(), dx, xref.to_double()))
                line.push_back(dbl(v));
        } else {
            const numeric a = backend.contact_length();
            for (const numeric& v : f == "uz" ? mech.uz_line(a, xs, xref, t, beta) : mech.ux_line(a, t, xs, xref, beta))
                line.push_back(format_number(v, shown));
        }
    }
    // the point fields of the compiled backend: all points through its block kernels, on all cores
    const bool point_field =
        f == "pressure" || f == "traction" || f == "stress" || f == "potential" || f == "dpotential";
    if (cb && point_field) {
        const size_t n = items.size();
        const bool complex_point = f == "stress" || f == "potential" || f == "dpotential";
        std::vector<double> x(n), z(complex_point ? n : 0);
        for (size_t i = 0; i < n; ++i) {
            x[i] = items[i].values[0].to_double();
            if (complex_point && !((z[i] = items[i].values[1].to_double()) < 0))
                throw UsageError(f + ": z must be < 0 (the body is z < 0)");
        }
        const double a = cb->contact_length();
        const int width = f == "stress" ? 4 : complex_point ? 2 : 1;
        std::vector<double> v(n * size_t(width));
        std::function<void(Eigen::Index, Eigen::Index)> block;
        if (f == "pressure") {
            block = [&](Eigen::Index b, Eigen::Index e) { cb->pressure_line(a, &x[b], &v[b], size_t(e - b)); };
        } else if (f == "traction") {
            const Tangential t = tangential();
            const double as = t.astar.to_double(), fr = t.f.to_double();
            block = [&, as, fr](Eigen::Index b, Eigen::Index e) {
                cb->traction_line(a, as, fr, &x[b], &v[b], size_t(e - b));
            };
        } else if (f == "stress") {
            double as = 0, fr = 0;
            if (values.count("astar") || values.count("f")) {
                const Tangential t = tangential();
                as = t.astar.to_double(), fr = t.f.to_double();
            }
            const double nu = need("nu").to_double();
            const bool strain = o.plane != "stress";
            block = [&, as, fr, nu, strain](Eigen::Index b, Eigen::Index e) {
                cb->stress_line(a, as, fr, &x[b], &z[b], size_t(e - b), nu, strain, &v[4 * b]);
            };
        } else {
            block = [&](Eigen::Index b, Eigen::Index e) {
                std::vector<std::complex<double>> w(size_t(e - b)), r(size_t(e - b));
                for (Eigen::Index i = b; i < e; ++i) w[size_t(i - b)] = {x[i], z[i]};
                cb->potential_line(a, w.data(), r.data(), w.size(), f == "dpotential");
                for (Eigen::Index i = b; i < e; ++i)
                    v[2 * i] = r[size_t(i - b)].real(), v[2 * i + 1] = r[size_t(i - b)].imag();
            };
        }
        parallel_ranges(static_cast<Eigen::Index>(n), block, 0, f);
        for (size_t i = 0; i < n; ++i) {
            std::string cells;
            for (int c = 0; c < width; ++c) cells += "," + dbl(v[i * size_t(width) + size_t(c)]);
            line.push_back(cells);
        }
    }
    std::ostringstream out;
    const auto& unknown = p.unknown;  // the frame of a 'solve' profile comes with its unknown
    out << spec->inputs << "," << spec->outputs << (f == "frame" && unknown ? "," + unknown->name : "") << "\n";
    for (const Item& it : items) {
        out << (spec->point ? it.text.substr(0, it.text.find(':')) + "," + it.text.substr(it.text.find(':') + 1)
                            : it.text);
        const numeric& v0 = it.values[0];
        if (cb) {
            const double x = v0.to_double();
            if (f == "dforce") out << "," << dbl(cb->dforce(x));
            else if (f == "force") out << "," << dbl(cb->force(x));
            else if (f == "edge") {
                const auto k = cb->edge_factors(x);
                out << "," << dbl(k.first) << "," << dbl(k.second);
            } else if (point_field) out << line[static_cast<size_t>(&it - items.data())];
            else if (f == "frame") {
                const double x0 = cb->frame_x0(x);
                out << "," << dbl(x0) << "," << dbl(x0 + x);
                if (unknown) out << "," << dbl(cb->unknown(x));
            } else if (f == "tforce") {
                const Tangential t{v0, need("f")};
                check_tangential(cb->contact_length(), t);
                out << "," << dbl(cb->tforce(cb->contact_length(), x, t.f.to_double()));
            } else if (f == "uz" || f == "ux") out << "," << line[static_cast<size_t>(&it - items.data())];
        } else if (f == "dforce") out << "," << format_value([&] { return backend.dforce(v0); }, shown);
        else if (f == "force") out << "," << format_value([&] { return backend.force(v0); }, shown);
        else if (f == "pressure") out << "," << format_value([&] { return backend.pressure(v0); }, shown);
        else if (f == "traction") {
            const Tangential t = tangential();
            out << "," << format_value([&] { return mech.traction(backend.contact_length(), t, v0); }, shown);
        } else if (f == "tforce") {
            out << "," << format_value([&] { return mech.tforce(backend.contact_length(), {v0, need("f")}); }, shown);
        } else if (f == "uz" || f == "ux") {
            out << "," << line[static_cast<size_t>(&it - items.data())];
        } else if (f == "stress") {
            std::optional<Tangential> t;
            if (values.count("astar") || values.count("f")) t = tangential();
            const StressState st = mech.stress(backend.contact_length(), t, v0, it.values[1], need("nu"),
                                               o.plane == "stress" ? Plane::stress : Plane::strain);
            for (const numeric& c : {st.sigma_x, st.sigma_z, st.tau_xz, st.von_mises})
                out << "," << format_number(c, shown);
        } else if (f == "frame") {
            const numeric x0 = backend.frame_x0(v0);
            out << "," << format_number(x0, shown) << "," << format_number(x0 + v0, shown);
            if (unknown) out << "," << format_number(backend.unknown(v0), shown);
        } else if (f == "edge") {
            const auto k = backend.edge_factors(v0);
            out << "," << format_number(k.first, shown) << "," << format_number(k.second, shown);
        } else {
            const numeric v =
                f == "potential" ? backend.potential(v0, it.values[1]) : backend.dpotential(v0, it.values[1]);
            out << "," << format_number(v.real(), shown) << "," << format_number(v.imag(), shown);
        }
        out << "\n";
    }
    return out.str();
}

namespace {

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
