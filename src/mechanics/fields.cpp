#include "punchline/fields.hpp"

namespace punchline {

const std::vector<FieldSpec>& field_specs() {
    using K = FieldKind;
    static const std::vector<FieldSpec> f = {
        {"dforce", false, "s", "dforce", {K::dforce}, false},
        {"force", false, "a", "force", {K::force}, false},
        {"pressure", false, "x", "pressure", {K::pressure}, true},
        {"edge", false, "a", "k_left,k_right", {K::edge_left, K::edge_right}, false},
        // the contact's edges in the punch frame (and a 'solve' profile's unknown, a column of its name)
        {"frame", false, "a", "x_left,x_right", {}, false},
        {"potential", true, "x,z", "re_phi,im_phi", {K::potential}, false},
        {"dpotential", true, "x,z", "re_dphi,im_dphi", {K::dpotential}, false},
        {"traction", false, "x", "traction", {K::pressure}, true},
        {"tforce", false, "astar", "tforce", {K::force}, false},
        // the coupling terms (Dundurs' beta) take the force left of a point: the pressure, and P,
        // which checks a long line's table of it (mechanics_double.hpp)
        {"uz", false, "x", "uz", {K::potential, K::gap, K::pressure, K::force}, true},
        {"ux", false, "x", "ux", {K::potential, K::gap, K::pressure, K::force}, true},
        {"stress", true, "x,z", "sigma_x,sigma_z,tau_xz,von_mises", {K::potential, K::dpotential}, true},
    };
    return f;
}

const FieldSpec* find_field(const std::string& name) {
    for (const FieldSpec& f : field_specs())
        if (f.name == name) return &f;
    return nullptr;
}

std::string field_names(bool scene_outputs_only) {
    std::string s;
    for (const FieldSpec& f : field_specs())
        if (!scene_outputs_only || f.scene_output) s += (s.empty() ? "" : ", ") + f.name;
    return s;
}

const std::vector<FieldKind>& admissibility_closed_forms() {
    using K = FieldKind;
    static const std::vector<FieldKind> k = {K::dforce,     K::force,    K::pressure, K::edge_left,
                                             K::edge_right, K::residual, K::gap};
    return k;
}

std::vector<GiNaC::numeric> equally_spaced(const GiNaC::numeric& lo, const GiNaC::numeric& hi, long count) {
    std::vector<GiNaC::numeric> v;
    for (long i = 0; i < count; ++i) v.push_back(count == 1 ? lo : lo + (hi - lo) * GiNaC::numeric(i, count - 1));
    return v;
}

}  // namespace punchline
