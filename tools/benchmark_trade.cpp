// punchline-benchmark --trade DIR: the speed-accuracy trade of the backends. One fixed sample of
// pressure points for each of three profiles (the paper's punch, a non-integer power law, a 1 - cos
// punch with no closed form), evaluated by every backend and setting: the exact backend at 20 and
// 40 digits, the compiled backend (its closed forms inside, its growth route next to a smooth
// edge), the quadrature backend at tolerances 1e-4 .. 1e-13. Each row is the median time per point
// and the largest error against the exact backend at 80 digits, relative to the sample's scale
// (its largest pressure). A table on stdout (or --json), and DIR/trade.png (error against time,
// log-log, one marker per backend, one colour per profile) with its gnuplot script and data.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "benchmark_support.hpp"
#include "punchline/compiled_backend.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/plot.hpp"

using namespace punchline;

namespace bench {

namespace {

struct TradeCase {
    std::string name, text;
    double a;
};

struct TradeRow {
    std::string profile, backend, setting;
    double ns = 0, error = 0;  // error < 0: the reference itself
    long points = 0;
    bool whole = true;  // over the whole sample (the figure's rows), not a part of it
};

// A fixed sample in the punch frame: 16 points across the contact, and 4 within 1e-3 a of its
// edges (1e-4 a and 1e-6 a from each), where the compiled backend takes its growth route.
struct Sample {
    std::vector<double> inside, near_edges;
    std::vector<double> all() const {
        std::vector<double> v = inside;
        v.insert(v.end(), near_edges.begin(), near_edges.end());
        return v;
    }
};

Sample sample(double x0, double a) {
    Sample s;
    for (int k = 0; k < 16; ++k) s.inside.push_back(x0 + a * (0.02 + 0.96 * k / 15.0));
    for (const double d : {1e-4, 1e-6}) s.near_edges.push_back(x0 + a * d), s.near_edges.push_back(x0 + a * (1 - d));
    return s;
}

// ns per point of a compiled line over the points, repeated to at least 20000 points
double line_ns(const CompiledBackend& k, double a, const std::vector<double>& xs) {
    std::vector<double> x;
    while (x.size() < 20000) x.insert(x.end(), xs.begin(), xs.end());
    std::vector<double> out(x.size());
    return median_seconds([&] { k.pressure_line(a, x.data(), out.data(), x.size()); }) / double(x.size()) * 1e9;
}

double max_error(const std::vector<double>& got, const std::vector<double>& want, double scale) {
    double e = 0;
    for (size_t i = 0; i < got.size(); ++i) e = std::max(e, std::abs(got[i] - want[i]) / scale);
    return e;
}

// The rows of one profile: the reference first, then every backend and setting.
std::vector<TradeRow> profile_rows(const TradeCase& c) {
    const Profile p = parse_profile(c.text, c.name);
    const ValueMap values = {{"a", exact_double(c.a)}};
    Derivation d(p, values);
    const double x0 = ExactBackend(d, values, 20).frame_x0(exact_double(c.a)).to_double();
    const Sample s = sample(x0, c.a);
    const std::vector<double> xs = s.all();
    std::vector<TradeRow> rows;
    // the exact values as printed (rounded to their digits), kept exact: their errors are far
    // below a double's
    auto exact_values = [&](int digits, std::vector<GiNaC::numeric>& v) {
        ExactBackend e(d, values, digits);
        const double t = median_seconds(
            [&] {
                v.clear();
                for (const double x : xs)
                    v.push_back(
                        *parse_exact_number(format_number(e.pressure_at(exact_double(c.a), exact_double(x)), digits)));
            },
            1);
        return t / double(xs.size()) * 1e9;
    };
    std::vector<GiNaC::numeric> exact_ref, exact_v;
    rows.push_back({c.name, "exact", "80 digits", exact_values(80, exact_ref), -1, long(xs.size())});
    std::vector<double> ref;
    double scale = 0;
    for (const GiNaC::numeric& r : exact_ref)
        ref.push_back(r.to_double()), scale = std::max(scale, std::abs(ref.back()));
    for (const int digits : {20, 40}) {
        const double ns = exact_values(digits, exact_v);
        GiNaC::numeric e = 0;
        for (size_t i = 0; i < xs.size(); ++i) e = std::max(e, GiNaC::abs(exact_v[i] - exact_ref[i]));
        rows.push_back(
            {c.name, "exact", std::to_string(digits) + " digits", ns, e.to_double() / scale, long(xs.size())});
    }
    // the compiled backend on each part of the sample, as a user gets it
    const CompiledBackend k(d, values, {FieldKind::pressure, FieldKind::dforce, FieldKind::force});
    const size_t n_in = s.inside.size();
    auto part = [&](const std::vector<double>& pts, size_t first) {
        std::vector<double> got(pts.size()), want(ref.begin() + long(first), ref.begin() + long(first + pts.size()));
        k.pressure_line(c.a, pts.data(), got.data(), pts.size());
        return max_error(got, want, scale);
    };
    const bool closed = d.integrated_term() == nullptr;
    rows.push_back({c.name, "compiled", "all points", line_ns(k, c.a, xs), part(xs, 0), long(xs.size())});
    rows.push_back({c.name, "compiled", closed ? "inside, closed forms" : "inside, slope integrals",
                    line_ns(k, c.a, s.inside), part(s.inside, 0), long(n_in), false});
    rows.push_back({c.name, "compiled", "near the edges", line_ns(k, c.a, s.near_edges), part(s.near_edges, n_in),
                    long(s.near_edges.size()), false});
    // the quadrature backend: one compilation, the tolerance a kernel input
    for (const double tol : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-13}) {
        QuadratureRoutes q(p, values, tol);
        const CompiledBackend kq(q.derivation, q.values, {FieldKind::pressure, FieldKind::dforce, FieldKind::force});
        std::vector<double> got(xs.size());
        kq.pressure_line(c.a, xs.data(), got.data(), xs.size());
        std::ostringstream setting;
        setting << "tol " << tol;
        rows.push_back(
            {c.name, "quadrature", setting.str(), line_ns(kq, c.a, xs), max_error(got, ref, scale), long(xs.size())});
        if (tol != 1e-10) continue;  // the default's cost by part, as for the compiled backend
        const std::vector<double> in_ref(ref.begin(), ref.begin() + long(n_in)),
            edge_ref(ref.begin() + long(n_in), ref.end());
        const std::vector<double> in_got(got.begin(), got.begin() + long(n_in)),
            edge_got(got.begin() + long(n_in), got.end());
        rows.push_back({c.name, "quadrature", "tol 1e-10, inside", line_ns(kq, c.a, s.inside),
                        max_error(in_got, in_ref, scale), long(n_in), false});
        rows.push_back({c.name, "quadrature", "tol 1e-10, near the edges", line_ns(kq, c.a, s.near_edges),
                        max_error(edge_got, edge_ref, scale), long(s.near_edges.size()), false});
    }
    return rows;
}

std::vector<TradeCase> trade_cases(const std::string& dir) {
    return {
        {"flat_rounded.prof", input_text(dir, "flat_rounded.prof", "profile"), 12.4},
        {"power.prof", input_text(dir, "power.prof", "profile"), 2.0},
        {"1 - cos (formula)",
         "param k = 0.02\nparam L = 6\nparam A = 1\nframe x0 = -a/2\nedges smooth smooth\ngap = k*(1 - cos(x/L))\n",
         7.9},
    };
}

// the figure: per profile and backend one curve of (ns, error), through its settings
Figure trade_figure(const OutputFolder& out, const std::vector<TradeRow>& rows, std::vector<std::string>& files) {
    Figure f;
    f.name = "trade";
    f.title = "pressure: error against time per point (fixed sample, one core)";
    f.xlabel = "ns per point (median)";
    f.ylabel = "largest error / scale, against 80 digits";
    f.log_x = f.log_y = true;
    f.width = 1200, f.height = 640;
    f.key = "outside right top vertical";
    const std::map<std::string, std::string> marker = {{"exact", "7"}, {"compiled", "5"}, {"quadrature", "9"}};
    int colour = 0;
    std::string profile;
    for (size_t i = 0; i < rows.size();) {
        if (rows[i].profile != profile) profile = rows[i].profile, ++colour;
        const std::string backend = rows[i].backend;
        std::string data = "ns,error\n", file = "trade-" + std::to_string(colour) + "-" + backend + ".csv";
        for (; i < rows.size() && rows[i].profile == profile && rows[i].backend == backend; ++i)
            if (rows[i].error > 0 && rows[i].whole)
                data += format_double(rows[i].ns, 6) + "," + format_double(rows[i].error, 6) + "\n";
        out.write(file, data);
        files.push_back(file);
        f.curves.push_back(
            {file, profile + ", " + backend,
             "linespoints pointtype " + marker.at(backend) + " pointsize 1.5 linecolor " + std::to_string(colour)});
    }
    return f;
}

}  // namespace

