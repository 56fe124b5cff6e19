// `punchline plot FILE --field F --at LIST`: a quick figure of one field (plot.hpp), without a
// scene: eval's CSV for each --vary value, a gnuplot script and the PNG, in a folder with a manifest.
#include <nlohmann/json.hpp>

#include <iostream>

#include "commands.hpp"
#include "punchline/errors.hpp"
#include "punchline/fields.hpp"
#include "punchline/output.hpp"
#include "punchline/plot.hpp"

namespace punchline::cli {

namespace {

struct Options : EvalRequest {
    std::string out, vary, component, title, xlabel, ylabel;
    std::vector<int> size;
    bool force = false;
};

// The CSV column a map shows: --component, else von_mises or the real part.
int map_column(const FieldSpec& spec, const std::string& component) {
    const std::vector<std::string> columns = split_text(spec.inputs + "," + spec.outputs, ',');
    const std::string want = !component.empty() ? component : spec.name == "stress" ? "von_mises" : columns.at(2);
    for (size_t k = 2; k < columns.size(); ++k)
        if (columns[k] == want) return static_cast<int>(k) + 1;
    std::string names;
    for (size_t k = 2; k < columns.size(); ++k) names += (names.empty() ? "" : ", ") + columns[k];
    throw UsageError("--component '" + want + "' is not a column of " + spec.name + " (one of " + names + ")");
}

// A grid's z span over its x span (equal axes), from --at X1:X2:NX,Z1:Z2:NZ; eval checks the
// numbers, so one that does not read here is reported there.
double grid_aspect(const std::string& at) {
    auto span = [](const std::string& range) {
        const std::vector<std::string> p = split_text(range, ':');
        const auto lo = p.size() == 3 ? parse_exact_number(p[0]) : std::nullopt;
        const auto hi = p.size() == 3 ? parse_exact_number(p[1]) : std::nullopt;
        return lo && hi ? (*hi - *lo).to_double() : 0.0;
    };
    const std::vector<std::string> ranges = split_text(at, ',');
    const double xs = span(ranges.at(0)), zs = span(ranges.at(1));
    return xs == 0 ? 1.0 : zs / xs;
}

int run(const Options& o) {
    const FieldSpec* spec = find_field(o.field);
    if (!spec) throw UsageError("unknown --field '" + o.field + "' (one of " + field_names() + ")");
    const bool map = spec->point;
    if (!map && !o.component.empty()) throw UsageError("--component applies to the fields at x:z points");
    if (map && split_text(o.at, ',').size() != 2) throw UsageError("a map needs --at X1:X2:NX,Z1:Z2:NZ (a grid)");
    const double aspect = map ? grid_aspect(o.at) : 1.0;
    if (!o.size.empty() &&
        (o.size.size() != 2 || o.size[0] < 100 || o.size[1] < 100 || o.size[0] > 10000 || o.size[1] > 10000))
        throw UsageError("--size must be WIDTH,HEIGHT in pixels, each in [100, 10000]");
    const int column = map ? map_column(*spec, o.component) : 2;  // checked before any work
    std::vector<std::string> values = {""};                       // one state, or one per --vary value
    std::string name;
    if (!o.vary.empty()) {
        const size_t eq = o.vary.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == o.vary.size())
            throw UsageError("--vary must be NAME=V1,V2,... (one curve per value)");
        name = o.vary.substr(0, eq);
        values = split_text(o.vary.substr(eq + 1), ',');
    }
    const std::string stem = std::filesystem::path(o.file).stem().string();
    const std::string dir = o.out.empty() ? stem + "-" + o.field + ".plot" : o.out;
    std::optional<OutputFolder> out;  // checked before any work, renamed into place at the end
    std::vector<std::string> files;
    std::vector<Figure> figures;
    Figure curves;
    curves.name = o.field;
    for (size_t k = 0; k < values.size(); ++k) {
        EvalRequest r = o;
        if (!name.empty()) r.sets.push_back(name + "=" + values[k]);
        std::pair<double, double> contact;  // where the map draws the contact
        const std::string csv = evaluate_csv(
            r,
            [&](const Profile&) {
                if (!out) out.emplace(dir, o.force, std::vector<std::string>{o.file});
            },
            map ? &contact : nullptr);
        const std::string tag = values.size() > 1 ? "_" + std::to_string(k + 1) : "";
        out->write(o.field + tag + ".csv", csv);
        files.push_back(o.field + tag + ".csv");
        const std::string key = name.empty() ? "" : name + " = " + values[k];
        if (!map) {
            curves.curves.push_back({o.field + tag + ".csv", key, ""});
            continue;
        }
        const std::string label = split_text(spec->inputs + "," + spec->outputs, ',')[size_t(column) - 1];
        Figure f = map_figure(*out, files, o.field + tag, csv, column, label, contact, aspect);
        f.title = label + ", " + stem + (key.empty() ? "" : ", " + key);
        figures.push_back(f);
    }
    if (!map) {
        curves.title = o.field + ", " + stem;
        curves.ylabel = o.field;
        figures.push_back(curves);
    }
    std::optional<std::string> failed;
    for (Figure& f : figures) {
        if (!o.title.empty()) f.title = o.title;
        f.xlabel = !o.xlabel.empty() ? o.xlabel : split_text(spec->inputs, ',')[0];
        if (!o.ylabel.empty()) f.ylabel = o.ylabel;
        if (!o.size.empty()) f.width = o.size[0], f.height = o.size[1];
        write_figure(*out, f, failed, files);
    }
    files.push_back("manifest.json");
    const nlohmann::json manifest = {{"generator", output_generator},
                                     {"version", PUNCHLINE_VERSION},
                                     {"profile", o.file},
                                     {"field", o.field},
                                     {"sets", o.sets},
                                     {"at", o.at},
                                     {"vary", o.vary},
                                     {"files", files}};
    out->write("manifest.json", manifest.dump(2) + "\n");
    out->commit();
    if (failed)
        std::cerr << "punchline: warning: figures not drawn: " << *failed << "; the data and gnuplot scripts are in "
                  << dir << "/\n";
    std::cout << "wrote " << files.size() << " files to " << dir << "/\n";
    return 0;
}

}  // namespace

