// `punchline table`: reference values for authors of numerical codes. Every value of the table is
// computed twice on the exact backend, the load history included: with the digits asked, then with
// 20 more. A value is written only when the two agree in every printed digit; one that does not
// is computed with 20 more digits again until two successive precisions agree.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>

#include "punchline/fields.hpp"
#include "punchline/grid.hpp"
#include "punchline/number_format.hpp"
#include "punchline/output.hpp"
#include "punchline/scene.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

using json = nlohmann::ordered_json;  // keys in the order written: the parameters as the profile declares them

constexpr int check_extra = 20, max_extra = 160;

// v to two significant digits, to the nearest (a default point a reader can type)
numeric two_digits(const numeric& v) {
    if (v.is_zero()) return 0;
    const int k = 1 - static_cast<int>(std::floor(std::log10(std::abs(v.to_double()))));
    const numeric scale = numeric(10).power(k);
    return numeric(std::lround((v * scale).to_double())) / scale;
}

// The default points, from the largest contact of the history: 11 on the surface across it
// (a little beyond where its half length rounds up) and 9 below its centre, its right half and its
// right edge, at a tenth, a half and the whole of its half length.
TableRequest default_points(const TableRequest& given, const std::vector<StepState>& steps, ExactBackend& b) {
    TableRequest q = given;
    const StepState& widest =
        *std::max_element(steps.begin(), steps.end(), [](const StepState& l, const StepState& r) { return l.a < r.a; });
    const numeric h = two_digits(widest.a / 2), step = h / 10;
    const numeric centre = numeric(std::lround(((b.frame_x0(widest.a) + widest.a / 2) / step).to_double())) * step;
    if (q.x.empty()) q.x = equally_spaced(centre - h, centre + h, 11);
    if (q.body.empty())
        for (const numeric& z : {-h / 10, -h / 2, -h})
            for (const numeric& x : {centre, centre + h / 2, centre + h}) q.body.push_back({x, z});
    return q;
}

// The table's values as printed, in a fixed order: per step its lengths and forces, then the
// surface values and the stresses. One evaluation at `work` digits.
struct Values {
    std::vector<StepState> steps;
    std::vector<std::string> text;
};

const std::vector<std::string> step_keys = {"a", "P", "astar", "Q"};
const std::vector<std::string> surface_keys = {"pressure", "traction"};
const std::vector<std::string> stress_keys = {"sigma_x", "sigma_z", "tau_xz", "von_mises"};

// The table at `work` digits; `q`'s missing points are filled in from this history first.
Values evaluate(const Scene& scene, Derivation& d, TableRequest& q, int digits, int work,
                const std::function<void()>& tick) {
    ExactBackend b(d, scene.parameters, work);
    ExactMechanics m(b);
    Values v;
    v.steps = solve_history(scene, b, m);
    if (q.x.empty() || q.body.empty()) q = default_points(q, v.steps, b);
    auto put = [&](const std::function<numeric()>& f) { v.text.push_back(format_value(f, digits)); };
    for (const int n : q.steps) {
        const StepState& s = v.steps[size_t(n) - 1];
        const bool t = s.kind != LoadStep::Kind::normal;  // a tangential load (its state: s.memory)
        for (const std::optional<numeric>& x : {std::optional(s.a), std::optional(s.P), s.astar, s.Q})
            v.text.push_back(x ? format_number(*x, digits) : "");
        for (const numeric& x : q.x) {
            put([&] { return b.pressure_at(s.a, x); });
            if (t) put([&] { return m.traction(s.memory, x); });
            else v.text.push_back("");  // no tangential load
            tick();
        }
        for (const auto& [x, z] : q.body) {
            const StressState st = m.stress(s.a, s.memory, x, z, scene.material.body.nu, scene.material.plane);
            for (const numeric& c : {st.sigma_x, st.sigma_z, st.tau_xz, st.von_mises})
                v.text.push_back(format_number(c, digits));
            tick();
        }
    }
    return v;
}

