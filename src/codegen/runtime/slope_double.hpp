// The slope integrals of formula terms without a closed form (theory.md §11) in double precision,
// for generated kernels and exported C++ headers: the same definitions as the exact backend's
// slope_abel, slope_edge and slope_cauchy (src/special/slope_integral.cpp),
//     abel(G) = int_0^1 sqrt(u/(1-u)) G(u) du,   edge(G) = int_0^1 G(u)/sqrt(u (1-u)) du,
//     cauchy(G, zeta, n) = int_0^1 sqrt(u/(1-u)) G(u)/(u - zeta)^n du   (n <= max_slope_order),
// with u = sin^2(theta), so that the weights are smooth, and tanh-sinh quadrature in theta.
//
// The slope comes as a callable g(u, k) = G^(k)(u). Near the segment the Cauchy kernel is almost
// singular, and the Taylor polynomial T of G of degree n - 1 at x0 = Re zeta is subtracted, its
// integrals being exact (kernel moments, as in the exact backend). In double precision the
// remainder (G - T)/(u - zeta)^n cannot be formed from G where u is close to x0: G(u) - T(u) keeps
// only an absolute accuracy of eps |G|, which the kernel divides by |u - x0|^n. So within `near`
// of x0 the remainder is the Taylor series of G itself, from the order n on (no cancellation),
// and only beyond it from G; `near` is as wide as the series allows (its last terms below
// 1e-16 of its sum). The error beyond is then eps |G| / near^(n-1).
// Standard C++17 only. Include guard, not #pragma once: the text is pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_SLOPE_DOUBLE
#define PUNCHLINE_RUNTIME_SLOPE_DOUBLE

#include <cmath>
#include <complex>
#include <vector>