std::function<int()> add_plot(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand("plot", "Draw one field as a PNG with gnuplot (data and script kept beside it)");
    c->footer(
        "Example:\n  punchline plot profiles/flat_rounded.prof --field pressure --vary a=10.8,11.6,12.4 "
        "--at=-7:7:281");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--field", o->field, field_names())->required();
    c->add_option("--at", o->at,
                  "As for eval: a line LO:HI:N (curves), or a grid X1:X2:NX,Z1:Z2:NZ for a map of a field at "
                  "points in the body")
        ->required();
    c->add_option("--set", o->sets, "As for eval: NAME=VALUE (repeatable)");
    c->add_option("--vary", o->vary, "NAME=V1,V2,...: one curve (or map) per value, e.g. a=10.8,11.6,12.4");
    c->add_option("--component", o->component, "The column a map shows (stress: default von_mises)");
    c->add_option("--plane", o->plane, "strain (default) or stress, for --field stress");
    c->add_option("--backend", o->backend, "As for eval: compiled, exact or quadrature");
    c->add_option("--digits", o->digits, "As for eval")->check(digits_check());
    c->add_option("--title", o->title, "The figure's title");
    c->add_option("--xlabel", o->xlabel, "The x axis label");
    c->add_option("--ylabel", o->ylabel, "The y axis label");
    c->add_option("--size", o->size, "WIDTH,HEIGHT in pixels (default 900,560)")->delimiter(',');
    c->add_option("-o,--output", o->out,
                  "Output folder (default PROFILE-FIELD.plot); replaced only when punchline wrote it, or with "
                  "--force");
    c->add_flag("--force", o->force, "Replace an existing output folder of plain files");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
