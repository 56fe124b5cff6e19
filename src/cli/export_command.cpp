// `punchline export FILE --to latex|cpp|python|json [--field F]... [-o OUT]`: the derived closed
// forms for papers (LaTeX align blocks), as code for other programs (a self-contained C++ header, a
// NumPy module; src/codegen/code_export.cpp) and as data (JSON with GiNaC's text form), written by
// export_closed_forms (src/codegen/closed_form_export.cpp).
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "punchline/codegen.hpp"
#include "punchline/output.hpp"

namespace punchline::cli {

namespace {

struct Options : ExportRequest {
    std::string file, out;
    std::vector<std::string> sets;
    bool force = false;
};

int run(const Options& o) {
    check_export(o);
    const Profile p = load_profile(o.file);
    (void)parse_sets(p, o.sets);     // the values checked before the output is made
    std::optional<OutputFile> file;  // checked before the derivation; written whole, then renamed
    if (!o.out.empty()) file.emplace(o.out, o.force, std::vector<std::string>{o.file});
    TextRequest r;
    r.kind = TextRequest::Kind::export_, r.exported = o, r.sets = o.sets, r.file = o.file, r.profile_text = p.text;
    const std::string out = kept_text(r);  // the same bytes on every run, and as Python's export() has them
    if (file) {
        file->write(out);
        file->commit();
    } else {
        std::cout << out;
    }
    return 0;
}

}  // namespace

std::function<int()> add_export(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c =
        app.add_subcommand("export", "Export the derived closed forms (LaTeX, C++ header, Python module or JSON)");
    c->footer("Example:\n  punchline export profiles/flat_rounded.prof --to python -o flat_rounded.py");
    c->add_option("file", o->file, "Profile file (.prof)")->required();
    c->add_option("--to", o->to, "latex | cpp | python | json")->required();
    c->add_flag("--standalone", o->standalone, "--to latex: a complete document (article, amsmath), not a fragment");
    c->add_option("--namespace", o->name_space, "C++ namespace of --to cpp (default punchline_export)");
    c->add_option("--field", o->fields,
                  "A field to export (repeatable; default all): a closed form (dforce, force, pressure, edge, "
                  "edge_left, edge_right, potential, dpotential), or traction, tforce, uz, ux, stress with the "
                  "closed forms they read (cpp and python carry the field itself)");
    c->add_option("--set", o->sets, "Override a parameter: NAME=VALUE (repeatable)");
    c->add_option("-o,--output", o->out,
                  "Output file (default: standard output). An existing file is replaced only when punchline wrote it");
    c->add_flag("--force", o->force, "Replace an existing output file that punchline did not write");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