namespace punchline_runtime {

constexpr int max_slope_order = 3;      // the highest n of slope_cauchy (the fields need 1 and 2)
constexpr int slope_series_terms = 12;  // Taylor terms of the near remainder beyond the order n

// Tanh-sinh nodes on an interval of length 1: t = j h for levels h = 1, 1/2, ... (each level the
// odd multiples of its h, level 0 also t = 0), up to t_max, where the nodes are within 1e-23 of the
// ends. Each t > 0 stands for two nodes, `gap` from either end; weights include dtheta/dt.
struct TanhSinhNodes {
    static constexpr int levels = 8;
    struct Node {
        double gap, weight;
    };
    std::vector<Node> level[levels];
    TanhSinhNodes() {
        const double pi = 3.14159265358979323846, t_max = 3.6;
        for (int k = 0; k < levels; ++k) {
            const double h = std::ldexp(1.0, -k);
            for (int j = k == 0 ? 0 : 1; j * h <= t_max; j += k == 0 ? 1 : 2) {
                const double t = j * h, s = pi / 2 * std::sinh(t), c = std::cosh(s);
                // the distance from the nearer end, 1/(1 + e^(2s)), without cancellation
                level[k].push_back({1 / (1 + std::exp(2 * s)), pi / 4 * std::cosh(t) / (c * c)});
            }
        }
    }
};

inline const TanhSinhNodes& tanh_sinh_nodes() {
    static const TanhSinhNodes n;  // function-local static: built once, thread-safe
    return n;
}

// |re| + |im|: a magnitude for the convergence test, without hypot's care
inline double slope_norm1(double v) { return std::abs(v); }
inline double slope_norm1(std::complex<double> v) { return std::abs(v.real()) + std::abs(v.imag()); }

// int over an interval of length L of f(gap, from_end): the point `gap` from the start
// (from_end false) or from the end. Levels are added until two agree to 1e-10 of int |f| (the
// rule then has about twice those digits).
template <class T, class F>
T tanh_sinh_interval(const F& f, double L) {
    const TanhSinhNodes& nodes = tanh_sinh_nodes();
    T sum = 0, estimate = 0;
    double mag = 0, h = 1;
    for (int k = 0; k < TanhSinhNodes::levels; ++k, h /= 2) {
        for (const TanhSinhNodes::Node& n : nodes.level[k]) {
            const double gap = L * n.gap;
            const T v = f(gap, false);
            sum += n.weight * v;
            mag += n.weight * slope_norm1(v);
            if (n.gap == 0.5) continue;  // t = 0: one node, in the middle
            const T w = f(gap, true);
            sum += n.weight * w;
            mag += n.weight * slope_norm1(w);
        }
        const T last = estimate;
        estimate = sum * (h * L);
        if (k >= 3 && std::abs(estimate - last) <= 1e-10 * mag * h * L) break;
    }
    return estimate;
}

// z^n for a small n >= 1 by multiplication (std::pow of a complex and an int goes through exp and log)
inline std::complex<double> slope_ipow(std::complex<double> z, int n) {
    std::complex<double> r = z;
    for (int k = 1; k < n; ++k) r *= z;
    return r;
}

// 1/z^n for a small n >= 1, z = d + i e: the general complex division (its scaling against overflow)
// only for a |z|^2 that is not a normal double
inline std::complex<double> slope_inverse_power(double d, double e, int n) {
    const double m = d * d + e * e;
    if (!(m > 1e-300 && m < 1e300)) return 1.0 / slope_ipow({d, e}, n);
    return slope_ipow({d / m, -e / m}, n);
}

// abel(G) and edge(G): int_0^(pi/2) of 2 sin^2(theta) G and 2 G
template <class G>
double slope_abel(const G& g) {
    const double half_pi = 1.57079632679489661923;
    auto f = [&](double gap, bool from_end) {
        const double s = from_end ? std::cos(gap) : std::sin(gap), u = s * s;
        return 2 * u * g(u, 0);
    };
    return tanh_sinh_interval<double>(f, half_pi);
}

template <class G>
double slope_edge(const G& g) {
    const double half_pi = 1.57079632679489661923;
    auto f = [&](double gap, bool from_end) {
        const double s = from_end ? std::cos(gap) : std::sin(gap);
        return 2 * g(s * s, 0);
    };
    return tanh_sinh_interval<double>(f, half_pi);
}

// m_m(zeta) = int w(u)/(u - zeta)^m du = M^(m-1)(zeta)/(m-1)!, M = pi (1 - sqrt(zeta)/sqrt(zeta - 1));
// on the segment pi for m = 1 (M's principal value) and 0 beyond (Hadamard's finite parts).
// zm1 = zeta - 1, given apart: near u = 1 it has digits that zeta has not.
inline std::complex<double> slope_kernel_moment(int m, std::complex<double> z, std::complex<double> zm1,
                                                bool on_segment) {
    const double pi = 3.14159265358979323846;
    if (on_segment) return m == 1 ? pi : 0.0;
    const std::complex<double> r = std::sqrt(z), q = std::sqrt(zm1);
    if (m == 1) return pi * (1.0 - r / q);
    if (m == 2) return pi / (2.0 * r * q * q * q);
    return pi / 4.0 * (-0.5 / (r * z * q * q * q) - 1.5 / (r * q * q * q * q * q));  // m == 3
}

// cauchy(G, zeta, n), zm1 = zeta - 1 computed where it has its digits (the kernels print
// (w - a)/a for w/a - 1): every distance u - zeta is formed from the nearer end's own value.
template <class G>
std::complex<double> slope_cauchy(const G& g, int n, std::complex<double> zeta, std::complex<double> zm1) {
    using cplx = std::complex<double>;
    const double half_pi = 1.57079632679489661923, x0 = zeta.real(), y = zeta.imag(), rest0 = -zm1.real();
    if (n < 1 || n > max_slope_order || (y == 0 && (x0 == 0 || rest0 == 0))) return {NAN, NAN};
    if (!(x0 > 0 && rest0 > 0 && std::abs(y) < 0.5)) {  // off the segment's strip: no subtraction
        auto f = [&](double gap, bool from_end) {
            const double s = std::sin(gap), u = from_end ? 1 - s * s : s * s;
            const cplx to_zeta = from_end ? -s * s - zm1 : s * s - zeta;  // u - zeta
            return 2 * u * g(u, 0) / slope_ipow(to_zeta, n);
        };
        return tanh_sinh_interval<cplx>(f, half_pi);
    }
    const bool on_segment = y == 0;
    const int terms = n + slope_series_terms;
    double c[max_slope_order + slope_series_terms];  // G^(k)(x0)/k!
    double factorial = 1;
    for (int k = 0; k < terms; factorial *= ++k) c[k] = g(x0, k) / factorial;
    // the subtracted polynomial's integrals: sum_k c_k int w (u - x0)^k/(u - zeta)^n du
    cplx closed = 0;
    for (int k = 0; k < n; ++k) {
        cplx I = 0, shift = 1;  // (zeta - x0)^(k - j), j from k down
        for (int j = k, binomial = 1; j >= 0; --j) {
            I += double(binomial) * shift * slope_kernel_moment(n - j, zeta, zm1, on_segment);
            shift *= zeta - x0;
            binomial = binomial * j / (k - j + 1);
        }
        closed += c[k] * I;
    }
    // The series' reach: its last two terms below 1e-16 of its terms' sum at that distance. A
    // slope with a singularity at distance rho from x0 has c_k ~ rho^-k: near ~ rho / 40.
    auto tail = [&](double r) {
        double sum = 0, rk = 1;
        for (int k = n; k < terms - 2; ++k, rk *= r) sum += std::abs(c[k]) * rk;
        return std::abs(c[terms - 2]) * rk + std::abs(c[terms - 1]) * rk * r <= 1e-16 * sum;
    };
    double near = 0.05;
    while (near > 1e-8 && !tail(near)) near /= 2;
    const double theta0 = x0 <= 0.5 ? std::asin(std::sqrt(x0)) : std::acos(std::sqrt(rest0));
    // the remainder at theta = base + sign gap; d = u - x0 from the nearer of theta0 and the ends
    // (sin and cos of theta0 + sign gap and of 2 theta0 + sign gap by the addition theorems: one
    // sin and cos of the node's gap, not three sines)
    const double s0 = std::sin(theta0), c0 = std::cos(theta0), s2 = 2 * s0 * c0, c2 = (c0 - s0) * (c0 + s0);
    auto remainder = [&](double base, double sign, double gap) {
        const double sg = std::sin(gap);
        double u, d;
        if (base == theta0) {
            const double cg = std::cos(gap), s = s0 * cg + sign * c0 * sg;
            u = s * s, d = sign * sg * (s2 * cg + sign * c2 * sg);
        } else if (base == 0) {
            u = sg * sg, d = u - x0;
        } else {  // theta = pi/2 - gap
            u = 1 - sg * sg, d = rest0 - sg * sg;
        }
        const cplx inverse = slope_inverse_power(d, -y, n);  // 1/(u - zeta)^n
        if (std::abs(d) < near) {
            double sum = 0, dk = 1;
            for (int k = n; k < terms; ++k) sum += c[k] * dk, dk *= d;
            for (int k = 0; k < n; ++k) sum *= d;  // d^n/(u - zeta)^n is bounded by 1
            return 2 * u * sum * inverse;
        }
        double rest = g(u, 0), dk = 1;
        for (int k = 0; k < n; ++k) rest -= c[k] * dk, dk *= d;
        return 2 * u * rest * inverse;
    };
    // split at theta0: the remainder's feature of width |y| at an end, where tanh-sinh resolves it
    auto left = [&](double gap, bool from_end) { return from_end ? remainder(theta0, -1, gap) : remainder(0, 1, gap); };
    auto right = [&](double gap, bool from_end) {
        return from_end ? remainder(half_pi, -1, gap) : remainder(theta0, 1, gap);
    };
    return closed + tanh_sinh_interval<cplx>(left, theta0) + tanh_sinh_interval<cplx>(right, half_pi - theta0);
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_SLOPE_DOUBLE
