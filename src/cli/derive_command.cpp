// `punchline derive FILE`: every derived closed form, printed readably (GiNaC's default printer).
#include <iostream>

#include "commands.hpp"
#include "punchline/codegen.hpp"
#include "punchline/derivation.hpp"

namespace punchline::cli {

using namespace GiNaC;

namespace {

struct Options {
    std::string file;
    std::vector<std::string> sets;
};

int run(const Options& o) {
    const Profile p = load_profile(o.file);
    TextRequest r;
    r.sets = o.sets, r.file = o.file, r.profile_text = p.text;
    std::cout << kept_text(r);  // the same bytes on every run, and as Python's derive() has them
    return 0;
}

}  // namespace

std::function<int()> add_derive(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand("derive", "Derive and print the closed forms of a profile");
    c->footer("Example:\n  punchline derive profiles/flat_rounded.prof");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--set", o->sets, "Override a parameter: NAME=VALUE (repeatable)");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