// What every file of the table records: what was solved, how, and by which command (table.json's
// head; the CSV files' comment lines say the same).
// `profile`: the scene's, its compliance A from the material (a parameter, listed with the others).
json table_record(const Scene& scene, const Profile& profile, const std::string& command, const TableReport& r) {
    json params = json::object();
    for (const ParamDecl& p : profile.params) {
        const auto it = scene.parameters.find(p.name);
        params[p.name] = exact_text(it != scene.parameters.end() ? it->second : p.value, r.digits);
    }
    const MaterialPair& mat = scene.material;
    auto elastic = [](const Elastic& e) { return json{{"E", exact_text(e.E)}, {"nu", exact_text(e.nu)}}; };
    return {{"generator", output_generator},
            {"version", PUNCHLINE_VERSION},
            {"command", command},
            {"scene", scene.file},
            {"profile", scene.profile.file},
            {"parameters", params},
            {"material",
             {{"half_plane", elastic(mat.body)},
              {"punch", mat.punch ? elastic(*mat.punch) : json("rigid")},
              {"plane", mat.plane == Plane::strain ? "strain" : "stress"},
              {"friction", exact_text(scene.friction)},
              {"compliance_A", exact_text(mat.compliance(), r.digits)},
              {"dundurs_beta", exact_text(mat.dundurs_beta(), r.digits)}}},
            {"backend", "exact"},
            {"digits", r.digits},
            {"check_digits", r.check_digits},  // the load history re-solved with them too
            {"values", r.values},
            {"settled_later", r.rechecked},  // values that agreed only at a higher precision
            {"settled_by_digits", r.settled_digits},
            {"warnings", r.warnings}};
}

std::string csv_header(const json& h, const std::string& what) {
    auto text = [](const json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); };
    std::string params, material;
    for (const auto& [k, v] : h["parameters"].items()) params += (params.empty() ? "" : ", ") + k + " = " + text(v);
    const json& m = h["material"];
    const json& body = m["half_plane"];
    material = "half plane E = " + text(body["E"]) + ", nu = " + text(body["nu"]) + "; " +
               (m["punch"].is_string() ? "rigid punch"
                                       : "punch E = " + text(m["punch"]["E"]) + ", nu = " + text(m["punch"]["nu"])) +
               "; plane " + text(m["plane"]) + "; friction f = " + text(m["friction"]) +
               "; A = " + text(m["compliance_A"]) + ", Dundurs beta = " + text(m["dundurs_beta"]);
    std::string digits = text(h["digits"]) + " significant digits, each confirmed by the exact backend with " +
                         text(h["check_digits"]) + " (the load history re-solved)";
    if (h["settled_later"] != 0)
        digits += "; " + text(h["settled_later"]) + " settled only with up to " + text(h["settled_by_digits"]);
    std::string out = "# punchline reference table: " + what + "\n";
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"scene", text(h["scene"])},
             {"profile", text(h["profile"])},
             {"parameters", params},
             {"material", material},
             {"digits", digits},
             {"command", text(h["command"])},
             {"generator", text(h["generator"]) + " " + text(h["version"])}})
        out += "# " + k + ": " + v + "\n";
    for (const auto& w : h["warnings"]) out += "# warning: " + text(w) + "\n";
    return out;
}

