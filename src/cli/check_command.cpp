// `punchline check FILE --at LIST`: is the derived solution a contact solution at these a?
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "punchline/admissibility.hpp"

namespace punchline::cli {

namespace {

struct Options {
    std::string file, at;
    std::vector<std::string> sets;
    int samples = 32;
};

int run(const Options& o) {
    const Profile p = load_profile(o.file);
    const ValueMap values = parse_sets(p, o.sets);
    std::vector<GiNaC::numeric> lengths;
    std::stringstream ss(o.at);
    for (std::string tok; std::getline(ss, tok, ',');) {
        const auto v = parse_exact_number(tok);
        if (!v || !v->is_positive()) throw UsageError("bad --at item '" + tok + "': a contact length > 0");
        lengths.push_back(*v);
    }
    if (lengths.empty()) throw UsageError("--at needs at least one contact length");
    const std::vector<AdmissibilityReport> reports = check_lengths(p, values, lengths, o.samples);
    for (size_t i = 0; i < lengths.size(); ++i)
        std::cout << "a = " << lengths[i].to_double() << ": admissible (" << reports[i].summary() << ")\n";
    return 0;
}

}  // namespace

std::function<int()> add_check(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c =
        app.add_subcommand("check", "Check that a profile's solution is a contact solution at given contact lengths");
    c->footer("Example:\n  punchline check profiles/flat_rounded.prof --at 10.4,11.6,12.4");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--set", o->sets, "Override a parameter: NAME=VALUE (repeatable)");
    c->add_option("--at", o->at, "Comma-separated contact lengths a")->required();
    c->add_option("--samples", o->samples, "Sample points per check (default 32)")->check(CLI::Range(4, 100000));
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
