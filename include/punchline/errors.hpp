// Errors a user can cause, each mapped by the CLI to its own exit status.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace punchline {

// Where in a profile file something was written (1-based line and column).
struct SourceLocation {
    std::string file;
    int line = 1;
    int column = 1;
};

// A bad profile file: the message is printed as "FILE:LINE:COL: message" (exit status 3).
class ProfileError : public std::runtime_error {
public:
    ProfileError(SourceLocation where, const std::string& message)
        : std::runtime_error(where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) + ": " +
                             message),
          where_(std::move(where)),
          message_(message) {}
    const SourceLocation& where() const { return where_; }
    const std::string& message() const { return message_; }

private:
    SourceLocation where_;
    std::string message_;
};

// A bad command line or request, e.g. an unknown --set name (exit status 2).
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A profile that is well formed but not a contact solution for the request: negative flat-punch
// density, a limit condition without a root, a non-physical parameter value (exit status 4).
class AdmissibilityError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A file or folder could not be read or written: an output or the kernel cache (a full disk, a
// folder without write permission), an input the system will not let us read (exit status 5).
// The message names the path and the system's reason.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A std::filesystem error that reached the caller (a name too long, a folder that cannot be
// entered) as a user reads it: the path and the system's reason, without the library's internals.
// The CLI and the Python module report it as an OutputError (exit status 5).
inline std::string filesystem_message(const std::filesystem::filesystem_error& e) {
    std::string where = e.path1().empty() ? std::string() : "'" + e.path1().string() + "'";
    if (!e.path2().empty()) where += " and '" + e.path2().string() + "'";
    return "cannot use " + (where.empty() ? std::string("a file") : where) + ": " + e.code().message();
}

// Generating or compiling run-time kernels failed or timed out (exit status 6). Without an
// explicit `--backend compiled` the CLI falls back to the exact backend with a warning instead.
class CompileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Not an error: a field that is infinite at the point asked for (a square edge): thrown by the exact back end
// with the sign of the infinity (a plain GiNaC::pole_error means +inf).
class InfiniteValue : public std::domain_error {
public:
    explicit InfiniteValue(int sign) : std::domain_error(sign > 0 ? "inf" : "-inf"), sign_(sign) {}
    int sign() const { return sign_; }

private:
    int sign_;
};

// A request stopped before its end because its caller asked (Ctrl-C in Python): it returns nothing.
class Interrupted : public std::runtime_error {
public:
    Interrupted() : std::runtime_error("interrupted") {}
};
// Asks the running request to stop (thread-safe; `false` clears the request). Long loops call
// check_interrupt() between points, which then throws Interrupted.
void request_interrupt(bool stop = true);
void check_interrupt();

// Warnings a user should see (a fallback taken, an approximation made): printed to stderr as
// "punchline: warning: ..." unless a program installs its own handler.
void warn(const std::string& message);
void set_warning_handler(void (*handler)(const std::string&));

// The allowed name closest to a misspelt one ("" if none is close), for "did you mean".
std::string nearest_name(const std::string& name, const std::vector<std::string>& allowed);

}  // namespace punchline
