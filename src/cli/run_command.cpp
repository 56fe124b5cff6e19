// `punchline run SCENE [-o DIR]`: a load history and its outputs, into a folder with a manifest.
#include <iostream>

#include "commands.hpp"
#include "punchline/number_format.hpp"
#include "punchline/scene.hpp"

namespace punchline::cli {

namespace {

struct Options {
    std::string scene, out;
    bool force = false;
};

int run(const Options& o) {
    const Scene s = load_scene(o.scene);
    const std::string out = o.out.empty() ? scene_output_folder(o.scene, ".out") : o.out;
    const RunReport r = run_scene(s, out, o.force);
    for (const std::string& w : r.warnings) std::cerr << "punchline: warning: " << w << "\n";
    std::cout << "wrote " << r.files.size() << " files to " << out << "/\n";
    for (const StepState& st : r.steps) {
        const char* kind = st.kind == LoadStep::Kind::normal       ? " normal:     "
                           : st.kind == LoadStep::Kind::tangential ? " tangential: "
                                                                   : ":            ";
        std::cout << "  step " << st.number << kind << "a = " << short_number(st.a) << ", P = " << short_number(st.P);
        if (st.astar) std::cout << ", a* = " << short_number(*st.astar) << ", Q = " << short_number(*st.Q);
        if (st.kind == LoadStep::Kind::general) {
            std::cout << ", Q = " << short_number(*st.Q);
            // the stick zone's width, and the direction of the slip outside it
            if (st.slip)
                std::cout << ", slip " << (st.slip->sign > 0 ? "+" : "-") << " outside the stick width "
                          << short_number(st.slip->width);
            else std::cout << ", all stick";
        }
        std::cout << "\n";
    }
    std::cout << "  closed forms: ";
    for (size_t i = 0; i < r.needed.size(); ++i) std::cout << (i ? ", " : "") << r.needed[i];
    std::cout << "\n";
    return 0;
}

}  // namespace

std::function<int()> add_run(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c =
        app.add_subcommand("run", "Run a scene: load history and outputs, written to a folder with manifest.json");
    c->footer("Example:\n  punchline run profiles/jaeger2002_fem.scene -o fem.out");
    c->add_option("scene", o->scene, "Scene file (.scene, TOML)")->required();
    c->add_option("-o,--output", o->out,
                  "Output folder (default: SCENE_NAME.out in the current folder). An existing folder is replaced "
                  "only when it is a previous punchline output holding nothing else");
    c->add_flag("--force", o->force, "Replace an existing output folder that punchline did not write");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
