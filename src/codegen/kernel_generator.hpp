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

// pl_frame_x0 and one pl_<field> function per field, each declared with `linkage` (extern "C" or
// inline). Expects `cplx`, `ipow` and the rt_* wrappers to be defined before it.
std::string kernel_functions(Derivation& d, const std::vector<FieldKind>& fields, const std::string& linkage);

// Block kernels: one call evaluates a field at n points of one contact length, with every
// subexpression free of the point computed once, in real arithmetic where the field allows:
//   void pl_pressure_block(const double* P, double a, const double* x, double* out, long n)
//   (pl_gap_block alike; pl_dforce_block(P, s, out, n); pl_potential_block(P, a, wr, wi, out, n)
//   with out[2i], out[2i+1] the real and imaginary parts; pl_potentials_block both potentials,
//   out[4i .. 4i+3]). A real block writes NaN where a real
//   function left its domain: the caller takes the point kernel (complex arithmetic) there.
struct BlockKernel {
    std::vector<FieldKind> fields;  // one output per field, in this order
    const char* name;
    bool with_a;          // takes the contact length
    const char* point;    // the local that varies over the block: X_, S_ or W_
    bool complex_result;  // two doubles per point
};
const std::vector<BlockKernel>& block_kernels();
// The block kernels of `fields`, and with p'(s) those of p'(start + sigma) per growth start j:
//   void pl_dforce_from_start<j>_block(const double* P, const double* sigma, double* out, long n)
std::string from_start_block_name(size_t j);
std::string block_functions(Derivation& d, const std::vector<FieldKind>& fields, const std::string& linkage);

// `double name(const double* P, double a)` evaluating the real part of e (parameters, a, the unknown).
std::string scalar_kernel(Derivation& d, const std::string& name, const GiNaC::ex& e, const std::string& linkage);

// `cplx`, `ipow` and the rt_* wrappers over punchline_runtime (runtime/*.hpp, which must be
// included or pasted before), for kernels that carry their runtime: exported headers, built-ins.
std::string cpp_runtime_wrappers(bool hyp2f1);

}  // namespace punchline
