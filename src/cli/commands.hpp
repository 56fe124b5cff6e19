// The punchline subcommands. Each registers its options on the CLI11 app and runs.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "punchline/exact_backend.hpp"
#include "punchline/profile.hpp"

namespace punchline::cli {

// --set NAME=VALUE, checked against the profile's parameters (and `a`). Throws UsageError.
// `extra`: names the command accepts besides the profile's parameters and a.
ValueMap parse_sets(const Profile& p, const std::vector<std::string>& sets, const std::set<std::string>& extra = {});

// Each returns the process exit status; errors propagate as exceptions mapped in main.
std::function<int()> add_derive(CLI::App& app);
std::function<int()> add_eval(CLI::App& app);
std::function<int()> add_run(CLI::App& app);
std::function<int()> add_check(CLI::App& app);
std::function<int()> add_export(CLI::App& app);

}  // namespace punchline::cli
