// Parameter studies: a scene's load history at every point of a product of varied values, on the
// compiled kernels in double precision, points over all cores (sweep.hpp).
//
// Three stages per chunk of points: set-up on the calling thread (the values, the derivation for
// the point's structural parameters, a CompiledBackend: GiNaC work, which is not thread-safe),
// evaluation on every core (the load history solved in double, the sampled admissibility checks,
// the reports: kernels only), then the parameter constraints at the solved lengths (GiNaC again).
#include "punchline/sweep.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "punchline/admissibility.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/fields.hpp"
#include "punchline/grid.hpp"
#include "punchline/load_history.hpp"
#include "punchline/output.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

using GiNaC::numeric;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t max_sweep_points = 10000000;

// --- the varied names ----------------------------------------------------------------------

// Where a varied value goes.
struct Target {
    enum class Kind {
        parameter,
        friction,
        body_E,
        body_nu,
        punch_E,
        punch_nu,
        step_length,
        step_force,
        step_tangential,
        tangential_scale
    } kind;
    std::string parameter;  // kind parameter
    std::size_t step = 0;   // step kinds: 0-based index into the history
};

// The names a scene offers for variation, for "did you mean".
std::vector<std::string> variable_names(const Scene& s) {
    std::vector<std::string> names = {"friction", "material.E", "material.nu"};
    if (s.material.punch) names.insert(names.end(), {"material.punch.E", "material.punch.nu"});
    for (const ParamDecl& p : s.profile.params)
        if (p.name != "A") names.push_back(p.name);
    int normal = 0, tangential = 0, general = 0;
    for (const LoadStep& st : s.steps) {
        if (st.kind == LoadStep::Kind::general) {
            if (general == 0) names.push_back("history.tangential_scale");
            const std::string base = "step." + std::to_string(++general);
            names.insert(names.end(), {base + ".contact", base + ".force", base + ".tangential"});
            continue;
        }
        const bool n = st.kind == LoadStep::Kind::normal;
        const std::string base =
            n ? "normal." + std::to_string(++normal) : "tangential." + std::to_string(++tangential);
        names.push_back(base + (n ? ".contact" : ".stick"));
        names.push_back(base + ".force");
    }
    return names;
}

// Whether a profile parameter enters the scene's fields (after the scene set the compliance: the
// profile's own E and nu then no longer do).
bool enters(const Profile& p, const GiNaC::symbol& s) {
    if (p.gap.has(s) || p.frame_x0.has(s)) return true;
    if (p.unknown && (p.unknown->lo.has(s) || p.unknown->hi.has(s))) return true;
    return false;
}

// `step.K.ENTRY` of a [[step]] history: ENTRY is contact, force or tangential of the K-th step
template <class Unknown>
Target resolve_step(const Scene& s, const std::string& given, const std::string& rest, int last_step,
                    const Unknown& unknown) {
    using K = Target::Kind;
    const std::size_t dot = rest.find('.');
    const std::string number = rest.substr(0, dot), entry = dot == std::string::npos ? "" : rest.substr(dot + 1);
    if (number.empty() || number.size() > 8 || number.find_first_not_of("0123456789") != std::string::npos)
        throw unknown();
    const long k = std::stol(number);
    if (!s.general_history())
        throw UsageError("--vary: '" + given + "': " + s.file + " has no [[step]] history (its steps are [[normal]] " +
                         "and [[tangential]] tables: normal.K.*, tangential.K.*)");
    if (k < 1 || k > static_cast<long>(s.steps.size()))
        throw UsageError("--vary: '" + given + "': " + s.file + " has " + std::to_string(s.steps.size()) +
                         " [[step]] entries");
    if (entry != "contact" && entry != "force" && entry != "tangential") throw unknown();
    if (k > last_step)
        throw UsageError("--vary: '" + given + "' is step " + std::to_string(k) +
                         " of the history, after the reported step " + std::to_string(last_step) +
                         ": it changes nothing reported");
    const K kind = entry == "contact" ? K::step_length : entry == "force" ? K::step_force : K::step_tangential;
    return {kind, "", std::size_t(k - 1)};
}

