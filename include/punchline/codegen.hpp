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

constexpr const char* generator_version = "punchline-kernels-19";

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

// What a run-time kernel library is generated from, as a plain record. The generation runs in a
// child process of its own (`punchline-generate --request`, without address randomisation), so
// that its text, and so the last bits of every value, do not depend on which process filled the
// cache nor on what that process derived before (GiNaC's term order follows symbol serials and
// libginac's load address).
struct KernelRequest {
    std::string profile_text;
    std::vector<std::string> parameters;              // declaration order (a scene may add A)
    std::map<std::string, GiNaC::numeric> fixed;      // structural parameters (exponents), exact
    std::vector<FieldKind> fields;
    std::string text() const;                         // the record as text: also the cache key
    static KernelRequest parse(const std::string& text);  // throws std::invalid_argument
};
KernelRequest kernel_request(const Derivation& d, const std::vector<FieldKind>& fields);
// The child's side: the profile rebuilt from the record, derived, and its kernels' source.
std::string generate_requested_kernels(const KernelRequest& r);

// Kernels compiled into libpunchline for the shipped profiles: generated at build time by
// `punchline-generate` (tools/generate_kernels.cpp), each with every field, registered at load.
struct BuiltinKernels {
    std::string profile;                   // file name, for messages
    std::map<std::string, void*> symbols;  // pl_force, pl_pressure, ...
    long lanes = 1;                        // the block kernels' SIMD lanes: the widest registered wins
};
// A SIMD instruction set beyond the baseline (meson.build's simd_isas): its name and compiler flags.
struct SimdIsa {
    std::string name;  // "" for the baseline
    std::vector<std::string> flags;
};
// The widest set this processor has (AVX-512, then AVX2 with FMA), or the baseline; $PUNCHLINE_ISA
// names a narrower limit (`baseline`, `avx2`). The run-time kernels are compiled with its flags,
// and the built-in kernels come from the module compiled for it (punchline-kernels-NAME beside
// libpunchline, or in its punchline/ folder), when present.
SimdIsa simd_isa();
std::vector<std::string> simd_flags();  // simd_isa().flags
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
    // Found in the cache by the request, the generator version, compiler and flags; on a miss
    // generated by the child process `punchline-generate` (its source kept in the cache as
    // kernels-KEY.cpp) and compiled, each child stopped after
    // $PUNCHLINE_COMPILE_TIMEOUT seconds (default 600). A cache folder that cannot be written is
    // replaced by a temporary one for this process, with a warning. Throws CompileError.
    explicit KernelLibrary(const KernelRequest& request);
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
    // $PUNCHLINE_GENERATOR, else punchline-generate next to libpunchline (a build tree), else
    // the installed one (libexecdir)
    static std::string generator();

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
