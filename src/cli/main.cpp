// punchline: exact solutions of plane elastic contact by superposition of flat punches.
// Exit status: 0 success, 2 usage error, 3 profile-file error, 4 profile not admissible, 5 a file
// or folder that cannot be read or written, 6 run-time kernels could not be generated or compiled,
// 1 internal.
#include <iostream>

#include "commands.hpp"
#include "punchline/codegen.hpp"
#include "punchline/errors.hpp"
#include "punchline/output.hpp"

namespace punchline::cli {

std::string& command_line() {
    static std::string line;
    return line;
}

int report_error(const std::exception_ptr& error) {
    try {
        std::rethrow_exception(error);
    } catch (const UsageError& e) {
        std::cerr << "punchline: " << e.what() << "\n";
        return 2;
    } catch (const ProfileError& e) {
        std::cerr << e.what() << "\n";
        return 3;
    } catch (const AdmissibilityError& e) {
        std::cerr << "punchline: not admissible: " << e.what() << "\n";
        return 4;
    } catch (const OutputError& e) {
        std::cerr << "punchline: " << e.what() << "\n";
        return 5;
    } catch (const CompileError& e) {
        std::cerr << "punchline: " << e.what() << "\n";
        return 6;
    } catch (const std::filesystem::filesystem_error& e) {  // a file system's refusal, not punchline's fault
        std::cerr << "punchline: " << filesystem_message(e) << "\n";
        return 5;
    } catch (const std::exception& e) {
        std::cerr << "punchline: internal error: " << e.what() << "\n";
        return 1;
    } catch (...) {
        std::cerr << "punchline: internal error: an exception of unknown type\n";
        return 1;
    }
}

namespace {

// argv as a shell reads it back: "punchline" and each argument, single-quoted where needed.
std::string quoted_command(int argc, char** argv) {
    std::string line = "punchline";
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool plain = !arg.empty() && arg.find_first_not_of(
                                               "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                               "0123456789_./=:,@%+-") == std::string::npos;
        std::string q = "'";
        for (const char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        line += " " + (plain ? arg : q + "'");
    }
    return line;
}

}  // namespace

}  // namespace punchline::cli

int main(int argc, char** argv) {
    using namespace punchline;
    cli::command_line() = cli::quoted_command(argc, argv);
    install_signal_cleanup();  // before any thread: a signal removes the temporaries of unfinished outputs
    CLI::App app{"punchline: exact plane contact solutions by superposition of flat punches"};
    app.set_version_flag("--version", std::string("punchline ") + PUNCHLINE_VERSION + " (" + generator_version + ")");
    app.require_subcommand(1);
    app.footer(
        "Each command's --help ends with an example. Exit status: 0 success, 2 usage error, 3 profile-file\n"
        "error, 4 not admissible, 5 a file not readable or writable, 6 kernels not compiled, 1 internal.");
    const auto derive = cli::add_derive(app);
    const auto eval = cli::add_eval(app);
    const auto run_scene = cli::add_run(app);
    const auto check = cli::add_check(app);
    const auto exporter = cli::add_export(app);
    const auto plot = cli::add_plot(app);
    const auto table = cli::add_table(app);
    const auto sweep = cli::add_sweep(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // a first word that is no command: say which it is nearest (CLI11 says only that one is needed)
        if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
            std::vector<std::string> names;
            for (const CLI::App* c : app.get_subcommands({})) names.push_back(c->get_name());
            std::string list;
            for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
            const std::string near = nearest_name(argv[1], names);
            std::cerr << "punchline: no command '" << argv[1] << "'"
                      << (near.empty() ? "" : " (did you mean '" + near + "'?)") << "; the commands are " << list
                      << "\n";
            return 2;
        }
        app.exit(e);
        return 2;
    }
    try {
        for (const auto& run : {derive, eval, run_scene, check, exporter, plot, table, sweep})
            if (const int rc = run(); rc >= 0) return rc;
        return 2;
    } catch (...) {
        return cli::report_error(std::current_exception());
    }
}