// steps.csv, surface.csv, stress.csv and table.json from the settled values, and the manifest.
void write_files(const OutputFolder& out, const Scene& scene, const Profile& profile, const TableRequest& q,
                 const Values& v, const std::string& command, TableReport& report) {
    report.files = {"steps.csv", "surface.csv", "stress.csv", "table.json", "manifest.json"};
    json record = table_record(scene, profile, command, report);
    std::string steps =
        csv_header(record, "the load steps (lengths and forces per unit thickness)") + "step,kind,a,P,astar,Q\n";
    std::string surface = csv_header(record,
                                     "pressure p and traction q on the surface z = 0 (punch frame; "
                                     "no traction at a normal step)") +
                          "step,x,pressure,traction\n";
    std::string stress = csv_header(record, "stresses in the body z < 0 (punch frame; compression negative)") +
                         "step,x,z,sigma_x,sigma_z,tau_xz,von_mises\n";
    json rows = json::array();
    record["profile_text"] = read_text(scene.profile.file);
    size_t i = 0;
    // the next values, in evaluate's order, as the CSV row's cells and the JSON record's keys (null
    // where the CSV cell is empty)
    auto cells = [&](std::string& csv, json& record, const std::vector<std::string>& keys) {
        for (const std::string& k : keys) {
            csv += "," + v.text[i];
            record[k] = v.text[i].empty() ? json() : json(v.text[i]);
            ++i;
        }
        csv += "\n";
    };
    for (const int n : q.steps) {
        const StepState& s = v.steps[size_t(n) - 1];
        const std::string kind = s.kind == LoadStep::Kind::normal       ? "normal"
                                 : s.kind == LoadStep::Kind::tangential ? "tangential"
                                                                        : "step";
        json row = {{"step", n}, {"kind", kind}};
        steps += std::to_string(n) + "," + kind;
        cells(steps, row, step_keys);
        row["surface"] = row["body"] = json::array();
        for (const numeric& x : q.x) {
            json point = {{"x", exact_text(x)}};
            surface += std::to_string(n) + "," + exact_text(x);
            cells(surface, point, surface_keys);
            row["surface"].push_back(point);
        }
        for (const auto& [x, z] : q.body) {
            json point = {{"x", exact_text(x)}, {"z", exact_text(z)}};
            stress += std::to_string(n) + "," + exact_text(x) + "," + exact_text(z);
            cells(stress, point, stress_keys);
            row["body"].push_back(point);
        }
        rows.push_back(row);
    }
    record["steps"] = rows;
    out.write("steps.csv", steps);
    out.write("surface.csv", surface);
    out.write("stress.csv", stress);
    out.write("table.json", record.dump(2) + "\n");
    const json manifest = {{"generator", output_generator}, {"version", PUNCHLINE_VERSION},
                           {"command", record["command"]},  {"scene", scene.file},
                           {"kind", "reference table"},     {"files", report.files}};
    out.write("manifest.json", manifest.dump(2) + "\n");
}

}  // namespace

TableReport write_reference_table(const Scene& scene, const TableRequest& request, const std::string& out_dir,
                                  bool force, const std::string& command) {
    OutputFolder out(out_dir, force, {scene.file, scene.profile.file});
    Profile profile = scene.profile;
    profile.set_compliance(scene.material.compliance());
    Derivation d(profile, scene.parameters);
    TableRequest q = request;
    if (q.steps.empty())
        for (size_t k = 1; k <= scene.steps.size(); ++k) q.steps.push_back(static_cast<int>(k));
    const int digits = q.digits;
    // the points: the ones given, or the defaults from the first evaluation's history
    std::optional<Progress> progress;
    auto tick = [&] {
        if (!progress) progress.emplace("table", static_cast<long>(2 * q.steps.size() * (q.x.size() + q.body.size())));
        progress->tick();
    };

    // the table, then again with more digits, until every printed value has settled
    Values table = evaluate(scene, d, q, digits, digits, tick);
    int check = digits + check_extra;
    Values next = evaluate(scene, d, q, digits, check, tick);
    std::vector<size_t> open;
    for (size_t i = 0; i < table.text.size(); ++i)
        if (table.text[i] != next.text[i]) open.push_back(i);
    TableReport report{
        table.steps, {}, digits, check, check, static_cast<long>(table.text.size()), static_cast<long>(open.size()),
        {}};
    while (!open.empty()) {
        if (check - digits >= max_extra)
            throw std::runtime_error("reference table: a value did not settle with " + std::to_string(check) +
                                     " digits");
        Values more = evaluate(scene, d, q, digits, check + check_extra, tick);
        std::vector<size_t> still;
        for (const size_t i : open) {
            if (next.text[i] == more.text[i]) table.text[i] = more.text[i];
            else still.push_back(i);
        }
        open = still;
        next = std::move(more);
        check += check_extra;
    }
    report.settled_digits = check;
    if (const auto w = coupling_warning(scene.material)) report.warnings.push_back(*w);
    write_files(out, scene, profile, q, table, command, report);
    out.commit();
    return report;
}

}  // namespace punchline
