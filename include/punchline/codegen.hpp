// Code generation (issue: generated numeric code): C++ kernels from a Derivation's gated sums,
// with common-subexpression elimination, compiled at run time into a content-hashed cache and
// loaded with dlopen. Identifiers in the generated code come from the generator only.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "punchline/derivation.hpp"

namespace punchline {

constexpr const char* generator_version = "punchline-kernels-9";

// Re-executes the program (argv as given to main) with address-space randomisation off, once,
// before any output: GiNaC's term order follows libginac's load address, and text meant to be
// kept (generated kernels, `derive`, `export`) should be the same bytes on every run. Linux;
// a no-op elsewhere or where refused.
void rerun_with_stable_term_order(char** argv);

// The fields every kernel library can hold (built-in libraries hold all of them).
extern const std::vector<FieldKind> kernel_fields;

// C++ source defining, with C linkage, for each field asked for:
//   double pl_force(const double* P, double a)          double pl_dforce(const double* P, double s)
//   double pl_pressure(const double* P, double a, double x)   (local coordinate, 0 < x < a)
//   double pl_gap(const double* P, double a, double x)        (the profile, up to a constant)
//   void pl_potential(const double* P, double a, double wr, double wi, double* out)   (local w)
//   void pl_dpotential(...), double pl_edge_left/right(const double* P, double a),
//   double pl_frame_x0(const double* P, double a)
// P holds the profile's parameters in declaration order. Throws std::invalid_argument for an
// expression with no C++ form (e.g. a derivative GiNaC cannot close).
std::string generate_kernels(Derivation& d, const std::vector<FieldKind>& fields);

// What identifies a profile's kernels apart from the fields: the profile text and the parameters
// fixed in its closed forms (a power law's exponent).
std::string kernel_profile_key(const Derivation& d);

// Kernels compiled into libpunchline for the shipped profiles: generated at build time by
// `punchline-generate` (tools/generate_kernels.cpp), each with every field, registered at load.
struct BuiltinKernels {
    std::string profile;                   // file name, for messages
    std::map<std::string, void*> symbols;  // pl_force, pl_pressure, ...
};
void register_builtin_kernels(const std::string& profile_key, BuiltinKernels kernels);
const BuiltinKernels* find_builtin_kernels(const std::string& profile_key);  // nullptr if none
std::vector<std::string> builtin_kernel_profiles();

// The C++ source of one shipped profile's built-in kernels (every field). Throws like
// generate_kernels.
std::string generate_builtin_kernels(Derivation& d, const std::string& profile_name);

// One compiled kernel library: built into libpunchline, or compiled at run time into the cache.
class KernelLibrary {
public:
    explicit KernelLibrary(const BuiltinKernels& builtin) : builtin_(&builtin) {}
    // `key`: what determines the kernels (profile text, parameters fixed in the closed forms, the
    // fields); the generator version, compiler and flags are added here. `generate` is called only
    // on a cache miss.
    KernelLibrary(const std::string& key, const std::function<std::string()>& generate);
    ~KernelLibrary();
    KernelLibrary(const KernelLibrary&) = delete;
    KernelLibrary& operator=(const KernelLibrary&) = delete;

    void* symbol(const char* name) const;  // nullptr if absent
    bool from_cache() const { return from_cache_; }
    bool builtin() const { return builtin_ != nullptr; }
    const std::string& path() const { return path_; }

    // $PUNCHLINE_CACHE, else $XDG_CACHE_HOME/punchline, else ~/.cache/punchline
    static std::string cache_dir();
    // $PUNCHLINE_CXX, else c++
    static std::string compiler();

private:
    const BuiltinKernels* builtin_ = nullptr;
    void* handle_ = nullptr;
    bool from_cache_ = false;
    std::string path_;
};

// Closed-form export as code (`punchline export --to cpp|python`). `values`: the defaults written
// into the code (profile defaults and --set overrides). Throws UsageError for a profile with a
// 'solve' unknown or a namespace that is not a plain identifier.
std::string export_cpp_header(Derivation& d, const std::map<std::string, GiNaC::numeric>& values,
                              const std::vector<FieldKind>& fields, const std::string& name_space);
std::string export_python_module(Derivation& d, const std::map<std::string, GiNaC::numeric>& values,
                                 const std::vector<FieldKind>& fields);
bool valid_code_namespace(const std::string& name);

}  // namespace punchline