Target resolve(const Scene& s, const Profile& compliant, const std::string& given, int last_step) {
    const std::string name = given.rfind("parameters.", 0) == 0 ? given.substr(11) : given;
    auto unknown = [&] {
        const std::string near = nearest_name(given, variable_names(s));
        return UsageError("--vary: '" + given + "' is not a parameter, material entry or step of " + s.file +
                          (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                          "; it takes profile parameters, friction, material.E, material.nu, material.punch.E, "
                          "material.punch.nu, normal.K.contact, normal.K.force, tangential.K.stick, "
                          "tangential.K.force, step.K.contact, step.K.force, step.K.tangential, "
                          "history.tangential_scale");
    };
    using K = Target::Kind;
    if (name == "friction" || name == "material.friction") return {K::friction, "", 0};
    if (name == "material.E") return {K::body_E, "", 0};
    // in plane stress A = 2/E1 (+ 2/E2) and the in-plane stresses are free of nu: no reported
    // quantity would change (only Dundurs' beta, which the sweep does not report)
    if ((name == "material.nu" || name == "material.punch.nu") && s.material.plane == Plane::stress)
        throw UsageError("--vary: '" + given + "' does not enter " + s.file + ": in plane stress the compliance is " +
                         "2/E and the in-plane stresses do not depend on Poisson's ratio; vary material.E, or set " +
                         "plane = \"strain\"");
    if (name == "material.nu") return {K::body_nu, "", 0};
    if (name == "material.punch.E" || name == "material.punch.nu") {
        if (!s.material.punch) throw UsageError("--vary: '" + given + "': the punch of " + s.file + " is rigid");
        return {name == "material.punch.E" ? K::punch_E : K::punch_nu, "", 0};
    }
    if (name.rfind("step.", 0) == 0) return resolve_step(s, given, name.substr(5), last_step, unknown);
    if (name == "history.tangential_scale") {  // every [[step]]'s tangential force times the value
        if (!s.general_history()) throw UsageError("--vary: '" + given + "': " + s.file + " has no [[step]] history");
        return {Target::Kind::tangential_scale, "", 0};
    }
    for (const char* kind : {"normal.", "tangential."}) {
        if (name.rfind(kind, 0) != 0) continue;
        const bool normal = std::string(kind) == "normal.";
        const std::string rest = name.substr(std::string(kind).size());
        const std::size_t dot = rest.find('.');
        const std::string number = rest.substr(0, dot), entry = dot == std::string::npos ? "" : rest.substr(dot + 1);
        if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos) throw unknown();
        const long k = std::stol(number);
        long seen = 0;
        for (std::size_t i = 0; i < s.steps.size(); ++i) {
            if ((s.steps[i].kind == LoadStep::Kind::normal) != normal || ++seen != k) continue;
            const std::string length = normal ? "contact" : "stick";
            if (entry != length && entry != "force") throw unknown();
            if (static_cast<int>(i) + 1 > last_step)
                throw UsageError("--vary: '" + given + "' is step " + std::to_string(i + 1) +
                                 " of the history, after the reported step " + std::to_string(last_step) +
                                 ": it changes nothing reported");
            return {entry == "force" ? K::step_force : K::step_length, "", i};
        }
        throw UsageError("--vary: '" + given + "': " + s.file + " has " + std::to_string(seen) + " [[" +
                         std::string(kind).substr(0, std::string(kind).size() - 1) + "]] steps");
    }
    const ParamDecl* p = compliant.find_param(name);
    if (!p || name == "A") throw unknown();
    if (!enters(compliant, p->symbol))
        throw UsageError("--vary: the profile parameter '" + name + "' does not enter this scene (the scene's " +
                         "[material] gives the compliance A); vary material.E or material.nu instead");
    return {K::parameter, name, 0};
}

// --- the reports ---------------------------------------------------------------------------

// What one point's history reached at the reported step.
struct State {
    double a = 0, P = 0;
    bool tangential = false;
    double astar = 0, Q = 0, f = 0;
    FrictionMemory<double> memory;  // the state of friction the fields read
    std::optional<double> energy;   // a [[step]] history: the last closed cycle's, at or before the step
    double cycle_from = 0;          // and the step (1-based) it began at
    // that cycle's extremes: the states of its steps with the largest and the smallest Q
    std::vector<State> extremes;
};

// GSL reports through a global handler, which by default aborts: off while a sweep runs (every
// status is checked), restored after.
struct GslErrorsOff {
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    ~GslErrorsOff() { gsl_set_error_handler(old); }
};

struct Peak {
    double value, x, z;
};

// The pressure's maximum over the contact: 256 cell midpoints, then Brent's method around the best.
Peak peak_pressure(const CompiledBackend& b, double a, double tol) {
    const double x0 = b.frame_x0(a);
    for (const double edge : {x0, x0 + a})
        if (const double p = b.pressure_at(a, edge); std::isinf(p)) return {p, edge, 0};
    constexpr int n = 256;
    double x[n], p[n];
    for (int i = 0; i < n; ++i) x[i] = x0 + a * (i + 0.5) / n;
    b.pressure_line(a, x, p, n);
    const int best =
        static_cast<int>(std::max_element(p, p + n, [](double u, double v) { return std::isnan(u) || u < v; }) - p);
    Peak peak{p[best], x[best], 0};
    struct Data {
        const CompiledBackend* b;
        double a;
    } data{&b, a};
    gsl_function f;
    f.function = [](double t, void* d) {
        const auto* q = static_cast<const Data*>(d);
        const double v = q->b->pressure_at(q->a, t);
        return std::isfinite(v) ? -v : 0.0;
    };
    f.params = &data;
    double lo = best > 0 ? x[best - 1] : x0, hi = best < n - 1 ? x[best + 1] : x0 + a;
    const double f_lo = f.function(lo, &data), f_hi = f.function(hi, &data);
    if (!(f_lo > -peak.value && f_hi > -peak.value)) return peak;  // no bracket
    gsl_min_fminimizer* m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (gsl_min_fminimizer_set_with_values(m, &f, x[best], -peak.value, lo, f_lo, hi, f_hi) == GSL_SUCCESS)
        for (int i = 0; i < 100; ++i) {
            if (gsl_min_fminimizer_iterate(m) != GSL_SUCCESS) break;
            lo = gsl_min_fminimizer_x_lower(m), hi = gsl_min_fminimizer_x_upper(m);
            if (gsl_min_test_interval(lo, hi, tol * a, 0) == GSL_SUCCESS) break;
        }
    if (-gsl_min_fminimizer_f_minimum(m) > peak.value)
        peak = {-gsl_min_fminimizer_f_minimum(m), gsl_min_fminimizer_x_minimum(m), 0};
    gsl_min_fminimizer_free(m);
    return peak;
}

