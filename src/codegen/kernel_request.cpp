// The record a run-time kernel library is generated from, and the child's side of it.
#include <sstream>
#include <stdexcept>

#include "punchline/codegen.hpp"

namespace punchline {

namespace {
const char* header = "punchline-kernel-request 1";

FieldKind field_kind(const std::string& name) {
    for (int k = 0; k <= static_cast<int>(FieldKind::gap); ++k)
        if (name == field_name(static_cast<FieldKind>(k))) return static_cast<FieldKind>(k);
    throw std::invalid_argument("kernel request: unknown field '" + name + "'");
}
}  // namespace

std::string KernelRequest::text() const {
    std::ostringstream o;
    o << header << "\nparameters";
    for (const std::string& p : parameters) o << " " << p;
    o << "\n";
    for (const auto& [name, v] : fixed) o << "fixed " << name << " " << v << "\n";  // exact: p/q
    for (const FieldKind f : fields) o << "field " << field_name(f) << "\n";
    if (routes == Routes::quadrature) o << "routes quadrature\n";
    o << "profile\n" << profile_text;
    return o.str();
}

KernelRequest KernelRequest::parse(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    if (!std::getline(in, line) || line != header) throw std::invalid_argument("not a kernel request");
    KernelRequest r;
    while (std::getline(in, line) && line != "profile") {
        std::istringstream words(line);
        std::string kind, name, value;
        words >> kind;
        if (kind == "parameters") {
            while (words >> name) r.parameters.push_back(name);
        } else if (kind == "fixed" && words >> name >> value) {
            const auto v = parse_exact_number(value);
            if (!v) throw std::invalid_argument("kernel request: bad value '" + value + "'");
            r.fixed[name] = *v;
        } else if (kind == "field" && words >> name) {
            r.fields.push_back(field_kind(name));
        } else if (kind == "routes" && words >> name && name == "quadrature") {
            r.routes = Routes::quadrature;
        } else {
            throw std::invalid_argument("kernel request: bad line '" + line + "'");
        }
    }
    std::ostringstream rest;
    rest << in.rdbuf();
    r.profile_text = rest.str();
    return r;
}

KernelRequest kernel_request(const Derivation& d, const std::vector<FieldKind>& fields) {
    KernelRequest r;
    r.profile_text = d.profile().text;
    for (const ParamDecl& p : d.profile().params) r.parameters.push_back(p.name);
    r.fixed = d.fixed_parameters();
    r.fields = fields;
    r.routes = d.routes();
    return r;
}

std::string generate_requested_kernels(const KernelRequest& r) {
    Profile p = parse_profile(r.profile_text, "kernel request");
    // a scene's material turns a 'let A' into a parameter (its value is a kernel input)
    if (!p.find_param("A") && std::find(r.parameters.begin(), r.parameters.end(), "A") != r.parameters.end())
        p.set_compliance(1);
    if (r.routes == Routes::quadrature) p.add_quadrature_tolerance();
    std::vector<std::string> names;
    for (const ParamDecl& q : p.params) names.push_back(q.name);
    if (names != r.parameters) throw std::invalid_argument("kernel request: the profile's parameters differ");
    Derivation d(p, r.fixed, r.routes);
    if (d.fixed_parameters() != r.fixed) throw std::invalid_argument("kernel request: the fixed parameters differ");
    return generate_kernels(d, r.fields);
}

}  // namespace punchline
