// The slope integrals of formula terms without a closed form (theory.md §11) in double precision,
// for generated kernels and exported C++ headers: the same definitions as the exact backend's
// slope_abel, slope_edge and slope_cauchy (src/special/slope_integral.cpp),
//     abel(G) = int_0^1 sqrt(u/(1-u)) G(u) du,   edge(G) = int_0^1 G(u)/sqrt(u (1-u)) du,
//     cauchy(G, zeta, n) = int_0^1 sqrt(u/(1-u)) G(u)/(u - zeta)^n du   (n <= max_slope_order),
// with u = sin^2(theta), so that the weights are smooth, and tanh-sinh quadrature in theta.
//
// The slope comes as a callable g(u, r, k) = G^(k)(u), r = 1 - u given with its own digits: next to
// u = 1 the slope is evaluated from r (a rounding that starts just short of the edge has its
// distance to the edge there, which u - b/a has lost). Near the segment the Cauchy kernel is almost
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

#include <algorithm>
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

constexpr double slope_default_tolerance = 1e-10;

// the unit step of a slope piece that starts inside the contact (1/2 at 0, as GiNaC's unit_step)
inline double slope_step(double v) { return v > 0 ? 1 : v < 0 ? 0 : 0.5; }

// int over an interval of length L of f(gap, from_end): the point `gap` from the start
// (from_end false) or from the end. Levels are added until two agree to `tol` of int |f| (the
// rule then has about twice those digits); at least four levels below 1e-8, two above.
template <class T, class F>
T tanh_sinh_interval(const F& f, double L, double tol = slope_default_tolerance) {
    const TanhSinhNodes& nodes = tanh_sinh_nodes();
    const int first = tol < 1e-8 ? 3 : 1;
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
        if (k >= first && std::abs(estimate - last) <= tol * mag * h * L) break;
    }
    return estimate;
}

// The angles theta = asin(sqrt(u)) where the slope is not smooth (a rounding starts, an abs()
// turns), at most max_slope_cuts, sorted: each part between them is integrated on its own, where
// tanh-sinh converges exponentially (across a kink it converges slowly). The cuts come as pairs
// (u, 1 - u), each with its own digits.
constexpr int max_slope_cuts = 4;
constexpr double slope_half_pi = 1.57079632679489661923;
struct SinCos {
    double s, c;
};
struct SlopeCut {
    double theta, co;  // theta and pi/2 - theta, each computed where it has its digits
    SinCos at;         // sqrt(u) and sqrt(1 - u): sin and cos of theta to the last bit
};
struct SlopeCuts {
    int n = 0;
    SlopeCut cut[max_slope_cuts + 3];  // room for the splits of slope_cauchy
    // a cut at u, r = 1 - u, each with its own digits (u, r > 0)
    void add(double u, double r) {
        const double theta = u <= 0.5 ? std::asin(std::sqrt(u)) : slope_half_pi - std::asin(std::sqrt(r));
        const double co = u <= 0.5 ? slope_half_pi - theta : std::asin(std::sqrt(r));
        const SlopeCut c{theta, co, {std::sqrt(u), std::sqrt(r)}};
        int i = n++;
        for (; i > 0 && cut[i - 1].theta > theta; --i) cut[i] = cut[i - 1];
        cut[i] = c;
    }
};
// the cuts of a slope_abel, slope_edge or slope_cauchy call: n pairs (u, 1 - u)
inline SlopeCuts slope_cuts(const double* u, int n) {
    SlopeCuts c;
    for (int k = 0; k < n && k < max_slope_cuts; ++k)
        if (u[2 * k] > 0 && u[2 * k + 1] > 0) c.add(u[2 * k], u[2 * k + 1]);
    return c;
}

// sin and cos of theta = base + sign gap from those of base, by the addition theorem (the digits
// of the distance to base are kept, and to 0 or pi/2 when base is one of them)
inline SinCos slope_angle(SinCos base, double sign, double gap) {
    const double sg = std::sin(gap), cg = std::cos(gap);
    return {base.s * cg + sign * base.c * sg, base.c * cg - sign * base.s * sg};
}

// int_0^(pi/2) of a function of theta, split at the cuts. Each part's nodes are measured from its
// nearer end: f(base, sign, gap) is the integrand at theta = base + sign gap, base the sin and cos of
// that end (the distance to the end keeps its digits, and so does a part's width next to pi/2).
template <class T, class F>
T slope_parts(const F& f, const SlopeCuts& cuts, double tol) {
    T sum = 0;
    SlopeCut lo{0, slope_half_pi, {0, 1}};
    for (int k = 0; k <= cuts.n; ++k) {
        const SlopeCut hi = k < cuts.n ? cuts.cut[k] : SlopeCut{slope_half_pi, 0, {1, 0}};
        const double width = lo.co <= 0.5 * slope_half_pi ? lo.co - hi.co : hi.theta - lo.theta;
        auto part = [&](double gap, bool from_end) { return from_end ? f(hi.at, -1.0, gap) : f(lo.at, 1.0, gap); };
        if (width > 0) sum += tanh_sinh_interval<T>(part, width, tol);
        lo = hi;
    }
    return sum;
}

