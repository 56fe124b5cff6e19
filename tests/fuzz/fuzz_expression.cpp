// libFuzzer target: the expression reader (src/language/expression_reader.cpp). Any input must
// give an expression or a ProfileError with a place; anything else (another exception, a crash,
// a sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "../../src/language/expression_reader.hpp"
#include "punchline/primitives.hpp"
#include "punchline/output.hpp"
#include "punchline/special.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const bool ready = [] {
        punchline::register_special_functions();
        return true;
    }();
    (void)ready;
    if (size > punchline::max_input_bytes) return 0;  // what punchline reads of an input file at most
    static const GiNaC::symbol R("R"), C("C"), b("b"), a("a");
    punchline::detail::ExpressionScope scope;
    scope.names = {{"R", R}, {"C", C}, {"b", b}, {"a", a}, {"pi", GiNaC::Pi}};
    scope.allow_primitives = true;
    try {
        punchline::detail::read_expression(std::string(reinterpret_cast<const char*>(data), size), {"fuzz", 1, 1},
                                           scope);
    } catch (const punchline::ProfileError&) {}
    return 0;
}