// Von Mises' maximum in the box below the contact (sweep.hpp's SweepTolerances).
Peak max_von_mises(const CompiledBackend& b, const State& s, double nu, bool plane_strain, const SweepTolerances& tol) {
    const double a = s.a, x0 = b.frame_x0(a);
    for (const double edge : {x0, x0 + a})
        if (const double p = b.pressure_at(a, edge); std::isinf(p)) return {HUGE_VAL, edge, 0};
    // the box as x = xc + hx sin(u), z = zc + hz sin(v): the simplex moves freely, the points stay in
    const double xc = x0 + a / 2, hx = a, ztop = -tol.surface * a, zc = (ztop - a) / 2, hz = (a + ztop) / 2;
    constexpr int nx = 81, nz = 40;
    std::vector<double> gx(nx * nz), gz(nx * nz), st(4 * nx * nz);
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nx; ++i) {
            const double r = double(j) / (nz - 1);
            gx[size_t(j * nx + i)] = xc + hx * (2.0 * i / (nx - 1) - 1);
            gz[size_t(j * nx + i)] = ztop - (a + ztop) * r * r;  // denser towards the surface
        }
    b.stress_line(a, s.memory, gx.data(), gz.data(), gx.size(), nu, plane_strain, st.data());
    auto vm = [&](int i, int j) {
        const double v = st[4 * size_t(j * nx + i) + 3];
        return std::isfinite(v) ? v : -HUGE_VAL;
    };
    // the grid's local maxima, best first: a start each for the three best within 5% of the best
    std::vector<std::pair<double, int>> starts;
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nx; ++i) {
            bool top = vm(i, j) > -HUGE_VAL;
            for (int dj = -1; dj <= 1 && top; ++dj)
                for (int di = -1; di <= 1 && top; ++di)
                    if ((di || dj) && i + di >= 0 && i + di < nx && j + dj >= 0 && j + dj < nz)
                        top = vm(i, j) >= vm(i + di, j + dj);
            if (top) starts.push_back({vm(i, j), j * nx + i});
        }
    std::sort(starts.begin(), starts.end(), std::greater<>());
    if (starts.empty()) return {nan, nan, nan};
    Peak best{starts[0].first, gx[size_t(starts[0].second)], gz[size_t(starts[0].second)]};
    struct Data {
        const CompiledBackend* b;
        const State* s;
        double nu, xc, hx, zc, hz;
        bool plane_strain;
        double x(const gsl_vector* v) const { return xc + hx * std::sin(gsl_vector_get(v, 0)); }
        double z(const gsl_vector* v) const { return zc + hz * std::sin(gsl_vector_get(v, 1)); }
    } data{&b, &s, nu, xc, hx, zc, hz, plane_strain};
    gsl_multimin_function fn;
    fn.n = 2;
    fn.params = &data;
    fn.f = [](const gsl_vector* v, void* p) {
        const auto* d = static_cast<const Data*>(p);
        const double x = d->x(v), z = d->z(v);
        double r[4];
        d->b->stress_line(d->s->a, d->s->memory, &x, &z, 1, d->nu, d->plane_strain, r);
        return std::isfinite(r[3]) ? -r[3] : 0.0;
    };
    gsl_vector* start = gsl_vector_alloc(2);
    gsl_vector* step = gsl_vector_alloc(2);
    gsl_multimin_fminimizer* m = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
    // a maximum of the grid well below the best cannot overtake it within a grid cell
    for (std::size_t k = 0; k < std::min<std::size_t>(3, starts.size()) && starts[k].first >= 0.95 * best.value; ++k) {
        const std::size_t g = std::size_t(starts[k].second);
        gsl_vector_set(start, 0, std::asin(std::clamp((gx[g] - xc) / hx, -1.0, 1.0)));
        gsl_vector_set(start, 1, std::asin(std::clamp((gz[g] - zc) / hz, -1.0, 1.0)));
        gsl_vector_set(step, 0, 0.5 / (nx - 1));  // about a grid cell
        gsl_vector_set(step, 1, 0.5 / (nz - 1));
        if (gsl_multimin_fminimizer_set(m, &fn, start, step) != GSL_SUCCESS) continue;
        for (int i = 0; i < 1000; ++i) {
            if (gsl_multimin_fminimizer_iterate(m) != GSL_SUCCESS) break;
            if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m), tol.position) == GSL_SUCCESS) break;
        }
        if (const double v = -gsl_multimin_fminimizer_minimum(m); v > best.value)
            best = {v, data.x(gsl_multimin_fminimizer_x(m)), data.z(gsl_multimin_fminimizer_x(m))};
    }
    gsl_multimin_fminimizer_free(m);
    gsl_vector_free(start);
    gsl_vector_free(step);
    return best;
}

