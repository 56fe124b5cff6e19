#include "punchline/primitives.hpp"

namespace punchline {

using namespace GiNaC;

static ex prim_hertz_eval(const ex& R) { return prim_hertz(R).hold(); }
static ex prim_rounded_eval(const ex& b, const ex& R) { return prim_rounded(b, R).hold(); }
static ex prim_power_eval(const ex& al, const ex& C) { return prim_power(al, C).hold(); }
static ex prim_sympower_eval(const ex& al, const ex& C) { return prim_sympower(al, C).hold(); }
static ex prim_flat_eval(const ex& P) { return prim_flat(P).hold(); }
static ex prim_mirror_eval(const ex& G) { return prim_mirror(G).hold(); }

REGISTER_FUNCTION(prim_hertz, eval_func(prim_hertz_eval).set_name("hertz"))
REGISTER_FUNCTION(prim_rounded, eval_func(prim_rounded_eval).set_name("rounded"))
REGISTER_FUNCTION(prim_power, eval_func(prim_power_eval).set_name("power"))
REGISTER_FUNCTION(prim_sympower, eval_func(prim_sympower_eval).set_name("sympower"))
REGISTER_FUNCTION(prim_flat, eval_func(prim_flat_eval).set_name("flat"))
REGISTER_FUNCTION(prim_mirror, eval_func(prim_mirror_eval).set_name("mirror"))

const std::vector<PrimitiveSpec>& primitives() {
    using A = const exvector&;
    static const std::vector<PrimitiveSpec> p = {
        {"hertz", 1, 1, [](A v) -> ex { return prim_hertz(v[0]); }, prim_hertz_SERIAL::serial,
         "xi^2 / (2 R), square edge at xi = 0"},
        {"rounded", 2, 2, [](A v) -> ex { return prim_rounded(v[0], v[1]); }, prim_rounded_SERIAL::serial,
         "H(xi - b) (xi - b)^2 / (2 R)"},
        {"power", 2, 2, [](A v) -> ex { return prim_power(v[0], v[1]); }, prim_power_SERIAL::serial, "C xi^alpha"},
        {"sympower", 2, 2, [](A v) -> ex { return prim_sympower(v[0], v[1]); }, prim_sympower_SERIAL::serial,
         "C |xi - a/2|^alpha"},
        {"flat", 0, 1, [](A v) -> ex { return prim_flat(v.empty() ? ex(0) : v[0]); }, prim_flat_SERIAL::serial,
         "zero gap; a flat punch with two square edges carrying force P (flat(): P = 0)"},
        {"mirror", 1, 1, [](A v) -> ex { return prim_mirror(v[0]); }, prim_mirror_SERIAL::serial, "G(a - xi)"},
    };
    return p;
}

bool is_primitive(const ex& e) {
    if (!is_a<function>(e)) return false;
    const unsigned serial = ex_to<function>(e).get_serial();
    for (const PrimitiveSpec& p : primitives())
        if (p.serial == serial) return true;
    return false;
}

std::string primitive_names() {
    std::string names;
    for (const PrimitiveSpec& p : primitives()) names += (names.empty() ? "" : ", ") + std::string(p.name);
    return names;
}

}  // namespace punchline
