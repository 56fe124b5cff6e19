// Internal to src/codegen: the kernel function text shared by run-time kernels and exported headers.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "punchline/derivation.hpp"

namespace punchline {

// The generator's identifiers for the free symbols: P0.. (parameters in declaration order), A_, S_,
// X_, W_ (contact length, flat-punch width, real and complex point in the local frame).
std::map<GiNaC::ex, std::string, GiNaC::ex_is_less> kernel_symbol_names(Derivation& d);

// The kernels a library holds, one row each in kernel_table(): the generator prints the rows the
// fields ask for, the built-in registrar registers their symbols, the compiled backend loads them by
// kernel_name, and exported headers carry the same functions inline. Adding a kernel is a row here
// and its closed form in kernel_terms (kernel_generator.cpp).
enum class Kernel {
    // point kernels: one value per call
    frame_x0,  // double pl_frame_x0(P, a): the left edge in the punch frame
    residual,  // a 'solve' profile: K_left - K_right at a, the unknown's interval, and the partial
    solve_lo,  // derivatives of the implicit p'(s) = P_a - P_u R_a / R_u
    solve_hi,
    force_du,
    residual_da,
    residual_du,
    force,              // double pl_force(P, a)
    dforce,             // double pl_dforce(P, s)
    dforce_from_start,  // double pl_dforce_from_start<j>(P, sigma): p'(start_j + sigma) in sigma itself
    dforce_start,       // double pl_dforce_start<j>(P, a): the width start_j where a term switches on
    edge_left,          // double pl_edge_left(P, a), pl_edge_right
    edge_right,
    pressure,    // double pl_pressure(P, a, x), local coordinate 0 < x < a
    gap,         // double pl_gap(P, a, x): the profile, up to a constant
    potential,   // void pl_potential(P, a, wr, wi, out): out[0], out[1] at the local w
    dpotential,  // void pl_dpotential(...)
    // block kernels: one call evaluates n points of one contact length, every subexpression free of
    // the point computed once, in real arithmetic where the field allows (a real block writes NaN
    // where a real function left its domain: the caller takes the point kernel there)
    dforce_block,             // void pl_dforce_block(P, s, out, n)
    dforce_from_start_block,  // void pl_dforce_from_start<j>_block(P, sigma, out, n)
    pressure_block,           // void pl_pressure_block(P, a, x, out, n)
    gap_block,                // void pl_gap_block(P, a, x, out, n)
    potential_block,          // void pl_potential_block(P, a, wr, wi, out, n): out[2i], out[2i+1]
    dpotential_block,
    potentials_block,  // both potentials, out[4i .. 4i+3]: what they share computed once (the stresses)
};

struct KernelSpec {
    Kernel kernel;
    const char* name;               // its symbol; '#' stands for the growth start's number j
    std::vector<FieldKind> fields;  // the fields it evaluates (one output each) or needs; none: every library
    const char* point;              // the local that varies (X_, S_, G_, W_), nullptr for a function of a
    bool per_start = false;         // one kernel per growth start (Derivation::dforce_from_start)
    bool solve = false;             // only for a profile with a 'solve' unknown
    bool block = false;
};
const std::vector<KernelSpec>& kernel_table();
std::string kernel_name(Kernel k, size_t start = 0);
// The symbols of the kernels generated for `fields`, in the order they are printed.
std::vector<std::string> kernel_symbols(Derivation& d, const std::vector<FieldKind>& fields);

// The point kernels of `fields` (and pl_frame_x0, and a 'solve' profile's), each declared with
// `linkage` (extern "C", static or inline). Expects `cplx`, `ipow` and the rt_* wrappers to be
// defined before it.
std::string kernel_functions(Derivation& d, const std::vector<FieldKind>& fields, const std::string& linkage);
// The block kernels of `fields`, and with p'(s) those of p'(start + sigma) per growth start j.
std::string block_functions(Derivation& d, const std::vector<FieldKind>& fields, const std::string& linkage);

// `double name(const double* P, double a)` evaluating the real part of e (parameters, a, the unknown).
std::string scalar_kernel(Derivation& d, const std::string& name, const GiNaC::ex& e, const std::string& linkage);

// The runtime's loops around the block kernels (runtime/simd_double.hpp's shift_outside, any_nan,
// coulomb_difference and chebyshev_series) as entry points of a kernel module, compiled at its SIMD set: their
// names, and their definitions with `linkage`. Every module has them (they are not closed forms of
// a profile).
inline constexpr const char* shift_outside_entry = "pl_rt_shift_outside";
inline constexpr const char* any_nan_entry = "pl_rt_any_nan";
inline constexpr const char* coulomb_entry = "pl_rt_coulomb_difference";
inline constexpr const char* chebyshev_entry = "pl_rt_chebyshev_series";
const std::vector<std::string>& lane_entry_names();
std::string lane_entry_points(const std::string& linkage);

// What a run-time kernel library's source begins with: the runtime's text (so that block kernels
// inline the Cauchy integrals and the slope integrals) and the rt_* wrappers, 2F1 reached in
// libpunchline (Arb) through C linkage. Part of the compile cache's key.
std::string kernel_prelude();

// `cplx`, `ipow` and the rt_* wrappers over punchline_runtime (runtime/*.hpp, which must be
// included or pasted before), for kernels that carry their runtime: exported headers, built-ins.
std::string cpp_runtime_wrappers(bool hyp2f1);

}  // namespace punchline