// The quantities asked for, checked against the step (empty: all that apply to it).
std::vector<std::string> chosen_quantities(const std::vector<std::string>& asked, bool tangential, bool general,
                                           int step) {
    std::vector<std::string> chosen, all;
    for (const SweepQuantity& q : sweep_quantities()) {
        all.push_back(q.name);
        // the energy only when asked: a point whose history closes no cycle has none
        if (asked.empty() && (tangential || !q.tangential) && !q.per_cycle) chosen.push_back(q.name);
    }
    for (const std::string& r : asked) {
        const auto q = std::find_if(sweep_quantities().begin(), sweep_quantities().end(),
                                    [&](const SweepQuantity& s) { return s.name == r; });
        if (q == sweep_quantities().end()) {
            const std::string near = nearest_name(r, all);
            std::string list;
            for (const std::string& n : all) list += (list.empty() ? "" : ", ") + n;
            throw UsageError("--report: no quantity '" + r + "'" +
                             (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; there are " + list);
        }
        if (q->tangential && !tangential)
            throw UsageError("--report " + r + ": step " + std::to_string(step) + " is a [[normal]] step; " + r +
                             " needs a [[tangential]] one (--step)");
        if (q->per_cycle && !general)
            throw UsageError("--report " + r + ": a cycle's quantities need a history of [[step]] entries");
        if (std::find(chosen.begin(), chosen.end(), r) != chosen.end()) throw UsageError("--report: '" + r + "' twice");
        chosen.push_back(r);
    }
    return chosen;
}

}  // namespace

// --- parsing ---------------------------------------------------------------------------------

SweepAxis parse_vary(const std::string& spec) {
    const std::size_t eq = spec.find('=');
    auto bad = [&](const std::string& why) {
        return UsageError("--vary '" + spec + "': " + why + " (NAME=LO:HI:N or NAME=V1,V2,...)");
    };
    if (eq == std::string::npos || eq == 0) throw bad("no NAME=");
    SweepAxis axis{spec.substr(0, eq), {}};
    const std::string values = spec.substr(eq + 1);
    auto number = [&](const std::string& t) {
        const auto v = parse_exact_number(t);
        if (!v) throw bad("'" + t + "' is not a number");
        return *v;
    };
    const std::vector<std::string> range = split_text(values, ':');
    if (range.size() == 3) {
        const numeric lo = number(range[0]), hi = number(range[1]);
        const std::string& n = range[2];
        if (n.empty() || n.size() > 8 || n.find_first_not_of("0123456789") != std::string::npos || std::stol(n) < 2)
            throw bad("the number of points N must be an integer >= 2");
        const long count = std::stol(n);
        if (count > static_cast<long>(max_sweep_points))  // bounded before any value is made
            throw bad("N = " + n + " is more than the " + std::to_string(max_sweep_points) + " points a sweep takes");
        if (lo == hi) throw bad("the value " + exact_text(lo) + " twice");
        for (long i = 0; i < count; ++i) axis.values.push_back(lo + (hi - lo) * numeric(i, count - 1));
        return axis;  // distinct: lo != hi
    }
    if (range.size() != 1) throw bad("a range has three parts");
    for (const std::string& t : split_text(values, ',')) axis.values.push_back(number(t));
    std::vector<numeric> sorted = axis.values;  // a value twice, found in N log N
    std::sort(sorted.begin(), sorted.end(), [](const numeric& x, const numeric& y) { return x < y; });
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice != sorted.end()) throw bad("the value " + exact_text(*twice) + " twice");
    return axis;
}

const std::vector<SweepQuantity>& sweep_quantities() {
    static const std::vector<SweepQuantity> q = {
        {"force", {"force"}, false, "P, the normal force at the step"},
        {"contact", {"contact"}, false, "a, the contact length"},
        {"tforce", {"tforce"}, true, "Q, the tangential force"},
        {"stick", {"stick"}, true, "a*, the stick length"},
        {"peak_pressure", {"peak_pressure", "peak_pressure_x"}, false, "the largest pressure, and where (x)"},
        {"max_von_mises",
         {"max_von_mises", "max_von_mises_x", "max_von_mises_z"},
         false,
         "the largest von Mises stress in the body, and where (x, z)"},
        {"energy",
         {"energy", "cycle_from"},
         true,
         "the energy dissipated over the last cycle closed at or before the step, and the step it began at",
         true},
        {"cycle_von_mises",
         {"von_mises_at_qmax", "x_at_qmax", "z_at_qmax", "von_mises_at_qmin", "x_at_qmin", "z_at_qmin"},
         true,
         "the largest von Mises stress in the body at each extreme of that cycle (its steps of the largest and "
         "the smallest Q), and where (x, z)",
         true},
    };
    return q;
}

