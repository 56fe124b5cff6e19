// punchline-generate: the kernel generator, in a process of its own (GiNaC's term order follows
// symbol serials and libginac's load address, so generated text is reproducible only from a fresh
// process without address randomisation).
//   punchline-generate PROFILE.prof OUTPUT.cpp       built-in kernels of a shipped profile (a build
//                                                    step: meson compiles the output into libpunchline)
//   punchline-generate --request REQUEST OUTPUT.cpp  run-time kernels of a KernelRequest (codegen.hpp),
//                                                    run by the kernel cache on a miss
//   punchline-generate --text REQUEST OUTPUT         derive's or an export's text of a TextRequest
//                                                    (codegen.hpp), run by kept_text()
// Exit status 4 (the message alone on stderr): the profile is not admissible at the request's
// parameters; for --text also 2 (a usage error) and 3 (FILE:LINE:COL: message); 1: any other failure.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/special.hpp"

namespace {

// The output renamed into place whole; a failed write (a full disk) leaves no temporary behind.
void write_whole(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    std::ofstream out(tmp, std::ios::binary);
    if (out) out << text;
    if (out) out.flush();
    if (!out) {
        const std::string why = std::strerror(errno);
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot write " + tmp + ": " + why);
    }
    out.close();
    std::filesystem::rename(tmp, path);
}

std::string read(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

int main(int argc, char** argv) {
    const bool request = argc == 4 && std::strcmp(argv[1], "--request") == 0;
    const bool text = argc == 4 && std::strcmp(argv[1], "--text") == 0;
    if (argc != 3 && !request && !text) {
        std::cerr << "usage: punchline-generate PROFILE.prof OUTPUT.cpp\n"
                     "       punchline-generate --request REQUEST OUTPUT.cpp\n"
                     "       punchline-generate --text REQUEST OUTPUT\n";
        return 2;
    }
    punchline::rerun_with_stable_term_order(argv);  // the same text from every run
    const std::string input = argv[request || text ? 2 : 1], output = argv[request || text ? 3 : 2];
    try {
        punchline::register_special_functions();
        if (text) {
            try {
                write_whole(output, punchline::produce_text(punchline::TextRequest::parse(read(input))));
            } catch (const punchline::ProfileError& e) {  // the caller rethrows each as it was
                std::cerr << e.what() << "\n";
                return 3;
            } catch (const punchline::UsageError& e) {
                std::cerr << e.what() << "\n";
                return 2;
            }
        } else if (request) {
            write_whole(output, punchline::generate_requested_kernels(punchline::KernelRequest::parse(read(input))));
        } else {
            const punchline::Profile p = punchline::load_profile(input);
            punchline::Derivation d(p, {});
            write_whole(output,
                        punchline::generate_builtin_kernels(d, std::filesystem::path(input).filename().string()));
        }
    } catch (const punchline::AdmissibilityError& e) {
        // the profile is no contact solution at the parameters asked for: the caller reports it
        // as its own (exit status 4, the message alone)
        std::cerr << e.what() << "\n";
        return 4;
    } catch (const std::exception& e) {
        std::cerr << "punchline-generate: " << input << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}