int trade(const std::string& dir, const std::string& out_dir, bool json) {
    const std::vector<TradeCase> cases = trade_cases(dir);  // the inputs first: no output for a bad one
    OutputFolder out(out_dir, false);
    std::vector<TradeRow> rows;
    for (const TradeCase& c : cases) {
        std::fprintf(stderr, "punchline-benchmark: %s ...\n", c.name.c_str());
        for (const TradeRow& r : profile_rows(c)) rows.push_back(r);
    }
    std::vector<std::string> files;
    std::string table = "profile,backend,setting,ns_per_point,max_error,points\n";
    for (const TradeRow& r : rows)
        table += r.profile + "," + r.backend + "," + r.setting + "," + format_double(r.ns, 4) + "," +
                 (r.error < 0 ? "reference" : format_double(r.error, 2)) + "," + std::to_string(r.points) + "\n";
    out.write("trade.csv", table);
    files.push_back("trade.csv");
    const Figure f = trade_figure(out, rows, files);
    std::optional<std::string> failed;
    const bool drawn = write_figure(out, f, failed, files);
    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    nlohmann::json manifest = {{"generator", output_generator},
                               {"machine", machine()},
                               {"date", date},
                               {"files", files},
                               {"rows", nlohmann::json::array()}};
    for (const TradeRow& r : rows) {
        nlohmann::json o = {{"profile", r.profile},
                            {"backend", r.backend},
                            {"setting", r.setting},
                            {"ns_per_point", r.ns},
                            {"points", r.points}};
        o["max_error"] = r.error < 0 ? nlohmann::json() : nlohmann::json(r.error);  // null: the reference
        manifest["rows"].push_back(o);
    }
    out.write("manifest.json", manifest.dump(1) + "\n");
    out.commit();
    if (!drawn) std::fprintf(stderr, "punchline-benchmark: no figure: %s\n", failed.value_or("?").c_str());
    if (json) {
        std::printf("%s\n", manifest.dump(1).c_str());
        return 0;
    }
    std::printf("the speed-accuracy trade, %s, one core, %s, medians (%s)\n", machine().c_str(), date,
                (out_dir + "/trade.png").c_str());
    std::printf("%-20s %-11s %-26s %12s %12s\n", "profile", "backend", "setting", "ns/point", "max error");
    for (const TradeRow& r : rows)
        std::printf("%-20s %-11s %-26s %12.4g %12s\n", r.profile.c_str(), r.backend.c_str(), r.setting.c_str(), r.ns,
                    r.error < 0 ? "reference" : format_double(r.error, 2).c_str());
    return 0;
}

}  // namespace bench