// --- the sweep -------------------------------------------------------------------------------

struct Sweep::Impl {
    Profile profile;  // the scene's, its compliance a parameter set by each point's material
    std::vector<Target> targets;
    std::vector<FieldKind> fields;
    std::vector<std::string> structural;                             // names of the parameters the derivation fixes
    std::map<std::string, std::unique_ptr<Derivation>> derivations;  // by the structural values
    std::map<const Derivation*, std::unique_ptr<CompiledBackend>> first;  // each's kernels, for the rest
    SweepTolerances tol;

    // one point, set up on the calling thread
    struct Case {
        Derivation* d = nullptr;
        std::unique_ptr<CompiledBackend> backend;
        ValueMap values;
        double friction = 0, nu = 0, compliance = 0;
        bool plane_strain = true;
        std::vector<LoadStep> steps;
        std::string problem;  // set: not admissible before any evaluation
        State state;
    };
    Case set_up(const Sweep& sweep, std::size_t point);
    // set_up's stages: the point's values over the scene's (the material and friction returned),
    // what a user could not have written in the scene file, and the derivation and kernels
    std::pair<MaterialPair, numeric> apply_values(const Sweep& sweep, std::size_t point, Case& c) const;
    static std::optional<std::string> input_problem(const MaterialPair& material, const numeric& friction,
                                                    const std::vector<LoadStep>& steps);
    void attach_kernels(Case& c);
    void evaluate(const Sweep& sweep, Case& c, SweepRow& row) const;       // on any thread
    void evaluate_case(const Sweep& sweep, Case& c, SweepRow& row) const;  // the same, a failure its reason
    void finish(Case& c, SweepRow& row, std::size_t width) const;          // on the calling thread
    // the parameter constraints at the values (and at contact length `len`): what fails, or nullopt
    std::optional<std::string> constraint_problem(const Case& c, std::optional<double> len) const;
    std::optional<std::string> constraints_at_lengths(const Case& c) const;  // at a and a*
};

Sweep::Sweep(const Scene& scene, SweepRequest request)
    : scene_(scene), request_(std::move(request)), impl_(std::make_unique<Impl>()) {
    if (request_.axes.empty()) throw UsageError("sweep: give at least one --vary NAME=VALUES");
    const int steps = static_cast<int>(scene_.steps.size());
    step_ = request_.step == 0 ? steps : request_.step;
    if (step_ < 1 || step_ > steps)
        throw UsageError("--step " + std::to_string(request_.step) + ": " + scene_.file + " has " +
                         std::to_string(steps) + " steps");
    const bool general = scene_.general_history();
    const bool tangential = general || scene_.steps[size_t(step_) - 1].kind == LoadStep::Kind::tangential;
    if (scene_.backend == "exact" || scene_.backend == "quadrature" || scene_.digits > 17)
        throw UsageError("sweep: " + scene_.file + " asks for the " +
                         (scene_.backend.empty() ? "exact backend (digits > 17)" : scene_.backend + " backend") +
                         "; a sweep runs on the compiled kernels in double precision");
    impl_->profile = scene_.profile;
    impl_->profile.set_compliance(scene_.material.compliance());
    std::set<std::string> names;
    for (const SweepAxis& ax : request_.axes) {
        if (ax.values.empty()) throw UsageError("--vary " + ax.name + ": no values");
        impl_->targets.push_back(resolve(scene_, impl_->profile, ax.name, step_));
        const Target& t = impl_->targets.back();
        using K = Target::Kind;
        const std::string key = t.kind == K::parameter          ? "p:" + t.parameter
                                : t.kind == K::tangential_scale ? std::string("h:scale")
                                : t.kind == K::step_tangential  ? "t:" + std::to_string(t.step)
                                : t.kind >= K::step_length      ? "s:" + std::to_string(t.step)
                                                                : "m:" + std::to_string(static_cast<int>(t.kind));
        if (!names.insert(key).second) throw UsageError("--vary " + ax.name + ": varied twice");
        if (size_ > max_sweep_points / ax.values.size())
            throw UsageError("sweep: more than " + std::to_string(max_sweep_points) + " points");
        size_ *= ax.values.size();
    }
    report_ = chosen_quantities(request_.report, tangential, general, step_);
    auto reports = [&](const char* q) { return std::find(report_.begin(), report_.end(), q) != report_.end(); };
    // the closed forms: the admissibility checks' (separation reads the potentials), the
    // tangential force's, and the stresses' where they are reported
    std::set<FieldKind> k(admissibility_closed_forms().begin(), admissibility_closed_forms().end());
    for (const char* f : {"traction", "uz", "stress"})
        if (std::string(f) != "stress" || reports("max_von_mises") || reports("cycle_von_mises"))
            for (const FieldKind c : find_field(f)->closed_forms) k.insert(c);
    impl_->fields.assign(k.begin(), k.end());
    if (const auto w = coupling_warning(scene_.material)) warnings_.push_back(*w);
}

