// libFuzzer target: the profile parser and the decomposition of the gap into primitives
// (src/language, src/derive/decompose.cpp). Any input must give a profile or one of the errors a
// user can cause (ProfileError with a place, UsageError, AdmissibilityError); anything else is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "punchline/derivation.hpp"
#include "punchline/output.hpp"
#include "punchline/special.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const bool ready = [] {
        punchline::register_special_functions();
        return true;
    }();
    (void)ready;
    if (size > punchline::max_input_bytes) return 0;  // what punchline reads of an input file at most
    try {
        const punchline::Profile p =
            punchline::parse_profile(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
        punchline::Derivation d(p, {});  // the decomposition and its constraints
    } catch (const punchline::ProfileError&) {
    } catch (const punchline::UsageError&) {
    } catch (const punchline::AdmissibilityError&) {}
    return 0;
}
