// punchline-generate PROFILE.prof OUTPUT.cpp: the built-in kernels of a shipped profile (build
// step, run by meson as a custom target; the output is compiled into libpunchline).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "punchline/codegen.hpp"
#include "punchline/special.hpp"

#ifdef __linux__
#include <sys/personality.h>
#include <unistd.h>
#endif

namespace {

// GiNaC orders the operands of sums and products by hashes seeded with the addresses of their
// types' names, so with address-space randomisation the generated text (its term order, the
// numbering of temporaries, the last bits of the sums) changes from one run to the next. Run
// once more with randomisation off, so that a build gives the same kernels every time with the
// same libraries. Where the kernel refuses (a sandbox), the kernels are as correct, only not
// reproducible.
void without_address_randomisation(char** argv) {
#ifdef __linux__
    const int current = personality(0xffffffff);
    if (current == -1 || (current & ADDR_NO_RANDOMIZE)) return;
    if (personality(static_cast<unsigned long>(current) | ADDR_NO_RANDOMIZE) == -1) return;
    execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
#else
    (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: punchline-generate PROFILE.prof OUTPUT.cpp\n";
        return 2;
    }
    without_address_randomisation(argv);
    try {
        punchline::register_special_functions();
        const punchline::Profile p = punchline::load_profile(argv[1]);
        punchline::Derivation d(p, {});
        const std::string source =
            punchline::generate_builtin_kernels(d, std::filesystem::path(argv[1]).filename().string());
        const std::string tmp = std::string(argv[2]) + ".tmp";
        std::ofstream(tmp) << source;
        std::filesystem::rename(tmp, argv[2]);
    } catch (const std::exception& e) {
        std::cerr << "punchline-generate: " << argv[1] << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}