Sweep::~Sweep() = default;

std::vector<std::size_t> Sweep::index(std::size_t point) const {
    std::vector<std::size_t> ix(request_.axes.size());
    for (std::size_t k = ix.size(); k-- > 0;) {
        const std::size_t n = request_.axes[k].values.size();
        ix[k] = point % n;
        point /= n;
    }
    return ix;
}

std::string Sweep::value_text(std::size_t axis, std::size_t i) const {
    const numeric& v = request_.axes[axis].values[i];
    numeric d = v.denom();
    for (const int f : {2, 5})
        while (GiNaC::irem(d, f).is_zero()) d /= f;
    return d == 1 ? exact_text(v) : shortest_text(v.to_double());
}

std::vector<std::string> Sweep::value_columns() const {
    std::vector<std::string> c;
    for (const std::string& r : report_)
        for (const SweepQuantity& q : sweep_quantities())
            if (q.name == r) c.insert(c.end(), q.columns.begin(), q.columns.end());
    return c;
}

std::vector<std::string> Sweep::derivations() const {
    std::vector<std::string> d;
    for (const auto& [key, derivation] : impl_->derivations) d.push_back(key);
    return d;
}

std::pair<MaterialPair, numeric> Sweep::Impl::apply_values(const Sweep& sweep, std::size_t point, Case& c) const {
    const Scene& s = sweep.scene_;
    c.values = s.parameters;
    MaterialPair material = s.material;
    numeric friction = s.friction;
    c.steps.assign(s.steps.begin(), s.steps.begin() + sweep.step_);
    const std::vector<std::size_t> ix = sweep.index(point);
    std::optional<numeric> scale;
    using K = Target::Kind;
    for (std::size_t k = 0; k < targets.size(); ++k) {
        const numeric& v = sweep.request_.axes[k].values[ix[k]];
        const Target& t = targets[k];
        switch (t.kind) {
            case K::parameter:
                c.values[t.parameter] = v;
                break;
            case K::friction:
                friction = v;
                break;
            case K::body_E:
                material.body.E = v;
                break;
            case K::body_nu:
                material.body.nu = v;
                break;
            case K::punch_E:
                material.punch->E = v;
                break;
            case K::punch_nu:
                material.punch->nu = v;
                break;
            case K::step_length:
                c.steps[t.step].length = v, c.steps[t.step].force.reset();
                break;
            case K::step_force:
                c.steps[t.step].force = v, c.steps[t.step].length.reset();
                break;
            case K::step_tangential:
                c.steps[t.step].tangential = v;
                break;
            case K::tangential_scale:
                scale = v;
                break;
        }
    }
    if (scale)  // after the steps' own values, which it scales too
        for (LoadStep& st : c.steps)
            if (st.tangential) st.tangential = *st.tangential * *scale;
    return {material, friction};
}

std::optional<std::string> Sweep::Impl::input_problem(const MaterialPair& material, const numeric& friction,
                                                      const std::vector<LoadStep>& steps) {
    try {
        material.validate();
    } catch (const UsageError& e) {
        return std::string(e.what());
    }
    if (friction.is_negative()) return "'friction' must be >= 0";
    for (const LoadStep& st : steps) {
        if (st.kind == LoadStep::Kind::tangential && !friction.is_positive())
            return "a [[tangential]] step needs friction > 0";
        if (st.tangential && !st.tangential->is_zero() && !friction.is_positive())
            return "a tangential force needs friction > 0";
        if (st.force && !st.force->is_positive()) return "a step's force must be > 0";
        if (st.length && st.length->is_negative()) return "a step's length must be >= 0";
    }
    return std::nullopt;
}

