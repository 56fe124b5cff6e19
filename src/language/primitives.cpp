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

bool is_primitive(const ex& e) {
    return is_ex_the_function(e, prim_hertz) || is_ex_the_function(e, prim_rounded) ||
           is_ex_the_function(e, prim_power) || is_ex_the_function(e, prim_sympower) ||
           is_ex_the_function(e, prim_flat) || is_ex_the_function(e, prim_mirror);
}

}  // namespace punchline
