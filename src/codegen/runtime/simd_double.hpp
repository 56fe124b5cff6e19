// SIMD lanes for the real block kernels: `vreal` is xsimd's batch of doubles for the instruction
// set the code is compiled for (8 lanes with AVX-512, 4 with AVX2, 2 with SSE2), or a plain
// double where xsimd is not available or PUNCHLINE_NO_SIMD is defined. The block kernels are
// written once against the functions below (namespace punchline_runtime::vm), which take either
// a double or a vreal, so the same printed code serves every lane count and the scalar case.
// Why xsimd: header-only (exported headers stay self-contained where it is installed, and fall
// back to scalar code where not), Debian-packaged, and its elementary functions (from Boost.SIMD,
// fdlibm's algorithms) keep within an ulp or two of glibc's; the differential tests hold the block
// kernels to the point kernels and both to the exact backend.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_SIMD
#define PUNCHLINE_RUNTIME_SIMD

#include <cmath>

#if !defined(PUNCHLINE_NO_SIMD) && defined(__has_include)
#if __has_include(<xsimd/xsimd.hpp>)
#include <xsimd/xsimd.hpp>
#define PUNCHLINE_SIMD 1
#endif
#endif

namespace punchline_runtime {

#ifdef PUNCHLINE_SIMD
using vreal = xsimd::batch<double>;
constexpr long lanes = long(vreal::size);
#else
using vreal = double;
constexpr long lanes = 1;
#endif

namespace vm {

// Elementary functions of a double (glibc) or of every lane (xsimd). The scalar forms are the
// point kernels' own, so a vreal of one lane computes exactly what they do.
#define PUNCHLINE_VM_UNARY(f)                          \
    inline double f(double x) { return std::f(x); }
#define PUNCHLINE_VM_LIST(X) X(sqrt) X(abs) X(acos) X(asin) X(atan) X(atanh) X(log) X(exp) X(sin) X(cos) \
    X(tan) X(sinh) X(cosh) X(tanh) X(asinh) X(acosh) X(tgamma)
PUNCHLINE_VM_LIST(PUNCHLINE_VM_UNARY)
inline double pow(double b, double e) { return std::pow(b, e); }
inline bool any(bool m) { return m; }
inline double where(bool m, double v) { return m ? v : 0.0; }
inline double lane(double v, long) { return v; }

#ifdef PUNCHLINE_SIMD
#define PUNCHLINE_VM_BATCH(f)                           \
    inline vreal f(const vreal& x) { return xsimd::f(x); }
PUNCHLINE_VM_LIST(PUNCHLINE_VM_BATCH)
#undef PUNCHLINE_VM_BATCH
inline vreal pow(const vreal& b, const vreal& e) { return xsimd::pow(b, e); }
inline vreal pow(const vreal& b, double e) { return xsimd::pow(b, vreal(e)); }
inline vreal pow(double b, const vreal& e) { return xsimd::pow(vreal(b), e); }
inline bool any(const vreal::batch_bool_type& m) { return xsimd::any(m); }
inline vreal where(const vreal::batch_bool_type& m, const vreal& v) { return xsimd::select(m, v, vreal(0.0)); }
inline vreal where(bool m, const vreal& v) { return m ? v : vreal(0.0); }
inline double lane(const vreal& v, long k) {
    alignas(64) double d[lanes];
    v.store_aligned(d);
    return d[k];
}
// f applied lane by lane: functions with no vector form (2F1, the Cauchy integral's rare branch)
template <class F>
vreal lanewise(const vreal& x, F f) {
    alignas(64) double d[lanes];
    x.store_aligned(d);
    for (long k = 0; k < lanes; ++k) d[k] = f(d[k]);
    return vreal::load_aligned(d);
}
#endif
#undef PUNCHLINE_VM_UNARY
#undef PUNCHLINE_VM_LIST

template <class F>
double lanewise(double x, F f) {
    return f(x);
}

// Points i .. i + lanes - 1 of x[0 .. n-1]; past the end, copies of x[i] (a point the block has).
inline vreal load(const double* x, long i, long n) {
#ifdef PUNCHLINE_SIMD
    if (i + lanes <= n) return vreal::load_unaligned(x + i);
    alignas(64) double d[lanes];
    for (long k = 0; k < lanes; ++k) d[k] = x[i + k < n ? i + k : i];
    return vreal::load_aligned(d);
#else
    (void)n;
    return x[i];
#endif
}

inline void store(double* out, long i, long n, const vreal& v) {
#ifdef PUNCHLINE_SIMD
    if (i + lanes <= n) return v.store_unaligned(out + i);
    alignas(64) double d[lanes];
    v.store_aligned(d);
    for (long k = 0; i + k < n; ++k) out[i + k] = d[k];
#else
    (void)n;
    out[i] = v;
#endif
}

}  // namespace vm
}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_SIMD