void Sweep::Impl::attach_kernels(Case& c) {
    // the derivation of the point's structural parameters (the first one says which they are)
    auto key_of = [&] {
        std::string key;
        for (const std::string& name : structural) {
            const auto it = c.values.find(name);
            const numeric v = it != c.values.end() ? it->second : profile.find_param(name)->value;
            key += (key.empty() ? "" : ", ") + name + " = " + exact_text(v);
        }
        return key;
    };
    try {
        if (derivations.empty()) {
            auto d = std::make_unique<Derivation>(profile, c.values);
            for (const auto& [name, value] : d->fixed_parameters()) structural.push_back(name);
            derivations[key_of()] = std::move(d);
        }
        std::unique_ptr<Derivation>& d = derivations[key_of()];
        if (!d) d = std::make_unique<Derivation>(profile, c.values);
        c.d = d.get();
        // the parameters' own conditions (those free of a now, the rest after the history)
        if (const auto p = constraint_problem(c, std::nullopt)) throw AdmissibilityError(*p);
        std::unique_ptr<CompiledBackend>& kernels = first[c.d];
        if (!kernels) kernels = std::make_unique<CompiledBackend>(*c.d, c.values, fields);
        c.backend = std::make_unique<CompiledBackend>(*c.d, c.values, fields, kernels.get());
    } catch (const AdmissibilityError& e) {
        c.problem = e.what();
    } catch (const ProfileError& e) {  // a structural value the closed forms do not take
        c.problem = e.message();
    }
}

Sweep::Impl::Case Sweep::Impl::set_up(const Sweep& sweep, std::size_t point) {
    Case c;
    const auto [material, friction] = apply_values(sweep, point, c);
    if (const auto p = input_problem(material, friction, c.steps)) {
        c.problem = *p;
        return c;
    }
    c.values["A"] = material.compliance();
    c.compliance = material.compliance().to_double();
    c.friction = friction.to_double();
    c.nu = material.body.nu.to_double();
    c.plane_strain = material.plane == Plane::strain;
    attach_kernels(c);
    return c;
}

// The steps as load_history.hpp's inputs: a [[step]] history as it is, the older form's
// [[normal]] steps as normal loads and its [[tangential]] ones as such (monotonic loading where it
// is, HistoryInput says how)
std::vector<HistoryInput> history_inputs(const std::vector<LoadStep>& steps) {
    std::vector<HistoryInput> in;
    for (const LoadStep& st : steps) {
        HistoryInput h;
        auto value = [](const std::optional<numeric>& v) {
            return v ? std::optional<double>(v->to_double()) : std::nullopt;
        };
        if (st.kind == LoadStep::Kind::tangential) {
            h.tangential_step = true, h.stick = value(st.length), h.tangential = value(st.force);
        } else {
            h.contact = value(st.length), h.force = value(st.force), h.tangential = value(st.tangential);
        }
        in.push_back(h);
    }
    return in;
}

// The state at the reported step: load_history.hpp's solver, the one the scenes run in exact
// numbers. After an older [[normal]] step there is no tangential load (its steps come first).
State history_state(const CompiledBackend& b, const Sweep::Impl::Case& c, bool energy) {
    const std::vector<HistoryOutcome> out = solve_history(b, c.friction, c.compliance, history_inputs(c.steps), energy);
    const HistoryOutcome& o = out.back();
    if (c.steps.back().kind == LoadStep::Kind::normal) return State{o.a, o.P, false, 0, 0, c.friction, {}, {}, 0, {}};
    auto state = [&](const HistoryOutcome& h) {
        return State{h.a, h.P, true, h.stick, h.Q, c.friction, h.memory, std::nullopt, 0, {}};
    };
    State s = state(o);
    for (std::size_t j = out.size(); j-- > 0;)
        if (out[j].cycle) {
            s.energy = out[j].energy, s.cycle_from = double(*out[j].cycle + 1);
            std::size_t high = *out[j].cycle, low = high;  // the cycle's steps: from its start to j
            for (std::size_t k = high; k <= j; ++k) {
                if (out[k].Q > out[high].Q) high = k;
                if (out[k].Q < out[low].Q) low = k;
            }
            s.extremes = {state(out[high]), state(out[low])};
            break;
        }
    return s;
}

void Sweep::Impl::evaluate(const Sweep& sweep, Case& c, SweepRow& row) const {
    const CompiledBackend& b = *c.backend;
    auto reports = [&](const char* q) {
        return std::find(sweep.report_.begin(), sweep.report_.end(), q) != sweep.report_.end();
    };
    const State s = history_state(b, c, reports("energy") || reports("cycle_von_mises"));
    auto no_cycle = [&] {
        return AdmissibilityError("no cycle closes by step " + std::to_string(c.steps.size()) +
                                  " (a step that returns to an earlier step's state): no energy per cycle");
    };
    c.state = s;
    for (const std::string& r : sweep.report_) {
        auto put = [&](std::initializer_list<double> v) { row.values.insert(row.values.end(), v); };
        if (r == "force") put({s.P});
        else if (r == "contact") put({s.a});
        else if (r == "tforce") put({s.Q});
        else if (r == "stick") put({s.astar});
        else if (r == "peak_pressure") {
            const Peak p = peak_pressure(b, s.a, tol.position);
            put({p.value, p.x});
        } else if (r == "max_von_mises") {
            const Peak p = max_von_mises(b, s, c.nu, c.plane_strain, tol);
            put({p.value, p.x, p.z});
        } else if (r == "energy") {
            if (!s.energy) throw no_cycle();
            put({*s.energy, s.cycle_from});
        } else if (r == "cycle_von_mises") {
            if (!s.energy) throw no_cycle();
            for (const State& e : s.extremes) {
                const Peak p = max_von_mises(b, e, c.nu, c.plane_strain, tol);
                put({p.value, p.x, p.z});
            }
        }
    }
}

