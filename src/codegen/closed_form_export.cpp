// What `punchline export` writes, and the Python module's Profile.export: the closed forms named (or
// all) as LaTeX, a C++ header, a NumPy module or JSON.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>

#include "punchline/codegen.hpp"
#include "punchline/output.hpp"
#include "punchline/errors.hpp"
#include "punchline/exact_backend.hpp"
#include "punchline/fields.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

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

// The closed forms named, and those that a named field of the mechanics reads (fields.cpp): the
// header and the module carry traction, tforce, uz, ux and stress where their closed forms are.
std::vector<std::pair<std::string, FieldKind>> chosen_fields(const std::vector<std::string>& fields) {
    std::vector<FieldKind> wanted;
    for (const std::string& f : fields) {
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
        if (fields.empty() || std::find(wanted.begin(), wanted.end(), k) != wanted.end()) chosen.push_back({name, k});
    return chosen;
}

// The generalized Coulomb law after any load history (theory.md §6, §12), stated in the fields'
// names: what a program reading the closed forms combines for the tangential fields. The exported
// C++ and Python code implement it (their Memory, memory arguments).
nlohmann::json tangential_rules() {
    return {{"memory",
             "widths w_0 < ... < w_n (w_n <= a) and coefficients g_0 .. g_n-1, |g_k| <= f: the flat "
             "punches of widths in (w_k, w_k+1] carry g_k; a width without a contact carries nothing; "
             "monotonic loading to stick length astar with friction f: widths (astar, a), coefficient f"},
            {"weights", "omega_j = g_j-1 - g_j with g_-1 = g_n = 0"},
            {"traction", "q(x) = sum_k g_k (pressure(w_k+1, x) - pressure(w_k, x)) = sum_j omega_j pressure(w_j, x)"},
            {"tforce", "Q = sum_j omega_j force(w_j)"},
            {"potential", "Phi(w) = potential(a, w) + i sum_j omega_j potential(w_j, w); the stresses from Phi"},
            {"uz",
             "uz = u(a) + beta A sum_j omega_j F(w_j), u the normal surface displacement, F(x) the force "
             "left of x, beta Dundurs' coupling, A the compliance"},
            {"ux", "ux = sum_j omega_j u(w_j) - beta A F(a)"}};
}

std::string json_export(const Profile& p, Derivation& d, const ValueMap& values,
                        const std::vector<std::pair<std::string, FieldKind>>& chosen) {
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
    j["tangential"] = tangential_rules();
    return j.dump(2) + "\n";
}

}  // namespace

void check_export(const ExportRequest& r) {
    if (r.to != "latex" && r.to != "json" && r.to != "cpp" && r.to != "python")
        throw UsageError("--to must be latex, cpp, python or json");
    chosen_fields(r.fields);
}

std::string export_closed_forms(const Profile& p, Derivation& d, const std::map<std::string, GiNaC::numeric>& values,
                                const ExportRequest& r) {
    check_export(r);
    const std::vector<std::pair<std::string, FieldKind>> chosen = chosen_fields(r.fields);
    std::vector<FieldKind> kinds;
    for (const auto& c : chosen) kinds.push_back(c.second);
    if (const Component* c = d.integrated_term(); c && r.to == "python")
        throw UsageError("export --to python: the gap's formula term '" + c->origin +
                         "' has no closed form, and the NumPy module has no quadrature for it yet (--to cpp carries "
                         "one; --to latex and --to json print its integrals)");
    // each carries punchline's mark in its first line, so that `export -o` recognises its own files
    if (r.to == "cpp") return marked_text(export_cpp_header(d, values, kinds, r.name_space));
    if (r.to == "python") return marked_text(export_python_module(d, values, kinds));
    if (r.to == "json") return marked_text(json_export(p, d, values, chosen), true);
    return marked_text(export_latex(d, kinds, r.standalone));
}

}  // namespace punchline
