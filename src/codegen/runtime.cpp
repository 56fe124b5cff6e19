// Double-precision runtime of generated kernels: 2F1 (runtime/hyp2f1_arb.hpp, Arb), exported with
// C linkage so that kernels compiled at run time (dlopen) resolve it in the running process. (The
// Cauchy integrals, runtime/cauchy_double.hpp, are standard C++: kernels carry their text.)
#include <complex>

#include "runtime/hyp2f1_arb.hpp"

namespace rt = punchline_runtime;

extern "C" {

void pl_rt_hyp2f1(double ar, double ai, double br, double bi, double cr, double ci, double zr, double zi, double* out) {
    const std::complex<double> r = rt::hyp2f1({ar, ai}, {br, bi}, {cr, ci}, {zr, zi});
    out[0] = r.real();
    out[1] = r.imag();
}

}  // extern "C"
