// Double-precision runtime of generated kernels: the special functions the closed forms use, with
// the same branch and cancellation handling as their GiNaC versions (src/special/). Exported with
// C linkage so that kernels compiled at run time (dlopen) resolve them in the running process.
#include <acb_hypgeom.h>

#include <cmath>
#include <complex>
#include <vector>

using cplx = std::complex<double>;

namespace {

// W_m(theta0), sin theta0 = sqrt(b/v), m = 0..mmax
std::vector<double> wallis(int mmax, double b, double v) {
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

std::vector<double> moments(double b, double a, int jmax) {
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

cplx m0_excess(double b, double a, cplx z) {
    if (b == 0) {
        if (std::abs(z) < a) return -M_PI * std::sqrt(z) / std::sqrt(z - a);
        return -M_PI / std::sqrt(1.0 - a / z);
    }
    const cplx S = std::sqrt(z / (a - z));
    const double r = std::sqrt(b / (a - b));
    return 2.0 * S * std::atanh(S / r);
}

cplx far_series(const double* q, int n, double b, double a, cplx z, int order) {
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

}  // namespace

extern "C" {

void pl_rt_cauchy(const double* q, int n, double b, double a, double zr, double zi, double* out) {
    const cplx z(zr, zi);
    cplx r;
    if (std::abs(z) > 3 * a) {
        r = far_series(q, n, b, a, z, 0);
    } else {
        const std::vector<double> N = moments(b, a, n);
        r = polynomial_part(q, n, N, z, false);
        const cplx qz = poly(q, n, z, false);
        if (qz != 0.0) r += qz * (2 * std::acos(std::sqrt(b / a)) + m0_excess(b, a, z));
    }
    out[0] = r.real();
    out[1] = r.imag();
}

void pl_rt_dcauchy(const double* q, int n, double b, double a, double zr, double zi, double* out) {
    const cplx z(zr, zi);
    cplx r;
    if (std::abs(z) > 3 * a) {
        r = far_series(q, n, b, a, z, 1);
    } else {
        const std::vector<double> N = moments(b, a, n);
        const cplx E = m0_excess(b, a, z);
        r = polynomial_part(q, n, N, z, true) + poly(q, n, z, true) * (2 * std::acos(std::sqrt(b / a)) + E);
        const cplx qz = poly(q, n, z, false);
        if (qz != 0.0) {
            cplx dm0 = a * E / (2.0 * z * (a - z));
            if (b != 0) dm0 += std::sqrt(b * (a - b)) / ((a - z) * (b - z));
            r += qz * dm0;
        }
    }
    out[0] = r.real();
    out[1] = r.imag();
}

double pl_rt_cauchy_pv(const double* q, int n, double b, double a, double x) {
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

// 2F1 in double through Arb at 128 bits (the kernels' only non-elementary function)
void pl_rt_hyp2f1(double ar, double ai, double br, double bi, double cr, double ci, double zr, double zi, double* out) {
    acb_t A, B, C, Z, R;
    acb_init(A); acb_init(B); acb_init(C); acb_init(Z); acb_init(R);
    acb_set_d_d(A, ar, ai);
    acb_set_d_d(B, br, bi);
    acb_set_d_d(C, cr, ci);
    acb_set_d_d(Z, zr, zi);
    long prec = 128;
    for (int i = 0; i < 4; ++i, prec *= 2) {
        acb_hypgeom_2f1(R, A, B, C, Z, 0, prec);
        if (acb_rel_accuracy_bits(R) > 60) break;
    }
    out[0] = arf_get_d(arb_midref(acb_realref(R)), ARF_RND_NEAR);
    out[1] = arf_get_d(arb_midref(acb_imagref(R)), ARF_RND_NEAR);
    acb_clear(A); acb_clear(B); acb_clear(C); acb_clear(Z); acb_clear(R);
}

}  // extern "C"
