// `punchline export FILE --to latex|cpp|python|json [--field F]... [-o OUT]`: the derived closed
// forms for papers (LaTeX align blocks), as code for other programs (a self-contained C++ header, a
// NumPy module; src/codegen/code_export.cpp) and as data (JSON with GiNaC's text form).
#include <nlohmann/json.hpp>

#include <optional>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "punchline/codegen.hpp"
#include "punchline/derivation.hpp"
#include "punchline/fields.hpp"
#include "punchline/output.hpp"

namespace punchline::cli {

using namespace GiNaC;

namespace {

struct Options {
    std::string file, to, out, name_space = "punchline_export";
    std::vector<std::string> fields, sets;
    bool standalone = false, force = false;
};

const std::vector<std::pair<std::string, FieldKind>>& exportable() {
    static const std::vector<std::pair<std::string, FieldKind>> f = {
        {"dforce", FieldKind::dforce},         {"force", FieldKind::force},
        {"pressure", FieldKind::pressure},     {"edge_left", FieldKind::edge_left},
        {"edge_right", FieldKind::edge_right}, {"potential", FieldKind::potential},
        {"dpotential", FieldKind::dpotential}};
    return f;
}

std::string text(const ex& e) {
    std::ostringstream os;
    os << e;
    return os.str();
}

int run(const Options& o) {
    if (o.to != "latex" && o.to != "json" && o.to != "cpp" && o.to != "python")
        throw UsageError("--to must be latex, cpp, python or json");
    // the closed forms named, and those that a named field of the mechanics reads (fields.cpp): the
    // header and the module carry traction, tforce, uz, ux and stress where their closed forms are
    std::vector<FieldKind> wanted;
    for (const std::string& f : o.fields) {
        const auto named =
            std::find_if(exportable().begin(), exportable().end(), [&](const auto& e) { return e.first == f; });
        const FieldSpec* spec = find_field(f);
        if (named != exportable().end()) {
            wanted.push_back(named->second);
        } else if (spec) {
            for (const FieldKind k : spec->closed_forms)
                if (k != FieldKind::gap) wanted.push_back(k);  // the gap comes with the displacements
        } else {
            throw UsageError("unknown --field '" + f + "' for export: one of " + field_names() +
                             ", edge_left, edge_right");
        }
    }
    std::vector<std::pair<std::string, FieldKind>> chosen;
    for (const auto& [name, k] : exportable())
        if (o.fields.empty() || std::find(wanted.begin(), wanted.end(), k) != wanted.end()) chosen.push_back({name, k});
    const Profile p = load_profile(o.file);
    const ValueMap values = parse_sets(p, o.sets);
    std::optional<OutputFile> file;  // checked before the derivation; written whole, then renamed
    if (!o.out.empty()) file.emplace(o.out, o.force, std::vector<std::string>{o.file});
    Derivation d(p, values);
    std::ostringstream out;
    std::vector<FieldKind> kinds;
    for (const auto& c : chosen) kinds.push_back(c.second);
    if (const Component* c = d.integrated_term(); c && o.to == "python")
        throw UsageError("export --to python: the gap's formula term '" + c->origin +
                         "' has no closed form, and the NumPy module has no quadrature for it yet (--to cpp carries "
                         "one; --to latex and --to json print its integrals)");
    if (o.to == "cpp") {
        out << export_cpp_header(d, values, kinds, o.name_space);
    } else if (o.to == "python") {
        out << export_python_module(d, values, kinds);
    } else if (o.to == "json") {
        nlohmann::json j;
        j["profile"] = p.file;
        j["generator"] = "punchline";
        j["local_frame"] = "0 < x < a; x_punch = x + x0";
        j["frame_x0"] = text(p.frame_x0);
        for (const ParamDecl& q : p.params)
            j["parameters"][q.name] = text(values.count(q.name) ? values.at(q.name) : q.value);
        for (const auto& [n, v] : d.fixed_parameters()) j["fixed_parameters"][n] = text(v);
        j["functions"] = {{"cauchy(q,b,a,z)", "int_b^a sqrt(t/(a-t)) q(t)/(t-z) dt, q(t) = sum_k q[k] t^k"},
                          {"dcauchy(q,b,a,z)", "d/dz cauchy(q,b,a,z)"},
                          {"cauchy_pv(q,b,a,x)", "principal value of cauchy on 0 < x < a"},
                          {"hyp2f1(a,b,c,z)", "Gauss hypergeometric function, principal branch"},
                          {"slope_abel(G)", "int_0^1 sqrt(u/(1-u)) G(u) du"},
                          {"slope_edge(G)", "int_0^1 G(u)/sqrt(u (1-u)) du"},
                          {"slope_cauchy(G,z,n)",
                           "int_0^1 sqrt(u/(1-u)) G(u)/(u-z)^n du; on 0 < z < 1 principal value (n = 1), finite part"}};
        for (const auto& [name, k] : chosen) {
            nlohmann::json terms = nlohmann::json::array();
            for (const GatedTerm& t : d.field(k))
                terms.push_back({{"where_positive", text(t.gate)}, {"value", text(t.value)}});
            j["fields"][name] = terms;
        }
        out << j.dump(2) << "\n";
    } else {
        out << export_latex(d, kinds, o.standalone);
    }
    if (file) {
        file->write(out.str());
        file->commit();
    } else {
        std::cout << out.str();
    }
    return 0;
}

}  // namespace

std::function<int()> add_export(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c =
        app.add_subcommand("export", "Export the derived closed forms (LaTeX, C++ header, Python module or JSON)");
    c->footer("Example:\n  punchline export profiles/flat_rounded.prof --to python -o flat_rounded.py");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--to", o->to, "latex | cpp | python | json")->required();
    c->add_flag("--standalone", o->standalone, "--to latex: a complete document (article, amsmath), not a fragment");
    c->add_option("--namespace", o->name_space, "C++ namespace of --to cpp (default punchline_export)");
    c->add_option("--field", o->fields,
                  "A field to export (repeatable; default all): a closed form (dforce, force, pressure, edge, "
                  "edge_left, edge_right, potential, dpotential), or traction, tforce, uz, ux, stress with the "
                  "closed forms they read (cpp and python carry the field itself)");
    c->add_option("--set", o->sets, "Override a parameter: NAME=VALUE (repeatable)");
    c->add_option("-o,--output", o->out,
                  "Output file (default: standard output). An existing file is replaced only when punchline wrote it");
    c->add_flag("--force", o->force, "Replace an existing output file that punchline did not write");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
