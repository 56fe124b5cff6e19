// punchline-generate PROFILE.prof OUTPUT.cpp: the built-in kernels of a shipped profile (build
// step, run by meson as a custom target; the output is compiled into libpunchline).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "punchline/codegen.hpp"
#include "punchline/special.hpp"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: punchline-generate PROFILE.prof OUTPUT.cpp\n";
        return 2;
    }
    punchline::rerun_with_stable_term_order(argv);  // reproducible kernels from every build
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
