// Double-precision Cauchy integrals of polynomial profile pieces (THEORY 3), the counterpart of
// src/special/cauchy.cpp with the same branch and cancellation handling:
//   cauchy(q, n, b, a, z)    = int_b^a sqrt(t/(a-t)) q(t)/(t - z) dt,  q(t) = sum_{k<n} q[k] t^k
//   dcauchy(q, n, b, a, z)   = d/dz of the above
//   cauchy_pv(q, n, b, a, x) = principal value on the contact, 0 < x < a
// Standard C++ only: this text is compiled into libpunchline (runtime.cpp) and copied verbatim into
// exported C++ headers (`punchline export --to cpp`), so both evaluate the same code.
// Include guard, not #pragma once: the text is also pasted into exported headers, and two of
// them in one program must share one copy.
#ifndef PUNCHLINE_RUNTIME_CAUCHY_DOUBLE
#define PUNCHLINE_RUNTIME_CAUCHY_DOUBLE

#include <cmath>
#include <complex>
#include <vector>

namespace punchline_runtime {

using cplx = std::complex<double>;
constexpr double pi = 3.14159265358979323846;

// W_m(theta0) = int_theta0^{pi/2} sin^{2m} t dt with sin theta0 = sqrt(b/v), m = 0..mmax
inline std::vector<double> wallis(int mmax, double b, double v) {
    std::vector<double> W(static_cast<size_t>(mmax) + 1);
    const double s2 = b / v, sn = std::sqrt(s2), cs = std::sqrt(1 - s2);
    W[0] = std::acos(sn);
    double sp = sn;
    for (int m = 1; m <= mmax; ++m) {
        W[m] = (2.0 * m - 1) / (2.0 * m) * W[m - 1] + sp * cs / (2 * m);
        sp *= s2;
    }
    return W;
}

// N_j = int_b^a sqrt(t/(a-t)) t^j dt, j = 0..jmax
inline std::vector<double> moments(double b, double a, int jmax) {
    const std::vector<double> W = wallis(jmax + 1, b, a);
    std::vector<double> N(static_cast<size_t>(jmax) + 1);
    double ap = a;
    for (int j = 0; j <= jmax; ++j, ap *= a) N[j] = 2 * ap * W[j + 1];
    return N;
}

template <class T>
T poly(const double* q, int n, T z, bool derivative) {
    T r = 0;
    for (int k = n; k-- > (derivative ? 1 : 0);) r = r * z + q[k] * (derivative ? double(k) : 1.0);
    return r;
}

// sum_k q_k sum_{j<k} z^{k-1-j} N_j (or its z-derivative): the polynomial part of M_k
template <class T>
T polynomial_part(const double* q, int n, const std::vector<double>& N, T z, bool derivative) {
    T r = 0;
    for (int k = 1; k < n; ++k) {
        T inner = 0;
        for (int j = 0; j < k; ++j) {
            const int e = k - 1 - j;
            if (!derivative) inner += std::pow(z, e) * N[j];
            else if (e > 0) inner += double(e) * std::pow(z, e - 1) * N[j];
        }
        r += q[k] * inner;
    }
    return r;
}

// M_0(z) - 2 acos sqrt(b/a), written so that its only cut is [b, a]
inline cplx m0_excess(double b, double a, cplx z) {
    if (b == 0) {
        if (std::abs(z) < a) return -pi * std::sqrt(z) / std::sqrt(z - a);
        return -pi / std::sqrt(1.0 - a / z);
    }
    const cplx S = std::sqrt(z / (a - z));
    const double r = std::sqrt(b / (a - b));
    return 2.0 * S * std::atanh(S / r);
}

// |z| > 3a: -sum_j mu_j / z^{j+1} (order 0) or its derivative (order 1), mu_j = sum_k q_k N_{j+k}
inline cplx far_series(const double* q, int n, double b, double a, cplx z, int order) {
    const int jmax = 200;
    const std::vector<double> N = moments(b, a, jmax + n);
    cplx sum = 0, zp = std::pow(z, order + 1);
    int small = 0;
    for (int j = 0; j <= jmax; ++j, zp *= z) {
        double mu = 0;
        for (int k = 0; k < n; ++k) mu += q[k] * N[j + k];
        const cplx term = (order == 0 ? -mu : (j + 1) * mu) / zp;
        sum += term;
        if (std::abs(term) <= 1e-18 * std::abs(sum)) {
            if (++small >= 2) break;
        } else {
            small = 0;
        }
    }
    return sum;
}

inline cplx cauchy(const double* q, int n, double b, double a, cplx z) {
    if (std::abs(z) > 3 * a) return far_series(q, n, b, a, z, 0);
    const std::vector<double> N = moments(b, a, n);
    cplx r = polynomial_part(q, n, N, z, false);
    const cplx qz = poly(q, n, z, false);
    if (qz != 0.0) r += qz * (2 * std::acos(std::sqrt(b / a)) + m0_excess(b, a, z));
    return r;
}

inline cplx dcauchy(const double* q, int n, double b, double a, cplx z) {
    if (std::abs(z) > 3 * a) return far_series(q, n, b, a, z, 1);
    const std::vector<double> N = moments(b, a, n);
    const cplx E = m0_excess(b, a, z);
    cplx r = polynomial_part(q, n, N, z, true) + poly(q, n, z, true) * (2 * std::acos(std::sqrt(b / a)) + E);
    const cplx qz = poly(q, n, z, false);
    if (qz != 0.0) {
        cplx dm0 = a * E / (2.0 * z * (a - z));
        if (b != 0) dm0 += std::sqrt(b * (a - b)) / ((a - z) * (b - z));
        r += qz * dm0;
    }
    return r;
}

inline double cauchy_pv(const double* q, int n, double b, double a, double x) {
    const std::vector<double> N = moments(b, a, n);
    double r = polynomial_part(q, n, N, x, false);
    const double qx = poly(q, n, x, false);
    if (qx == 0) return r;
    double re_m0 = 2 * std::acos(std::sqrt(b / a));
    if (b != 0) {
        const double S = std::sqrt(x / (a - x)), rr = std::sqrt(b / (a - b));
        const double y = S < rr ? S / rr : rr / S;
        if (y >= 1) {
            // x = b to rounding: (x - b) log|x - b| -> 0 when q(b) = 0 (a smooth profile), a true
            // logarithmic singularity otherwise (a kink of the profile at b)
            double size = 0;
            for (int k = 0; k < n; ++k) size += std::abs(q[k] * std::pow(x, k));
            return std::abs(qx) <= 1e-12 * size ? r + qx * re_m0 : std::copysign(HUGE_VAL, qx);
        }
        re_m0 += 2 * S * std::atanh(y);
    }
    return r + qx * re_m0;
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_CAUCHY_DOUBLE
