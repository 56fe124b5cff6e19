// Gauss 2F1 in double precision through Arb (FLINT): evaluated at 128 bits, doubled up to three
// times until the ball is accurate to 60 bits, then rounded. Compiled into libpunchline
// (runtime.cpp) and copied into exported C++ headers whose closed forms use 2F1 (those link
// -lflint-arb -lflint, or -lflint alone from FLINT 3 on).
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_HYP2F1_ARB
#define PUNCHLINE_RUNTIME_HYP2F1_ARB

#include <acb_hypgeom.h>

#include <complex>

namespace punchline_runtime {

// FLINT and Arb keep caches per thread (constants at the precisions asked for), which only
// flint_cleanup() on that thread frees: a thread that evaluates 2F1 frees them when it ends (the
// threads a nested parallel call starts come and go; LeakSanitizer found 33 KB lost with each).
struct FlintThreadCaches {
    ~FlintThreadCaches() { flint_cleanup(); }
};

inline std::complex<double> hyp2f1(std::complex<double> a, std::complex<double> b, std::complex<double> c,
                                   std::complex<double> z) {
    thread_local FlintThreadCaches caches;
    (void)caches;
    acb_t A, B, C, Z, R;
    acb_init(A);
    acb_init(B);
    acb_init(C);
    acb_init(Z);
    acb_init(R);
    acb_set_d_d(A, a.real(), a.imag());
    acb_set_d_d(B, b.real(), b.imag());
    acb_set_d_d(C, c.real(), c.imag());
    acb_set_d_d(Z, z.real(), z.imag());
    long prec = 128;
    for (int i = 0; i < 4; ++i, prec *= 2) {
        acb_hypgeom_2f1(R, A, B, C, Z, 0, prec);
        if (acb_rel_accuracy_bits(R) > 60) break;
    }
    const std::complex<double> r(arf_get_d(arb_midref(acb_realref(R)), ARF_RND_NEAR),
                                 arf_get_d(arb_midref(acb_imagref(R)), ARF_RND_NEAR));
    acb_clear(A);
    acb_clear(B);
    acb_clear(C);
    acb_clear(Z);
    acb_clear(R);
    return r;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_HYP2F1_ARB
