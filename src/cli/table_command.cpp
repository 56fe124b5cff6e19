// `punchline table SCENE [-o DIR]`: reference values at fixed points for every step (scene.hpp).
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "punchline/fields.hpp"
#include "punchline/number_format.hpp"
#include "punchline/scene.hpp"

namespace punchline::cli {

namespace {

struct Options {
    std::string scene, out, x, points, steps;
    std::optional<int> digits;  // not given: the scene's [table] digits, else 20
    bool force = false;
};

// The scene's [table] with the command line's choices on top.
TableRequest request(const Options& o, const Scene& s) {
    TableRequest q = s.table.value_or(TableRequest{});
    if (o.digits) {
        if (*o.digits < 1 || *o.digits > max_digits)
            throw UsageError("--digits must be between 1 and " + std::to_string(max_digits));
        q.digits = *o.digits;
    }
    if (!o.x.empty()) {
        q.x.clear();
        for (const Item& it : parse_items(o.x, false, "--x")) q.x.push_back(it.values[0]);
    }
    if (!o.points.empty()) {
        q.body.clear();
        for (const Item& it : parse_items(o.points, true, "--points")) {
            if (!it.values[1].is_negative())
                throw UsageError("bad --points item '" + it.text + "': z must be < 0 (the body is z < 0)");
            q.body.push_back({it.values[0], it.values[1]});
        }
    }
    if (!o.steps.empty()) {
        q.steps.clear();
        for (const Item& it : parse_items(o.steps, false, "--steps")) {
            const GiNaC::numeric& k = it.values[0];
            if (!k.is_pos_integer() || k > static_cast<long>(s.steps.size()))
                throw UsageError("bad --steps item '" + it.text + "': the load history has steps 1.." +
                                 std::to_string(s.steps.size()));
            q.steps.push_back(static_cast<int>(k.to_long()));
        }
    }
    if (q.x.size() + q.body.size() > max_table_points)
        throw UsageError("a table of at most " + std::to_string(max_table_points) + " points");
    return q;
}

int run(const Options& o) {
    const Scene s = load_scene(o.scene);
    const TableRequest q = request(o, s);
    const std::string out = o.out.empty() ? scene_output_folder(o.scene, ".table") : o.out;
    const TableReport r = write_reference_table(s, q, out, o.force, command_line());
    for (const std::string& w : r.warnings) std::cerr << "punchline: warning: " << w << "\n";
    std::cout << "wrote " << r.files.size() << " files to " << out << "/: " << r.values << " values with " << r.digits
              << " digits, each confirmed with " << r.check_digits;
    if (r.rechecked) std::cout << " (" << r.rechecked << " settled only with up to " << r.settled_digits << ")";
    std::cout << "\n";
    return 0;
}

}  // namespace

std::function<int()> add_table(CLI::App& app) {
    auto o = std::make_shared<Options>();
    CLI::App* c = app.add_subcommand(
        "table",
        "Reference table of a scene: pressure, traction and stresses at fixed points of each step, with "
        "every digit checked (exact backend)");
    c->footer(
        "The points come from the scene's [table] (x, line, points, grid, steps, digits); options replace them.\n"
        "Without points: 11 across the largest contact and 9 below it.\n"
        "Example:\n  punchline table profiles/jaeger2002_fem.scene --digits 25 -o fem.table");
    c->add_option("scene", o->scene, "Scene file (.scene, TOML)")->required();
    c->add_option("-o,--output", o->out,
                  "Output folder (default: SCENE_NAME.table in the current folder). An existing folder is replaced "
                  "only when it is a previous punchline output holding nothing else");
    c->add_option("--digits", o->digits, "Significant digits of every value (default: [table] digits, else 20)")
        ->check(digits_check());
    c->add_option("--x", o->x, "Surface points: x values or LO:HI:N ranges, comma-separated (use --x=LIST for '-')");
    c->add_option("--points", o->points, "Points in the body: x:z pairs, or a grid X1:X2:NX,Z1:Z2:NZ; z < 0");
    c->add_option("--steps", o->steps, "Steps of the load history, comma-separated (default: every step)");
    c->add_flag("--force", o->force, "Replace an existing output folder that punchline did not write");
    return [o, c]() { return c->parsed() ? run(*o) : -1; };
}

}  // namespace punchline::cli
