// consumer PROFILE A X...: the pressure of a profile at contact length A and punch-frame points X,
// from the exact backend (20 digits) and the compiled one, one line per point: x,exact,compiled,
// printed as `punchline eval` prints them.
#include <punchline/compiled_backend.hpp>
#include <punchline/exact_backend.hpp>
#include <punchline/number_format.hpp>
#include <punchline/profile.hpp>

#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
    if (argc < 4) {
        std::cerr << "usage: consumer PROFILE A X...\n";
        return 2;
    }
    try {
        const punchline::Profile profile = punchline::load_profile(argv[1]);
        // exact rationals, as the command line reads them (GiNaC::numeric("12.4") is a float)
        auto number = [](const char* text) {
            const std::optional<GiNaC::numeric> v = punchline::parse_exact_number(text);
            if (!v) throw std::invalid_argument(std::string("not a number: ") + text);
            return *v;
        };
        const punchline::ValueMap values = {{"a", number(argv[2])}};
        punchline::Derivation derivation(profile, values);
        punchline::ExactBackend exact(derivation, values, 20);
        const punchline::CompiledBackend compiled(derivation, values, {punchline::FieldKind::pressure});
        const double a = compiled.contact_length();
        for (int i = 3; i < argc; ++i) {
            const GiNaC::numeric x = number(argv[i]);
            std::cout << argv[i] << "," << punchline::format_number(exact.pressure(x), 20) << ","
                      << punchline::format_double(compiled.pressure_at(a, x.to_double()), 17) << "\n";
        }
    } catch (const std::exception& e) {
        std::cerr << "consumer: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
