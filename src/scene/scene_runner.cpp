// Runs a scene: the load history (solving P(a) = P and Q(a*) = Q where forces are given), then the
// outputs, written atomically with a manifest of what was computed.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "punchline/admissibility.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/fields.hpp"
#include "punchline/grid.hpp"
#include "punchline/load_history.hpp"
#include "punchline/mechanics.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/plot.hpp"
#include "punchline/vtk.hpp"
#include "punchline/scene.hpp"
#include "punchline/special.hpp"

#include "../codegen/runtime/history.hpp"

namespace punchline {

using namespace GiNaC;
namespace fs = std::filesystem;
namespace rt = punchline_runtime;

namespace {

std::string decimal(const numeric& v, int digits) { return format_number(v, digits); }

// The length at which an increasing function reaches `target` on (lo, hi): bracket, then bisect
// to the working precision.
numeric solve_length(const std::function<numeric(const numeric&)>& value, const numeric& target, numeric lo, numeric hi,
                     bool grow, const std::string& what) {
    if (grow) {
        int k = 0;
        while (value(hi) < target) {
            lo = hi;
            hi *= 2;
            if (++k > 200) throw AdmissibilityError(what + ": no contact length reaches the given force");
        }
    } else if (value(hi) < target || value(lo) > target) {
        throw AdmissibilityError(what + ": the given force is out of range for this contact");
    }
    const numeric tol = hi * numeric(10).power(numeric(-static_cast<long>(Digits) + 5));
    for (int i = 0; i < 400 && hi - lo > tol; ++i) {
        const numeric mid = (lo + hi) / 2;
        (value(mid) < target ? lo : hi) = mid;
    }
    return (lo + hi) / 2;
}

std::string step_name(int n) { return "step" + std::to_string(n); }

// A double route that overflows gives inf or NaN where the field is finite (a pressure at
// contact = 1e154 was -inf, exit status 0): the outputs of the compiled back end take each such
// point again on the exact one (which also says where the field is infinite indeed, at a square
// edge), as Evaluation does for eval and Python. Counts the values retaken and refuses beyond
// max_retaken, which would take minutes.
struct Retakes {
    static constexpr size_t max_retaken = 1000;
    std::string output;  // its file, for messages
    size_t taken = 0, finite = 0;
    // v[i] for each i where it is not finite: exact(i), a value or +-inf
    void take(std::vector<double>& v, const std::function<double(size_t)>& exact) {
        for (size_t i = 0; i < v.size(); ++i)
            if (!std::isfinite(v[i])) {
                if (++taken > max_retaken)
                    throw UsageError(output + ": the compiled backend's doubles overflow at more than " +
                                     std::to_string(max_retaken) +
                                     " values (an intermediate beyond 1e308): backend = \"exact\" evaluates them");
                v[i] = exact(i);
                finite += std::isfinite(v[i]);
            }
    }
    std::optional<std::string> warning() const {
        if (finite == 0) return std::nullopt;
        return output + ": the compiled backend's doubles overflowed at " + std::to_string(finite) +
               (finite == 1 ? " value" : " values") + " (an intermediate beyond 1e308); evaluated on the exact backend";
    }
};

// An exact value as a double, +-inf where the field is infinite, refused where no double holds it.
double exact_double(const std::function<numeric()>& f, const std::string& output) {
    const auto [v, text] = value_and_text(f, 17);
    if (!std::isfinite(v) && text != "inf" && text != "-inf")
        throw UsageError(output + ": a value, " + text +
                         ", beyond the range of doubles: backend = \"exact\" prints it");
    return v;
}

// One stress state of a compiled back end: contact length, the state of friction, material.
struct StressCase {
    double a;
    FrictionMemory<double> memory;
    double nu;
    bool plane_strain;
};

// A grid of stresses from the compiled back end as CSV, x fastest: rows of points evaluated and
// printed on every core, a block of them at a time appended to the file (memory stays bounded
// whatever the grid's size), with one progress bar for the whole grid.
// `exact(ix, iz)`: the four stresses at a point on the exact back end, for the points whose compiled
// values are not finite (taken on this thread after each block).
void write_stress_grid(const OutputFolder& out, const std::string& name, const CompiledBackend& k, const Points& points,
                       int digits, const StressCase& c, Retakes& retakes,
                       const std::function<std::array<double, 4>(size_t, size_t)>& exact) {
    // plain doubles and text for the threads: GiNaC/CLN numbers are reference counted without
    // atomics, so even reading them from several threads corrupts them
    std::vector<double> gx, gz;
    std::vector<std::string> sx, sz;  // each coordinate printed once, not once per grid point
    for (const numeric& x : points.x) gx.push_back(x.to_double()), sx.push_back(format_number(x, digits) + ",");
    for (const numeric& z : points.z) gz.push_back(z.to_double()), sz.push_back(format_number(z, digits));
    out.append(name, "x,z,sigma_x,sigma_z,tau_xz,von_mises\n");
    const size_t nx = gx.size(), total = nx * gz.size(), piece = 4096, block = 64 * piece;
    Progress progress(name, static_cast<long>(total));
    std::vector<std::string> text((block + piece - 1) / piece);  // reused: no fresh pages per block
    std::vector<char> overflowed(text.size());                   // a piece with a value that is not finite
    std::string all;
    // one piece's stresses and text; `retake`: its points that are not finite taken exactly (this thread only)
    auto piece_text = [&](size_t first, size_t m, std::string& t, bool retake) {
        std::vector<double> px(m), pz(m), st(4 * m);
        char buf[64];
        for (size_t j = 0; j < m; ++j) px[j] = gx[(first + j) % nx], pz[j] = gz[(first + j) / nx];
        k.stress_line(c.a, c.memory, px.data(), pz.data(), m, c.nu, c.plane_strain, st.data());
        bool finite = true;
        for (size_t j = 0; j < m; ++j) {
            std::vector<double> four(st.begin() + std::ptrdiff_t(4 * j), st.begin() + std::ptrdiff_t(4 * j + 4));
            std::optional<std::array<double, 4>> taken;  // the exact point, once for its four values
            if (retake)
                retakes.take(four, [&, j](size_t v) {
                    if (!taken) taken = exact((first + j) % nx, (first + j) / nx);
                    return (*taken)[v];
                });
            for (const double v : four) finite = finite && std::isfinite(v);
            std::copy(four.begin(), four.end(), st.begin() + std::ptrdiff_t(4 * j));
        }
        t.clear();
        for (size_t j = 0; j < m; ++j) {
            t += sx[(first + j) % nx];
            t += sz[(first + j) / nx];
            for (int v = 0; v < 4; ++v) t += ',', t.append(buf, format_double_to(buf, st[4 * j + size_t(v)], digits));
            t += '\n';
        }
        return finite;
    };
    for (size_t start = 0; start < total; start += block) {
        const size_t count = std::min(block, total - start), pieces = (count + piece - 1) / piece;
        parallel_ranges(static_cast<Eigen::Index>(pieces), [&](Eigen::Index from, Eigen::Index to) {
            for (Eigen::Index p = from; p < to; ++p) {
                const size_t first = start + size_t(p) * piece;
                overflowed[size_t(p)] =
                    !piece_text(first, std::min(piece, start + count - first), text[size_t(p)], false);
            }
        });
        for (size_t p = 0; p < pieces; ++p)
            if (overflowed[p]) {
                const size_t first = start + p * piece;
                piece_text(first, std::min(piece, start + count - first), text[p], true);
            }
        all.clear();
        for (size_t p = 0; p < pieces; ++p) all += text[p];
        out.append(name, all);
        progress.tick(static_cast<long>(count));
    }
}

// What the scene evaluates: its outputs and its plots' data.
std::vector<OutputRequest> scene_outputs(const Scene& scene) {
    std::vector<OutputRequest> all = scene.outputs;
    for (const PlotRequest& p : scene.plots)
        if (!p.loop) all.push_back(p.data);
    return all;
}

// The fields the scene evaluates: its outputs' and plots', ux for history.csv (a [[step]]
// history's punch displacement), and tforce where a loop is traced on the kernels.
std::vector<std::string> evaluated_fields(const Scene& scene) {
    std::vector<std::string> all;
    for (const OutputRequest& o : scene_outputs(scene)) all.push_back(o.field);
    if (scene.general_history()) all.push_back("ux");
    for (const PlotRequest& p : scene.plots)
        if (p.loop) all.push_back("tforce");
    return all;
}

// The closed forms a scene needs: the admissibility checks' (every step is checked) and its
// outputs' fields', in the order of FieldKind.
std::vector<std::string> needed_closed_forms(const Scene& scene) {
    std::set<FieldKind> k(admissibility_closed_forms().begin(), admissibility_closed_forms().end());
    for (const std::string& field : evaluated_fields(scene))
        for (const FieldKind f : find_field(field)->closed_forms) k.insert(f);
    std::vector<std::string> names;
    for (const FieldKind f : k) names.push_back(field_name(f));
    return names;
}

using Evaluate = std::function<nlohmann::json(const OutputRequest&, int, const std::string&)>;

std::string step_label(const StepState& s) {
    return "step " + std::to_string(s.number) + ": " +
           (s.kind == LoadStep::Kind::general ? "P = " + short_number(s.P) + ", Q = " + short_number(*s.Q)
            : s.astar                         ? "a* = " + short_number(*s.astar)
                                              : "a = " + short_number(s.a));
}

// The figures of one [[plot]] (plot.hpp): its data evaluated as an output's, then one figure of
// curves over the steps, or one map per step (a stress component, the contact marked).
// `traced`: the loops' data were traced on the kernels (traced_loop), with the column delta_slip.
std::vector<std::pair<Figure, std::vector<std::string>>> plot_figures(
    const Scene& scene, const PlotRequest& p, RunReport& report, const OutputFolder& out, const Evaluate& evaluate,
    const std::function<std::pair<double, double>(const numeric&)>& contact, bool traced) {
    const std::string profile = fs::path(scene.profile.file).filename().string();
    Figure base;
    base.width = p.width, base.height = p.height;
    if (p.loop) {  // its data file NAME.csv (delta, Q) is history.csv's, written with it
        base.name = p.name;
        base.title = p.title.empty() ? "tangential force against the punch's displacement, " + profile : p.title;
        // traced on the kernels: against delta - Q C(a), the slip's part (in 2D the elastic part,
        // C(a) Q, is most of delta and hides the loop); from the steps' ends: against delta
        base.xlabel = !p.xlabel.empty() ? p.xlabel
                      : traced          ? "delta - C(a) Q (C(a): a flat punch's compliance, the slip's part)"
                                        : "delta (relative to xref)";
        base.ylabel = p.ylabel.empty() ? "Q" : p.ylabel;
        base.key = "off";
        base.curves.push_back({p.name + ".csv", "Q-delta", "linespoints pointtype 7 pointsize 0.6"});
        if (traced) base.x_column = 3;
        return {{base, {p.name + ".csv"}}};
    }
    base.xlabel = p.xlabel.empty() ? "x" : p.xlabel;
    std::vector<std::pair<Figure, std::vector<std::string>>> figures;  // each with its data files
    if (p.data.field != "stress") {
        base.name = p.name;
        base.title = p.title.empty() ? p.data.field + ", " + profile : p.title;
        base.ylabel = p.ylabel.empty() ? p.data.field : p.ylabel;
        figures.push_back({base, {}});
    }
    const std::vector<std::string> components = {"sigma_x", "sigma_z", "tau_xz", "von_mises"};
    const int column =
        3 + static_cast<int>(std::find(components.begin(), components.end(), p.component) - components.begin());
    for (const int n : p.data.steps) {
        const std::string data = p.name + "_" + step_name(n) + ".csv";
        evaluate(p.data, n, data);
        const StepState& s = report.steps[size_t(n) - 1];
        if (p.data.field != "stress") {
            figures.back().first.curves.push_back({data, step_label(s), ""});
            figures.back().second.push_back(data);
            continue;
        }
        const numeric xs = p.data.points.x.back() - p.data.points.x.front();
        const numeric zs = p.data.points.z.back() - p.data.points.z.front();
        const std::string name = p.data.steps.size() > 1 ? p.name + "_" + step_name(n) : p.name;
        Figure f = map_figure(out, report.files, name, read_text(out.path() / data), column, p.component, contact(s.a),
                              xs.is_zero() ? 1.0 : (zs / xs).to_double());
        f.width = base.width, f.height = base.height, f.xlabel = base.xlabel;
        f.title = p.title.empty() ? p.component + ", " + profile + ", " + step_label(s) : p.title;
        if (!p.ylabel.empty()) f.ylabel = p.ylabel;
        figures.push_back({f, {data, name + ".dat"}});
    }
    return figures;
}

// The stick zone's ends at the end of a general step: the flat punch of the slip zone's inner width,
// the whole contact when the step ended sticking; none after full slip (no contact of that width).
std::optional<std::pair<numeric, numeric>> stick_zone(ExactBackend& b, const StepState& s) {
    const numeric width = s.slip ? s.slip->width : s.a;
    if (!width.is_positive() || !b.has_contact(width)) return std::nullopt;
    const numeric x0 = b.frame_x0(width);
    return std::pair{x0, numeric(x0 + width)};
}

// The zones of a general step in the manifest's record.
nlohmann::json zones_record(ExactBackend& b, const StepState& s, int digits) {
    nlohmann::json zones = nlohmann::json::array();
    for (const StepZone& z : step_zones(b, s)) {
        nlohmann::json j = {{"kind", z.stick ? "stick" : "slip"},
                            {"x_left", decimal(z.left, digits)},
                            {"x_right", decimal(z.right, digits)}};
        if (z.direction != 0) j["direction"] = z.direction;
        zones.push_back(j);
    }
    return zones;
}

}  // namespace

// The stick and slip zones at the end of a general step: the stick zone, and the slip zones the
// rest of the contact, each with the direction of its slip (the sign of the traction there).
std::vector<StepZone> step_zones(ExactBackend& b, const StepState& s) {
    std::vector<StepZone> zones;
    for (const auto& z : rt::contact_zones(b.frame_x0(s.a), s.a, stick_zone(b, s), s.slip ? s.slip->sign : 0))
        zones.push_back({z.stick, z.left, z.right, z.direction});
    return zones;
}

namespace {

// Every [[plot]]: data, script and (where gnuplot runs) the PNG; their manifest records. Without
// gnuplot, or when it fails, one warning and no more attempts: the data and scripts stay.
nlohmann::json draw_plots(const Scene& scene, RunReport& report, const OutputFolder& out, const Evaluate& evaluate,
                          const std::function<std::pair<double, double>(const numeric&)>& contact, bool traced) {
    nlohmann::json records = nlohmann::json::array();
    std::optional<std::string> failed;
    for (const PlotRequest& p : scene.plots)
        for (const auto& [f, files] : plot_figures(scene, p, report, out, evaluate, contact, traced)) {
            const bool drawn = write_figure(out, f, failed, report.files);
            if (drawn) report.figures.push_back(f.name + ".png");
            nlohmann::json data = nlohmann::json::array();
            for (const std::string& file : files) data.push_back(file);
            nlohmann::json record = {{"name", f.name},
                                     {"field", p.data.field},
                                     {"steps", p.data.steps},
                                     {"script", f.name + ".gp"},
                                     {"png", drawn ? nlohmann::json(f.name + ".png") : nlohmann::json()},
                                     {"data", data}};
            if (p.loop) record["kind"] = "loop", record.erase("field"), record.erase("steps");
            records.push_back(record);
        }
    if (failed)
        report.warnings.push_back("figures not drawn: " + *failed +
                                  "; their data and gnuplot scripts are in the output folder");
    return records;
}

// history.csv of a [[step]] scene: each step's loads, contact, stick zone, slip direction and the
// punch's tangential displacement relative to the datum xref (the Q-delta loop): ux at a point of
// the region that never slipped, inside the memory's narrowest width, which moves with the punch.
// After full slip (stick length 0) no point is left that did not slip: the column is empty.
// `ux(a, memory, x, xref)`: the value on the scene's backend, as printed. The manifest's record.
// `traced`: where the kernels drew each step's path, the loop plots' data (traced_loop); else they
// take the steps' ends.
nlohmann::json write_history(const Scene& scene, RunReport& report, const OutputFolder& out, ExactBackend& b,
                             int digits,
                             const std::function<std::string(const numeric&, const FrictionMemory<numeric>&,
                                                             const numeric&, const numeric&)>& ux,
                             const std::function<std::string(double)>& traced) {
    numeric widest = 0;
    for (const StepState& s : report.steps) widest = std::max(widest, s.a);
    const numeric xref = scene.history_xref ? *scene.history_xref : b.frame_x0(widest) + 11 * widest;
    const std::string columns = "step,a,P,Q,x_left,x_right,stick_left,stick_right,slip,delta,cycle_from,energy";
    std::string csv = columns + "\n", loop = "delta,Q\n";  // loop: the [[plot]]s of kind "loop"
    for (const StepState& s : report.steps) {
        const numeric x0 = b.frame_x0(s.a);
        const auto stick = stick_zone(b, s);
        std::optional<numeric> inside;  // a point that never slipped
        if (s.memory.empty()) inside = x0 + s.a / 2;
        else if (const numeric& w = s.memory.width.front(); w.is_positive() && b.has_contact(w))
            inside = b.frame_x0(w) + w / 2;
        const std::string delta = inside ? ux(s.a, s.memory, *inside, xref) : "";
        if (!delta.empty()) loop += delta + "," + decimal(s.Q.value_or(0), digits) + "\n";
        csv += std::to_string(s.number) + "," + decimal(s.a, digits) + "," + decimal(s.P, digits) + "," +
               decimal(s.Q.value_or(0), digits) + "," + decimal(x0, digits) + "," + decimal(x0 + s.a, digits) + "," +
               (stick ? decimal(stick->first, digits) + "," + decimal(stick->second, digits) : std::string(",")) + "," +
               std::to_string(s.slip ? s.slip->sign : 0) + "," + delta + "," +
               (s.cycle_from ? std::to_string(*s.cycle_from) + "," + decimal(*s.energy, digits) : std::string(",")) +
               "\n";
    }
    out.write("history.csv", csv);
    report.files.push_back("history.csv");
    if (traced) loop = traced(xref.to_double());
    for (const PlotRequest& p : scene.plots)
        if (p.loop) out.write(p.name + ".csv", loop), report.files.push_back(p.name + ".csv");
    return {{"file", "history.csv"}, {"xref", decimal(xref, digits)}, {"columns", columns}};
}

// The Q-delta loop drawn along each step's path: `samples` states a step by the history's rules on the
// kernels in double precision (load_history.hpp's trace_history, through the contacts the scene's
// history reached), delta where the surface never slipped, as history.csv's.
std::string traced_loop(const CompiledBackend& k, const Scene& scene, const std::vector<StepState>& steps, double beta,
                        double xref, int samples) {
    const double compliance = scene.material.compliance().to_double();
    std::vector<HistoryInput> in;
    for (const StepState& s : steps) {
        HistoryInput h;
        h.contact = s.a.to_double(), h.tangential = s.Q.value_or(0).to_double();
        in.push_back(h);
    }
    std::string csv = "delta,Q,delta_slip\n";
    for (const HistoryOutcome& o : trace_history(k, scene.friction.to_double(), in, samples)) {
        const double w = o.memory.empty() ? o.a : o.memory.width.front();
        if (!(w > 0) || !k.has_contact(w)) continue;  // after full slip: no point that never slipped
        const double x = k.frame_x0(w) + w / 2;
        double delta = 0;
        k.ux_line(o.a, o.memory, beta, &x, 1, xref, &delta);
        // C(a): the compliance of a rigid flat punch of the contact's width, (A/pi) arccosh(d/(a/2))
        // at a datum d from its centre (theory.md §12): the loop's tangent where slip starts
        const double d = std::abs(xref - (k.frame_x0(o.a) + o.a / 2));
        const double C = compliance / M_PI * std::acosh(std::max(1.0, d / (o.a / 2)));
        csv += shortest_text(delta) + "," + shortest_text(o.Q) + "," + shortest_text(delta - C * o.Q) + "\n";
    }
    return csv;
}

}  // namespace

// The contact solution is the uncoupled one (beta = 0); its corrections are of the order of beta
// (Spence's, Nowell and Hills' coupled solutions), so under 1% where |beta| <= 0.01 (the paper's
// rigid punch on nu = 0.4999: beta = 2e-4). The displacements include the coupling.
std::optional<std::string> coupling_warning(const MaterialPair& material) {
    const numeric beta = material.dundurs_beta();
    if (abs(beta) <= numeric(1, 100)) return std::nullopt;
    return "Dundurs' beta = " + format_number(beta, 3) +
           ": the normal and tangential problems are coupled for this material pair (by terms of the order "
           "of beta, more than 1% here); the pressure and the generalized Coulomb law (q = f (p(a) - p(a*))) "
           "are those of the uncoupled problem, an approximation";
}

namespace {

// The normal problem as the history solver reads it (runtime/history.hpp), on the exact back end:
// force differences as the tangential force of one piece, the width below `upper` at a given
// difference by the bisection a monotonic tangential step always took, and the work's integral by
// parts (below) with tanh-sinh, split where p'(s) has kinks.
struct ExactNormal {
    ExactBackend& b;
    ExactMechanics& m;
    std::string where;
    numeric between(const numeric& upper, const numeric& lower, const numeric& c) const {
        return m.tforce(FrictionMemory<numeric>{{lower, upper}, {c}});
    }
    numeric width_below(const numeric& upper, const numeric& c, const numeric& target) const {
        auto slip = [&](const numeric& v) { return m.tforce(FrictionMemory<numeric>{{upper - v, upper}, {c}}); };
        if (c.is_negative())
            return upper - solve_length([&](const numeric& v) { return -slip(v); }, -target, 0, upper, false, where);
        return upper - solve_length(slip, target, 0, upper, false, where);
    }
    // int_from^to (q0 + k u) ln v du, u = P(v) - P(from): with G(v) = F(u(v)) - F(u(lo)),
    // F(u) = q0 u + k u^2 / 2 and lo the lower end, it is +-(G(hi) ln hi - int_lo^hi G(v) / v dv),
    // whose integrand is bounded at lo even where lo = 0 (a front that slipped the whole contact)
    numeric log_work(const numeric& from, const numeric& to, const numeric& q0, const numeric& k) const {
        const numeric lo = std::min(from, to), hi = std::max(from, to);
        auto u = [&](const numeric& v) {
            return v == from ? numeric(0) : v > from ? between(v, from, 1) : -between(from, v, 1);
        };
        auto F = [&](const numeric& x) { return q0 * x + k * x * x / 2; };
        const numeric base = F(u(lo));
        auto G = [&](const numeric& v) { return F(u(v)) - base; };
        std::vector<numeric> cuts = {lo};
        for (const numeric& c : b.dforce_breakpoints(hi))
            if (lo < c) cuts.push_back(c);
        cuts.push_back(hi);
        numeric inner = 0;
        for (size_t i = 1; i < cuts.size(); ++i)
            inner += tanh_sinh([&](const numeric& v) { return G(v) / v; }, cuts[i - 1], cuts[i]);
        const numeric value = G(hi) * log(hi) - inner;
        return from < to ? value : numeric(-value);
    }
};

std::string slides(const numeric& Q, const numeric& fP, const numeric& f) {
    return slides_message(short_number(Q), short_number(fP), short_number(f));
}

}  // namespace

// The load history (scene.hpp): each step's contact length and forces, solving P(a) = P where a
// force is given, and the state of friction by runtime/history.hpp's rules; every step is checked
// for admissibility.
std::vector<StepState> solve_history(const Scene& scene, ExactBackend& b, ExactMechanics& m) {
    std::vector<StepState> steps;
    const numeric f = scene.friction;
    ExactNormal normal{b, m, ""};
    // the comparisons three orders above the widths' bisection (solve_length): a turning point
    // reached through many steps' rounding is still recognised, and erased
    rt::History<numeric, ExactNormal> history(normal, f, numeric(10).power(numeric(-static_cast<long>(Digits) + 8)),
                                              scene.general_history());
    numeric a = 0, P = 0, Q = 0;
    int number = 0;
    std::vector<rt::HistoryState<numeric>> states;  // after each step, for the closed cycles
    for (const LoadStep& st : scene.steps) {
        StepState s{};
        s.number = ++number, s.kind = st.kind;
        const std::string where = scene.file + ":" + std::to_string(st.where.line) + ": step " + std::to_string(number);
        normal.where = where;
        if (st.kind == LoadStep::Kind::normal || (st.kind == LoadStep::Kind::general && (st.length || st.force))) {
            // no contact of length v (below where a 'solve' profile's contacts begin): no force
            const numeric a1 =
                st.length ? *st.length
                          : solve_length([&](const numeric& v) { return b.has_contact(v) ? b.force(v) : numeric(0); },
                                         *st.force, 0, 1, true, where);
            if (!a1.is_positive()) throw AdmissibilityError(where + ": the contact length must be > 0");
            if (st.kind == LoadStep::Kind::normal || a1 != a) check_contact(b, a1, 16);
            a = a1;
            P = b.force(a);
        }
        try {
            if (st.kind == LoadStep::Kind::tangential) {
                // Q grows with the slip length a - a*, up to f P(a) (full slip); a* < the first contact
                // length carries no P(a*). A rising Q is solved from the top, as from no tangential load
                // (the same stick length as the monotonic solution); a falling one by the history's rules.
                if (st.force && !(*st.force < f * P))
                    throw AdmissibilityError(where + ": " + slides(*st.force, f * P, f));
                rt::older_tangential_step(history, st.length, st.force,
                                          [&](const numeric& Q1) { return normal.width_below(a, f, Q1); });
            } else {
                const numeric Q1 = st.tangential ? *st.tangential : Q;
                if (!(abs(Q1) < f * P) && !(Q1.is_zero() && f.is_zero()))
                    throw AdmissibilityError(where + ": " + slides(Q1, f * P, f));
                history.step(a, P, Q1);
                s.Q = Q1;  // as given: the memory holds it to the working precision
            }
        } catch (const rt::HistoryRefusal& e) {
            throw AdmissibilityError(where + ": " + e.what());
        }
        history.state().memory(s.memory.width, s.memory.g);
        if (st.kind == LoadStep::Kind::tangential && !s.astar)  // unloading: the stick zone of the reverse slip
            s.astar = history.state().slip ? history.state().slip->width : a;
        if (s.astar && b.has_contact(*s.astar)) b.check_admissible(*s.astar);
        if (const auto& slip = history.state().slip; st.kind == LoadStep::Kind::general && slip) {
            if (b.has_contact(slip->width)) b.check_admissible(slip->width);
            s.slip = SlipState{slip->width, slip->sign};
        }
        s.a = a;
        s.P = P;
        if (st.kind == LoadStep::Kind::general) s.work = history.state().work;
        states.push_back(history.state());
        if (st.kind == LoadStep::Kind::tangential) s.Q = m.tforce(s.memory);
        Q = s.Q.value_or(0);
        steps.push_back(s);
    }
    if (scene.general_history()) {  // each closed cycle's energy: A/pi times the change of the work
        const numeric A_pi = scene.material.compliance() / GiNaC::ex_to<numeric>(GiNaC::Pi.evalf());
        const auto from = rt::closed_cycles(states, f, numeric(10).power(numeric(-static_cast<long>(Digits) + 10)));
        for (size_t j = 0; j < steps.size(); ++j)
            if (from[j]) {
                steps[j].cycle_from = steps[*from[j]].number;
                steps[j].energy = A_pi * (*steps[j].work - *steps[*from[j]].work);
            }
    }
    return steps;
}

RunReport run_scene(const Scene& scene, const std::string& out_dir, bool force) {
    // the destination is checked (and the temporary folder made) before any work
    OutputFolder out(out_dir, force, {scene.file, scene.profile.file});
    RunReport report;
    report.needed = needed_closed_forms(scene);
    Profile profile = scene.profile;
    const numeric A = scene.material.compliance();
    profile.set_compliance(A);
    const numeric beta = scene.material.dundurs_beta();
    if (const auto w = coupling_warning(scene.material)) report.warnings.push_back(*w);
    Derivation d(profile, scene.parameters);
    ExactBackend b(d, scene.parameters, scene.digits);
    ExactMechanics m(b);
    // no 'backend': the compiled one where it exists (at most 17 digits)
    const bool quadrature = scene.backend == "quadrature";
    bool compiled = scene.backend == "compiled" || quadrature || (scene.backend.empty() && scene.digits <= 17);
    const std::string compiled_name = quadrature ? "quadrature" : "compiled";
    const int digits = compiled ? 17 : std::max(scene.digits, 17);
    // the kernels of the fields the outputs need, no more (nothing else is derived); where they
    // cannot be built and the scene did not ask for them, the exact backend instead
    std::unique_ptr<QuadratureRoutes> routes;  // the quadrature backend's derivation (outlives cb)
    std::unique_ptr<CompiledBackend> cb;
    if (compiled && !evaluated_fields(scene).empty()) {
        std::vector<FieldKind> fields;
        for (const std::string& field : evaluated_fields(scene)) {
            const std::vector<FieldKind>& k = find_field(field)->closed_forms;
            fields.insert(fields.end(), k.begin(), k.end());
        }
        try {
            if (quadrature) routes = std::make_unique<QuadratureRoutes>(profile, scene.parameters, std::nullopt);
            cb = quadrature ? std::make_unique<CompiledBackend>(routes->derivation, routes->values, fields)
                            : std::make_unique<CompiledBackend>(d, scene.parameters, fields);
        } catch (const CompileError& e) {
            if (!scene.backend.empty()) throw;
            report.warnings.push_back(std::string(e.what()) + "\nusing the exact backend instead");
            compiled = false;
        }
    }
    auto kernels = [&]() -> const CompiledBackend& { return *cb; };

    report.steps = solve_history(scene, b, m);

    // one output at one step, into the file `name` of the temporary folder: its manifest record
    auto evaluate = [&](const OutputRequest& o, int n, const std::string& name) {
        const StepState& s = report.steps[n - 1];
        const FrictionMemory<numeric>& t = s.memory;  // the state of friction every field reads
        const FrictionMemory<double> td = in_doubles(t);
        std::ostringstream csv;
        const bool fast = compiled;
        Retakes retakes{name};
        if (fast && o.field == "stress") {
            auto exact = [&](size_t ix, size_t iz) {
                const StressState st =
                    m.stress(s.a, t, o.points.x[ix], o.points.z[iz], scene.material.body.nu, scene.material.plane);
                std::array<double, 4> v{};
                const numeric parts[4] = {st.sigma_x, st.sigma_z, st.tau_xz, st.von_mises};
                for (size_t c = 0; c < 4; ++c) v[c] = exact_double([&] { return parts[c]; }, name);
                return v;
            };
            write_stress_grid(
                out, name, kernels(), o.points, digits,
                {s.a.to_double(), td, scene.material.body.nu.to_double(), scene.material.plane == Plane::strain},
                retakes, exact);
        } else if (fast && (o.field == "uz" || o.field == "ux")) {
            csv << "x," << o.field << "\n";
            const CompiledBackend& k = kernels();
            std::vector<double> xs;
            for (const numeric& x : o.points.x) xs.push_back(x.to_double());
            std::vector<double> v(xs.size());
            if (o.field == "uz")
                k.uz_line(s.a.to_double(), td, beta.to_double(), xs.data(), xs.size(), o.xref->to_double(), v.data());
            else k.ux_line(s.a.to_double(), td, beta.to_double(), xs.data(), xs.size(), o.xref->to_double(), v.data());
            if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) {
                // a displacement line is marched from the edges: taken again whole
                std::vector<numeric> exact = o.field == "uz" ? m.uz_line(s.a, t, o.points.x, *o.xref, beta)
                                                             : m.ux_line(s.a, t, o.points.x, *o.xref, beta);
                retakes.take(v, [&](size_t i) { return exact_double([&] { return exact[i]; }, name); });
            }
            for (size_t i = 0; i < xs.size(); ++i)
                csv << decimal(o.points.x[i], digits) << "," << format_double(v[i], digits) << "\n";
        } else if (fast) {
            csv << "x," << o.field << "\n";
            const CompiledBackend& k = kernels();
            const double a = s.a.to_double();
            std::vector<double> xs, v(o.points.x.size());
            for (const numeric& x : o.points.x) xs.push_back(x.to_double());
            // doubles for the threads (CLN's reference counts are not atomic)
            const bool pressure = o.field == "pressure";
            parallel_ranges(
                static_cast<Eigen::Index>(xs.size()),
                [&](Eigen::Index b, Eigen::Index e) {
                    if (pressure) k.pressure_line(a, &xs[b], &v[b], size_t(e - b));
                    else k.traction_line(td, &xs[b], &v[b], size_t(e - b));
                },
                0, name, points_per_block);
            retakes.take(v, [&](size_t i) {
                const numeric& x = o.points.x[i];
                return exact_double([&] { return pressure ? b.pressure_at(s.a, x) : m.traction(t, x); }, name);
            });
            for (size_t i = 0; i < xs.size(); ++i)
                csv << decimal(o.points.x[i], digits) << "," << format_double(v[i], digits) << "\n";
        } else if (o.field == "stress") {
            csv << "x,z,sigma_x,sigma_z,tau_xz,von_mises\n";
            Progress progress(name, static_cast<long>(o.points.x.size() * o.points.z.size()));
            for (const numeric& z : o.points.z)
                for (const numeric& x : o.points.x) {
                    progress.tick();
                    const StressState st = m.stress(s.a, t, x, z, scene.material.body.nu, scene.material.plane);
                    csv << decimal(x, digits) << "," << decimal(z, digits);
                    for (const numeric& c : {st.sigma_x, st.sigma_z, st.tau_xz, st.von_mises})
                        csv << "," << decimal(c, digits);
                    csv << "\n";
                }
        } else {
            csv << "x," << o.field << "\n";
            std::vector<std::string> values;
            if (o.field == "uz" || o.field == "ux") {
                for (const numeric& v : o.field == "uz" ? m.uz_line(s.a, t, o.points.x, *o.xref, beta)
                                                        : m.ux_line(s.a, t, o.points.x, *o.xref, beta))
                    values.push_back(decimal(v, digits));
            } else {
                Progress progress(name, static_cast<long>(o.points.x.size()));
                for (const numeric& x : o.points.x)
                    progress.tick(),
                        values.push_back(format_value(
                            [&] { return o.field == "pressure" ? b.pressure_at(s.a, x) : m.traction(t, x); }, digits));
            }
            for (size_t k = 0; k < values.size(); ++k)
                csv << decimal(o.points.x[k], digits) << "," << values[k] << "\n";
        }
        if (const auto w = retakes.warning()) report.warnings.push_back(*w);
        out.append(name, csv.str());
        report.files.push_back(name);
        nlohmann::json j = {{"file", name},
                            {"field", o.field},
                            {"step", n},
                            {"backend", fast ? compiled_name : "exact"},
                            {"points", o.points.z.empty() ? o.points.x.size() : o.points.x.size() * o.points.z.size()}};
        if (o.xref) j["xref"] = o.xref->to_double();
        const FieldSpec* spec = find_field(o.field);
        j["columns"] = spec->inputs + "," + spec->outputs;  // the CSV's header
        if (!o.points.z.empty())
            j["grid"] = {
                {"nx", o.points.x.size()}, {"nz", o.points.z.size()}, {"order", "x fastest: rows of constant z"}};
        return j;
    };

