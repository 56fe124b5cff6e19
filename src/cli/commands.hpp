// The punchline subcommands. Each registers its options on the CLI11 app and runs.
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <cstdlib>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "punchline/evaluation.hpp"
#include "punchline/profile.hpp"

namespace punchline::cli {

// One item of a point list: as given (echoed in the input columns), and its exact value(s).
struct Item {
    std::string text;
    std::vector<GiNaC::numeric> values;
};
// Items of a list such as --at: numbers and LO:HI:N ranges, or with `pairs` x:z pairs and one grid
// X1:X2:NX,Z1:Z2:NZ (z outer, x inner: rows of constant z). Throws UsageError naming `option`.
std::vector<Item> parse_items(const std::string& list, bool pairs, const std::string& option);

// What `eval` evaluates: a field of a profile at points, with --set values.
struct EvalRequest : EvalSettings {
    std::string file, at;  // the profile, and --at as typed
    std::vector<std::string> sets;
    std::string memory;  // --memory as typed: a load history's state of friction, "" none
    int step = 0;        // --step K: `file` is a scene, evaluated at the end of its K-th step (0: a profile)
};
// eval's CSV. `ready` runs once the request is checked and the profile read, before any work
// (where an output's destination is checked). `contact`, if given: set to where the contact lies
// at the request's a (x0, x0 + a), from the same evaluation.
std::string evaluate_csv(const EvalRequest& request, const std::function<void(const Profile&)>& ready = {},
                         std::pair<double, double>* contact = nullptr);

// Each returns the process exit status; errors propagate as exceptions mapped by report_error.
// The check of every --digits: an integer from 1 to max_digits, said as the library says it (-1 is
// the default's mark inside, never a value a user may give).
inline CLI::Validator digits_check() {
    return CLI::Validator(
        [](std::string& v) {
            char* end = nullptr;
            const long d = std::strtol(v.c_str(), &end, 10);
            const bool ok = !v.empty() && end && *end == '\0' && d >= 1 && d <= max_digits;
            return ok ? std::string() : "must be between 1 and " + std::to_string(max_digits) + ", not " + v;
        },
        "1.." + std::to_string(max_digits));
}

std::function<int()> add_derive(CLI::App& app);
std::function<int()> add_eval(CLI::App& app);
std::function<int()> add_run(CLI::App& app);
std::function<int()> add_check(CLI::App& app);
std::function<int()> add_export(CLI::App& app);
std::function<int()> add_plot(CLI::App& app);
std::function<int()> add_table(CLI::App& app);
std::function<int()> add_sweep(CLI::App& app);

// Prints what a user needs of an error on stderr and returns its exit status (main.cpp's header).
int report_error(const std::exception_ptr& error);

// The command line as typed (shell-quoted where needed), for the records outputs keep of it.
std::string& command_line();

}  // namespace punchline::cli
