// `punchline eval FILE --field F --at LIST`: CSV of one field at a list of points.
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "punchline/admissibility.hpp"
#include "punchline/evaluation.hpp"
#include "punchline/fields.hpp"
#include "punchline/grid.hpp"
#include "punchline/material.hpp"
#include "punchline/mechanics.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/scene.hpp"

namespace punchline::cli {

using namespace GiNaC;

namespace {

struct Options : EvalRequest {
    std::string out;
    bool force = false;
    bool with_error = false;
};

// The N of "LO:HI:N", checked: an integer from 1 to the points the command line takes.
long range_count(const std::string& tok, const std::vector<std::string>& parts, const std::string& option) {
    const auto n = parse_exact_number(parts[2]);
    if (!n || !n->is_pos_integer() || *n > numeric(static_cast<long>(max_listed_points)))
        throw UsageError("bad " + option + " range '" + tok + "': the count '" + parts[2] +
                         "' must be an integer from 1 to " + std::to_string(max_listed_points));
    return n->to_long();
}

// "LO:HI:N": N equally spaced exact values from LO to HI (N >= 2), or N = 1: LO alone.
std::vector<numeric> parse_range(const std::string& tok, const std::vector<std::string>& parts,
                                 const std::string& option) {
    const auto lo = parse_exact_number(parts[0]), hi = parse_exact_number(parts[1]);
    for (const auto& [value, text] : {std::pair{lo, parts[0]}, std::pair{hi, parts[1]}})
        if (!value) throw UsageError("bad " + option + " range '" + tok + "': '" + text + "' is not a number");
    return equally_spaced(*lo, *hi, range_count(tok, parts, option));
}

}  // namespace

std::vector<Item> parse_items(const std::string& list, bool pairs, const std::string& option) {
    std::vector<Item> items;
    const std::vector<std::string> toks = split_text(list, ',');
    auto check_size = [&](size_t n) {
        if (n > max_listed_points)
            throw UsageError(option + " has " + std::to_string(n) + " items: at most " +
                             std::to_string(max_listed_points));
    };
    if (pairs && toks.size() == 2 && split_text(toks[0], ':').size() == 3 && split_text(toks[1], ':').size() == 3) {
        // the grid's size checked before a point is made
        check_size(size_t(range_count(toks[0], split_text(toks[0], ':'), option)) *
                   size_t(range_count(toks[1], split_text(toks[1], ':'), option)));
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
            check_size(items.size() + size_t(range_count(tok, parts, option)));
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

// --memory "W0:G0,W1:G1,...,Wn": the flat punches of widths (W_k, W_k+1] carry the tangential
// coefficient G_k (friction.hpp), as a manifest's or Python's memory gives them. The order and the
// bounds are the Evaluation's to check (against a); here only the form.
FrictionMemory<numeric> parse_memory(const std::string& text) {
    FrictionMemory<numeric> m;
    const std::vector<std::string> items = split_text(text, ',');
    if (items.size() < 2 || items.size() > max_listed_points)
        throw UsageError("bad --memory '" + text +
                         "': expected W0:G0,W1:G1,...,Wn (widths and coefficients), "
                         "at least one piece");
    for (size_t k = 0; k < items.size(); ++k) {
        const std::vector<std::string> parts = split_text(items[k], ':');
        const bool last = k + 1 == items.size();
        if (parts.size() != (last ? 1u : 2u))
            throw UsageError("bad --memory item " + std::to_string(k + 1) + " '" + items[k] + "': expected " +
                             (last ? "the last width alone" : "WIDTH:COEFFICIENT"));
        for (size_t j = 0; j < parts.size(); ++j) {
            const auto v = parse_exact_number(parts[j]);
            if (!v)
                throw UsageError("bad --memory item " + std::to_string(k + 1) + ": '" + parts[j] + "' is not a number");
            (j == 0 ? m.width : m.g).push_back(*v);
        }
    }
    return m;
}

// An eval request read and checked: its items as typed (the CSV's input columns) and its evaluation.
struct Request {
    const FieldSpec& spec;
    std::vector<Item> items;
    std::unique_ptr<Evaluation> evaluation;
};

// A step of a scene's load history as eval reads it: the profile with the scene's compliance, the
// values (the scene's parameters with --set's, the step's contact, the material's nu and beta), the
// step's memory from the history solved as `run` solves it, and the step's forces and zones.
struct SceneStep {
    Profile profile;
    ValueMap values;
    FrictionMemory<numeric> memory;
    EvalSettings settings;
    std::string note;
};

SceneStep scene_step(const EvalRequest& o, const std::function<void(const Profile&)>& ready) {
    if (o.file.size() >= 5 && o.file.compare(o.file.size() - 5, 5, ".prof") == 0)
        throw UsageError("--step takes a scene (.scene) and evaluates a step of its load history; '" + o.file +
                         "' is a profile (for a state of friction of your own: --memory)");
    Scene sc = load_scene(o.file);
    if (o.step > static_cast<int>(sc.steps.size()))
        throw UsageError("--step " + std::to_string(o.step) + ": " + o.file + " has " +
                         std::to_string(sc.steps.size()) + " steps (numbered from 1)");
    if (!o.memory.empty()) throw UsageError("--memory or --step, not both: a step's memory is its history's");
    Profile p = sc.profile;
    p.set_compliance(sc.material.compliance());
    if (ready) ready(p);
    ValueMap sets = parse_sets(p, o.sets, {"xref"});
    if (sets.count("a")) throw UsageError("--set a: with --step the contact is the step's");
    for (const auto& [name, v] : sets)
        if (name != "xref") sc.parameters[name] = v;
    Derivation d(p, sc.parameters);
    ExactBackend b(d, sc.parameters, std::max(sc.digits, 17));
    ExactMechanics m(b);
    const std::vector<StepState> steps = solve_history(sc, b, m);
    const StepState& st = steps[size_t(o.step) - 1];
    SceneStep r{p, sc.parameters, st.memory, o, ""};
    r.values["a"] = st.a, r.values["nu"] = sc.material.body.nu, r.values["beta"] = sc.material.dundurs_beta();
    if (sets.count("xref")) r.values["xref"] = sets.at("xref");
    r.settings.plane = sc.material.plane == Plane::strain ? "strain" : "stress";
    r.note = "step " + std::to_string(o.step) + " of " + o.file + ": a = " + short_number(st.a) +
             ", P = " + short_number(st.P) + ", Q = " + short_number(st.Q.value_or(0));
    if (sc.general_history()) {
        std::string zones;
        for (const StepZone& z : step_zones(b, st))
            zones += std::string(zones.empty() ? "" : ", ") + (z.stick ? "stick" : "slip") + " [" +
                     short_number(z.left) + ", " + short_number(z.right) + "]" +
                     (z.direction ? std::string(z.direction > 0 ? " (+)" : " (-)") : "");
        r.note += "; zones: " + zones;
    } else if (st.astar) {
        r.note += ", stick length a* = " + short_number(*st.astar);
    }
    return r;
}

// The points of the request, the exact values as typed
EvalPoints points_of(const Request& r) {
    EvalPoints points;
    for (const Item& it : r.items) {
        points.x.push_back(it.values[0].to_double());
        points.exact_x.push_back(it.values[0]);
        if (!r.spec.point) continue;
        points.z.push_back(it.values[1].to_double());
        points.exact_z.push_back(it.values[1]);
    }
    return points;
}

Request read(const EvalRequest& o, const std::function<void(const Profile&)>& ready) {
    const EvalSettings& s = o;
    Request r{check_settings(s), {}, nullptr};
    r.items = parse_items(o.at, r.spec.point, "--at");
    if (o.step) {
        SceneStep st = scene_step(o, ready);
        std::cerr << "punchline: " << st.note << "\n";  // the step's state beside its fields
        r.evaluation = std::make_unique<Evaluation>(st.profile, st.values, st.settings, points_of(r), nullptr,
                                                    std::move(st.memory));
        return r;
    }
    const Profile p = load_profile(o.file);
    if (ready) ready(p);
    const ValueMap values = parse_sets(p, o.sets, evaluation_value_names());
    std::optional<FrictionMemory<numeric>> memory;
    if (!o.memory.empty()) memory = parse_memory(o.memory);
    r.evaluation = std::make_unique<Evaluation>(p, values, s, points_of(r), nullptr, std::move(memory));
    return r;
}

// The CSV: the items as typed, then the values (a compiled backend's doubles with 17 digits, the
// exact backend's text)
std::string csv(const Request& r, const EvalTable& t) {
    std::string out = r.spec.inputs;
    for (const std::string& c : t.columns) out += "," + c;
    out += "\n";
    char buf[64];
    for (size_t i = 0; i < t.rows; ++i) {
        const std::string& text = r.items[i].text;
        out += r.spec.point ? text.substr(0, text.find(':')) + "," + text.substr(text.find(':') + 1) : text;
        for (size_t c = 0; c < t.columns.size(); ++c) {
            out += ',';
            const size_t k = i * t.columns.size() + c;
            if (t.text.empty()) out.append(buf, format_double_to(buf, t.values[k], 17));
            else out += t.text[k];
        }
        out += "\n";
    }
    return out;
}

}  // namespace

std::string evaluate_csv(const EvalRequest& o, const std::function<void(const Profile&)>& ready,
                         std::pair<double, double>* contact) {
    const Request r = read(o, ready);
    const std::unique_ptr<CompiledBackend> cb = r.evaluation->compiled(o.tol);
    if (contact) *contact = r.evaluation->contact();
    return csv(r, r.evaluation->table(cb.get()));
}

namespace {

// The quadrature backend's error estimate: the same request at a tolerance 1000 times tighter, and
// per output column err_NAME = |value - that value|, both on one derivation and one admissibility
// check. Where the quadrature has converged the tighter value has about twice the digits, so the difference is the
// error of the first (a bound in practice, not a proof). It is the quadrature's error: double precision's rounding
// (about 1e-15 of the value, up to 1e-12 of the field's scale at the extremes) comes on top.
std::string with_error_columns(const EvalRequest& o, const std::function<void(const Profile&)>& ready) {
    if (o.backend != "quadrature") throw UsageError("--with-error is the quadrature backend's: --backend quadrature");
    const Request r = read(o, ready);
    const std::unique_ptr<CompiledBackend> cb = r.evaluation->compiled(o.tol),
                                           tighter = r.evaluation->compiled(1e-3 * (o.tol == -1 ? 1e-10 : o.tol));
    const EvalTable t = r.evaluation->table(cb.get()), ref = r.evaluation->table(tighter.get());
    const std::vector<std::string> rows = split_text(csv(r, t), '\n');
    std::string out = rows[0];
    for (const std::string& c : t.columns) out += ",err_" + c;
    out += "\n";
    for (size_t i = 0; i < t.rows; ++i) {
        out += rows[i + 1];
        for (size_t k = i * t.columns.size(); k < (i + 1) * t.columns.size(); ++k) {
            const double v = t.values[k], w = ref.values[k];
            if (v == w || (std::isnan(v) && std::isnan(w))) out += ",0";  // also inf next to inf
            else out += "," + format_double(1.01 * std::abs(v - w), 3);   // three digits, rounded up (1% up)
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
    c->add_option("--step", o->step,
                  "FILE is a scene: evaluate at the end of this step of its load history (from 1), as `run` "
                  "solves it (the step's contact and memory, the scene's material); standard error gives the "
                  "step's forces and stick and slip zones. --set then changes the scene's parameters (and xref)")
        ->check(CLI::Validator(
            [](std::string& v) {
                const auto n = parse_exact_number(v);
                return n && n->is_pos_integer() && *n <= numeric(1000000) ? std::string()
                                                                          : "must be a step number from 1, not " + v;
            },
            "K"));
    c->add_option("--memory", o->memory,
                  "A load history's state of friction in place of astar and f: W0:G0,W1:G1,...,Wn, the flat "
                  "punches of widths (Wk, Wk+1] carrying the tangential coefficient Gk (|Gk| <= f), widths "
                  "increasing up to a, as a scene's manifest lists them (traction, ux, uz, stress)");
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
                  "Significant digits (exact: default 20, at least 17 are printed; compiled: 17)")
        ->check(digits_check());
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