std::optional<std::string> Sweep::Impl::constraint_problem(const Case& c, std::optional<double> len) const {
    GiNaC::exmap m;
    for (const ParamDecl& p : profile.params) m[p.symbol] = c.values.count(p.name) ? c.values.at(p.name) : p.value;
    if (len) {
        m[profile.a] = numeric(*len);
        if (profile.unknown) m[profile.unknown->symbol] = numeric(c.backend->unknown(*len));
    }
    for (const Constraint& k : c.d->constraints()) {  // those that still have symbols: checked later
        const GiNaC::ex v = k.value.subs(m).evalf();
        if (!GiNaC::is_a<numeric>(v)) continue;
        const numeric n = GiNaC::ex_to<numeric>(v);
        if (!n.is_real() || (k.strict ? !n.is_positive() : n.is_negative()))
            return "non-physical parameter" + (len ? " at a = " + short_number(*len) : std::string()) + ": " +
                   k.message + " (it is " + short_number(n) + ")";
    }
    return std::nullopt;
}

std::optional<std::string> Sweep::Impl::constraints_at_lengths(const Case& c) const {
    auto p = constraint_problem(c, c.state.a);
    if (!p && c.state.tangential && c.backend->has_contact(c.state.astar)) p = constraint_problem(c, c.state.astar);
    return p;
}

void Sweep::Impl::evaluate_case(const Sweep& sweep, Case& c, SweepRow& row) const {
    if (!c.problem.empty()) return;
    try {
        evaluate(sweep, c, row);
    } catch (const AdmissibilityError& e) {  // what a point's values can cause: its row says why
        c.problem = e.what();
    } catch (const UsageError& e) {
        c.problem = e.what();
    } catch (const std::domain_error& e) {
        c.problem = e.what();
    }
}

void Sweep::Impl::finish(Case& c, SweepRow& row, std::size_t width) const {
    if (c.problem.empty())
        if (const auto p = constraints_at_lengths(c)) c.problem = *p;
    if (c.problem.empty() && std::any_of(row.values.begin(), row.values.end(), [](double v) { return std::isnan(v); }))
        c.problem = "a reported value is not a number (the kernels left their domain)";
    row.admissible = c.problem.empty() ? "yes" : c.problem;
    if (!c.problem.empty()) row.values.assign(width, nan);
}

std::vector<SweepRow> Sweep::run(std::size_t begin, std::size_t end, Progress* progress) {
    end = std::min(end, size_);
    std::vector<SweepRow> rows;
    if (begin >= end) return rows;
    rows.resize(end - begin);
    GslErrorsOff quiet;
    const std::size_t chunk = 256;
    const std::size_t width = value_columns().size();
    for (std::size_t first = begin; first < end; first += chunk) {
        const std::size_t count = std::min(chunk, end - first);
        std::vector<Impl::Case> cases;
        for (std::size_t i = 0; i < count; ++i) cases.push_back(impl_->set_up(*this, first + i));
        parallel_ranges(
            static_cast<Eigen::Index>(count),
            [&](Eigen::Index from, Eigen::Index to) {
                for (Eigen::Index i = from; i < to; ++i) {
                    impl_->evaluate_case(*this, cases[size_t(i)], rows[first - begin + size_t(i)]);
                    check_interrupt();
                }
            },
            request_.threads);
        for (std::size_t i = 0; i < count; ++i) impl_->finish(cases[i], rows[first - begin + i], width);
        if (progress) progress->tick(static_cast<long>(count));
    }
    return rows;
}

std::string Sweep::csv(const std::vector<SweepRow>& rows) const {
    std::string out;
    for (const SweepAxis& a : request_.axes) out += a.name + ",";
    for (const std::string& c : value_columns()) out += c + ",";
    out += "admissible\n";
    std::vector<std::vector<std::string>> text;  // each axis value printed once
    for (std::size_t k = 0; k < request_.axes.size(); ++k) {
        text.emplace_back();
        for (std::size_t i = 0; i < request_.axes[k].values.size(); ++i) text.back().push_back(value_text(k, i));
    }
    for (std::size_t p = 0; p < rows.size(); ++p) {
        const std::vector<std::size_t> ix = index(p);
        for (std::size_t k = 0; k < ix.size(); ++k) out += text[k][ix[k]] + ",";
        for (const double v : rows[p].values) out += (std::isnan(v) ? "" : shortest_text(v)) + ",";
        const std::string& why = rows[p].admissible;
        if (why.find_first_of(",\"\n") == std::string::npos) {
            out += why;
        } else {  // quoted, quotes doubled (RFC 4180)
            out += '"';
            for (const char ch : why) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
            out += '"';
        }
        out += '\n';
    }
    return out;
}

}  // namespace punchline