// f(sin theta, cos theta) as slope_parts' integrand (u = sin^2, 1 - u = cos^2)
template <class F>
auto slope_at_angle(const F& f) {
    return [&f](SinCos base, double sign, double gap) {
        const SinCos a = slope_angle(base, sign, gap);
        return f(a.s, a.c);
    };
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

// abel(G) and edge(G): int_0^(pi/2) of 2 sin^2(theta) G and 2 G. `cuts`: the pairs (u, 1 - u)
// where G is not smooth (n of them); `tol`: the quadrature's tolerance.
template <class G>
double slope_abel(const G& g, double tol = slope_default_tolerance, const double* cuts = nullptr, int n = 0) {
    auto f = [&](double s, double c) { return 2 * s * s * g(s * s, c * c, 0); };
    return slope_parts<double>(slope_at_angle(f), slope_cuts(cuts, n), tol);
}

template <class G>
double slope_edge(const G& g, double tol = slope_default_tolerance, const double* cuts = nullptr, int n = 0) {
    auto f = [&](double s, double c) { return 2 * g(s * s, c * c, 0); };
    return slope_parts<double>(slope_at_angle(f), slope_cuts(cuts, n), tol);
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
// `cuts` and `tol` as for slope_abel.
template <class G>
std::complex<double> slope_cauchy(const G& g, int n, std::complex<double> zeta, std::complex<double> zm1,
                                  double tol = slope_default_tolerance, const double* cut_u = nullptr, int cut_n = 0) {
    using cplx = std::complex<double>;
    const double x0 = zeta.real(), y = zeta.imag(), rest0 = -zm1.real();
    if (n < 1 || n > max_slope_order || (y == 0 && (x0 == 0 || rest0 == 0))) return {NAN, NAN};
    SlopeCuts cuts = slope_cuts(cut_u, cut_n);
    if (!(x0 > 0 && rest0 > 0 && std::abs(y) < 0.5)) {  // off the segment's strip: no subtraction
        // next to an end, the kernel's feature of width |zeta| (or |zeta - 1|) at that end of a
        // part of its own, where tanh-sinh resolves it also for a slope not smooth at the end
        if (std::abs(zeta) < 0.25) cuts.add(std::abs(zeta), 1 - std::abs(zeta));
        if (std::abs(zm1) < 0.25) cuts.add(1 - std::abs(zm1), std::abs(zm1));
        auto f = [&](double s, double c) {
            const double u = s * s;
            const cplx to_zeta = u <= 0.5 ? u - zeta : -c * c - zm1;  // u - zeta
            return 2 * u * g(u, c * c, 0) / slope_ipow(to_zeta, n);
        };
        return slope_parts<cplx>(slope_at_angle(f), cuts, tol);
    }
    const bool on_segment = y == 0;
    const int terms = n + slope_series_terms;
    double c[max_slope_order + slope_series_terms];  // G^(k)(x0)/k!
    double factorial = 1;
    for (int k = 0; k < terms; factorial *= ++k) c[k] = g(x0, rest0, k) / factorial;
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
    // slope with a singularity at distance rho from x0 has c_k ~ rho^-k: near ~ rho / 40. It
    // stops short of a cut, where the series of the part holding x0 no longer is G.
    auto tail = [&](double r) {
        double sum = 0, rk = 1;
        for (int k = n; k < terms - 2; ++k, rk *= r) sum += std::abs(c[k]) * rk;
        return std::abs(c[terms - 2]) * rk + std::abs(c[terms - 1]) * rk * r <= 1e-16 * sum;
    };
    double near = 0.05;
    while (near > 1e-8 && !tail(near)) near /= 2;
    if (!tail(near)) near = 0;       // a singularity closer than 1e-8 (an edge's): no series beyond its radius
    for (int k = 0; k < cut_n; ++k)  // the distance from the nearer end's value
        near = std::min(near, 0.5 * (x0 <= 0.5 ? std::abs(cut_u[2 * k] - x0) : std::abs(rest0 - cut_u[2 * k + 1])));
    // the remainder at theta = base + sign gap; d = u - x0 from the nearer of theta0 and the ends
    // (sin and cos of theta0 + sign gap and of 2 theta0 + sign gap by the addition theorems: one
    // sin and cos of the node's gap, not three sines)
    const double s0 = std::sqrt(x0), c0 = std::sqrt(rest0), s2 = 2 * s0 * c0, c2 = (c0 - s0) * (c0 + s0);
    auto remainder = [&](SinCos base, double sign, double gap) {
        double u, r, d;
        if (base.s == s0 && base.c == c0) {
            const double sg = std::sin(gap), cg = std::cos(gap), s = s0 * cg + sign * c0 * sg;
            const double c = c0 * cg - sign * s0 * sg;
            u = s * s, r = c * c, d = sign * sg * (s2 * cg + sign * c2 * sg);
        } else {
            const SinCos a = slope_angle(base, sign, gap);
            u = a.s * a.s, r = a.c * a.c, d = u <= 0.5 ? u - x0 : rest0 - r;
        }
        const cplx inverse = slope_inverse_power(d, -y, n);  // 1/(u - zeta)^n
        if (std::abs(d) < near) {
            double sum = 0, dk = 1;
            for (int k = n; k < terms; ++k) sum += c[k] * dk, dk *= d;
            for (int k = 0; k < n; ++k) sum *= d;  // d^n/(u - zeta)^n is bounded by 1
            return 2 * u * sum * inverse;
        }
        double rest = g(u, r, 0), dk = 1;
        for (int k = 0; k < n; ++k) rest -= c[k] * dk, dk *= d;
        return 2 * u * rest * inverse;
    };
    // split at theta0 (the remainder's feature of width |y| at an end, where tanh-sinh resolves
    // it) and at the cuts; the parts at theta0 get its sin and cos as s0 and c0, which `remainder`
    // recognises
    cuts.add(x0, rest0);
    return closed + slope_parts<cplx>(remainder, cuts, tol);
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_SLOPE_DOUBLE