    // outputs, into the temporary folder renamed at the end
    {
        nlohmann::json outputs = nlohmann::json::array();
        std::map<std::string, int> count;  // outputs of each field so far: the K-th is FIELD_K_stepN.csv
        for (const OutputRequest& o : scene.outputs) {
            const int k = ++count[o.field];
            const std::string stem = o.field + (k > 1 ? "_" + std::to_string(k) : "");
            std::vector<std::pair<int, std::string>> grids;  // a grid output also as VTK, one .vtr per step
            std::vector<nlohmann::json> records;
            for (const int n : o.steps) {
                const std::string name = stem + "_" + step_name(n);
                nlohmann::json record = evaluate(o, n, name + ".csv");
                if (!o.points.z.empty()) {
                    vtr_from_csv(out.path() / (name + ".csv"), o.points.x.size(), o.points.z.size(),
                                 [&](const std::string& text) { out.append(name + ".vtr", text); });
                    report.files.push_back(name + ".vtr");
                    record["vtk"] = name + ".vtr";
                    grids.push_back({n, name + ".vtr"});
                }
                records.push_back(record);
            }
            if (!grids.empty()) {  // the steps of one output in ParaView
                out.write(stem + ".pvd", pvd_collection(grids));
                report.files.push_back(stem + ".pvd");
                for (nlohmann::json& r : records) r["pvd"] = stem + ".pvd";
            }
            for (nlohmann::json& r : records) outputs.push_back(std::move(r));
        }
        nlohmann::json history;  // null but for [[step]] scenes
        if (scene.general_history())
            history = write_history(
                scene, report, out, b, digits,
                [&](const numeric& a, const FrictionMemory<numeric>& mem, const numeric& x, const numeric& xref) {
                    if (!compiled) return decimal(m.ux_line(a, mem, {x}, xref, beta)[0], digits);
                    double v = 0;
                    const double xd = x.to_double();
                    kernels().ux_line(a.to_double(), in_doubles(mem), beta.to_double(), &xd, 1, xref.to_double(), &v);
                    if (!std::isfinite(v))
                        v = exact_double([&] { return m.ux_line(a, mem, {x}, xref, beta)[0]; }, "history.csv");
                    return format_double(v, digits);
                },
                [&]() -> std::function<std::string(double)> {
                    const bool loops = std::any_of(scene.plots.begin(), scene.plots.end(),
                                                   [](const PlotRequest& p) { return p.loop; });
                    if (!compiled || !loops) return {};
                    return [&](double xref) {
                        return traced_loop(kernels(), scene, report.steps, beta.to_double(), xref, 16);
                    };
                }());
        // after history.csv: a loop plot draws its data
        const nlohmann::json figures = draw_plots(
            scene, report, out, evaluate,
            [&](const numeric& a) {
                const numeric x0 = b.frame_x0(a);
                return std::pair{x0.to_double(), (x0 + a).to_double()};
            },
            compiled);
        for (int k = 0; k <= static_cast<int>(FieldKind::gap); ++k)
            if (d.derived(static_cast<FieldKind>(k))) report.derived.push_back(field_name(static_cast<FieldKind>(k)));
        std::vector<std::string> fields;  // the outputs' fields, each once
        for (const OutputRequest& o : scene_outputs(scene))
            if (std::find(fields.begin(), fields.end(), o.field) == fields.end()) fields.push_back(o.field);

        nlohmann::json steps = nlohmann::json::array();
        for (const StepState& s : report.steps) {
            // the contact's edges in the punch frame (where a 'solve' profile's are found at all)
            const numeric x0 = b.frame_x0(s.a);
            nlohmann::json j = {{"step", s.number},
                                {"kind", s.kind == LoadStep::Kind::normal ? "normal" : "tangential"},
                                {"a", decimal(s.a, digits)},
                                {"P", decimal(s.P, digits)},
                                {"x_left", decimal(x0, digits)},
                                {"x_right", decimal(x0 + s.a, digits)}};
            if (const auto& u = profile.unknown) j["unknown"] = {{u->name, decimal(b.unknown(s.a), digits)}};
            if (s.kind == LoadStep::Kind::general) {
                j["kind"] = "step";
                j["Q"] = decimal(*s.Q, digits);
                j["zones"] = zones_record(b, s, digits);
                nlohmann::json w = nlohmann::json::array(), g = nlohmann::json::array();
                for (const numeric& v : s.memory.width) w.push_back(decimal(v, digits));
                for (const numeric& v : s.memory.g) g.push_back(decimal(v, digits));
                j["memory"] = {{"widths", w}, {"coefficients", g}};
                if (s.cycle_from) j["cycle"] = {{"from_step", *s.cycle_from}, {"energy", decimal(*s.energy, digits)}};
            }
            if (s.astar) {
                j["astar"] = decimal(*s.astar, digits);
                j["Q"] = decimal(*s.Q, digits);
                if (b.has_contact(*s.astar)) {
                    const numeric xs = b.frame_x0(*s.astar);
                    j["stick_x_left"] = decimal(xs, digits);
                    j["stick_x_right"] = decimal(xs + *s.astar, digits);
                }
            }
            steps.push_back(j);
        }
        nlohmann::json params = nlohmann::json::object();
        for (const ParamDecl& p : profile.params) {
            auto it = scene.parameters.find(p.name);
            params[p.name] = decimal(it != scene.parameters.end() ? it->second : p.value, digits);
        }
        report.files.push_back("manifest.json");
        nlohmann::json manifest = {
            {"generator", output_generator},
            {"version", PUNCHLINE_VERSION},
            {"scene", scene.file},
            {"profile", scene.profile.file},
            {"backend", compiled ? compiled_name : "exact"},
            {"digits", digits},
            {"parameters", params},
            {"material",
             {{"compliance_A", decimal(A, digits)},
              {"dundurs_beta", decimal(beta, digits)},
              {"plane", scene.material.plane == Plane::strain ? "strain" : "stress"},
              {"friction", decimal(scene.friction, digits)}}},
            {"steps", steps},
            {"fields", fields},
            {"derived_fields", report.needed},  // what the job needs: the same whatever the kernel cache holds
            {"outputs", outputs},
            {"figures", figures},
            {"warnings", report.warnings},
            {"files", report.files},  // everything in the folder: what a later run may replace
        };
        if (!history.is_null()) manifest["history"] = history;
        out.write("manifest.json", manifest.dump(2) + "\n");
    }
    out.commit();
    return report;
}

std::string scene_output_folder(const std::string& scene, const std::string& suffix) {
    std::string name = scene;
    if (const size_t dot = name.rfind(".scene"); dot != std::string::npos) name = name.substr(0, dot);
    return std::filesystem::path(name).filename().string() + suffix;
}

}  // namespace punchline
