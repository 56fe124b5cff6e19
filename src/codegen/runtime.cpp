// Double-precision runtime of generated kernels: the special functions the closed forms use
// (runtime/cauchy_double.hpp, runtime/hyp2f1_arb.hpp), exported with C linkage so that kernels
// compiled at run time (dlopen) resolve them in the running process.
#include "runtime/cauchy_double.hpp"
#include "runtime/hyp2f1_arb.hpp"

namespace rt = punchline_runtime;

extern "C" {

void pl_rt_cauchy(const double* q, int n, double b, double a, double zr, double zi, double* out) {
    const rt::cplx r = rt::cauchy(q, n, b, a, {zr, zi});
    out[0] = r.real();
    out[1] = r.imag();
}

void pl_rt_dcauchy(const double* q, int n, double b, double a, double zr, double zi, double* out) {
    const rt::cplx r = rt::dcauchy(q, n, b, a, {zr, zi});
    out[0] = r.real();
    out[1] = r.imag();
}

double pl_rt_cauchy_pv(const double* q, int n, double b, double a, double x) { return rt::cauchy_pv(q, n, b, a, x); }

void pl_rt_hyp2f1(double ar, double ai, double br, double bi, double cr, double ci, double zr, double zi, double* out) {
    const rt::cplx r = rt::hyp2f1({ar, ai}, {br, bi}, {cr, ci}, {zr, zi});
    out[0] = r.real();
    out[1] = r.imag();
}

}  // extern "C"
