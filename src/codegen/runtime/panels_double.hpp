// Antiderivatives as piecewise Chebyshev series, for the marches of long lines (mechanics_double.hpp:
// the force left of each point, the displacement outside the contact). A march costs a few nodes
// of its integrand a point; a table of panels costs one set-up per line (its integrand at 17 nodes
// a panel, a short march for its anchors), then a Clenshaw sum a point. Panels halve towards the
// integrand's singular points, down to table_hole; the points nearer than that keep the march.
// Each panel's series is checked by its tail, each chain of panels by the march's (or a closed
// form's) value at its far end: a table that fails either is dropped, and its points march
// (theory.md §9).
// Needs runtime/simd_double.hpp included (or pasted) before it. Standard C++17 and xsimd only.
// Include guard, not #pragma once: the text is also pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_PANELS
#define PUNCHLINE_RUNTIME_PANELS

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace punchline_runtime {

// A line of at least this many points takes a table (its set-up is worth ~4000 points of a march).
constexpr size_t table_points = 4096;
// Panels stop this far (times the contact length) from a singular point; nearer points march.
constexpr double table_hole = 1e-5;
// The degree of a panel's interpolant of the integrand; its antiderivative has one term more.
constexpr size_t panel_degree = 16;
constexpr size_t panel_terms = panel_degree + 2;
// Panels whose nodes one call of the integrand gets (15 x 17 = 255: within a march's batch).
constexpr size_t panels_per_call = 15;

// The antiderivative on [lo, hi] as sum_k c[k] T_k(t), t = (x - mid) / half, mid and half of the panel.
struct AntiderivativePanel {
    double lo, hi, c[panel_terms];
};

// The Chebyshev-Lobatto nodes cos(j pi / n) and the transform of values there to the coefficients
// of the interpolant, a_k = sum_j weight[k][j] v_j (the halved end terms folded in).
struct LobattoTransform {
    double node[panel_degree + 1], weight[panel_degree + 1][panel_degree + 1];
};

inline const LobattoTransform& lobatto_transform() {
    static const LobattoTransform t = [] {
        LobattoTransform r{};
        const double pi = 3.14159265358979323846;
        constexpr size_t n = panel_degree;
        for (size_t j = 0; j <= n; ++j) r.node[j] = std::cos(pi * double(j) / double(n));
        for (size_t k = 0; k <= n; ++k)
            for (size_t j = 0; j <= n; ++j) {
                const double end_j = j == 0 || j == n ? 0.5 : 1.0, end_k = k == 0 || k == n ? 1.0 : 2.0;
                // the angle reduced exactly: k j mod 2n
                r.weight[k][j] = end_j * end_k / double(n) * std::cos(pi * double(k * j % (2 * n)) / double(n));
            }
        return r;
    }();
    return t;
}

// The panel of f's antiderivative from f's values v at the Lobatto nodes of [lo, hi] (v[j] at
// mid + half cos(j pi / n)), 0 at lo; `tail`: |a_(n-1)| + |a_n| of f's series times half, a bound of
// the antiderivative's error over the panel while the series converges.
inline AntiderivativePanel antiderivative_panel(double lo, double hi, const double* v, double& tail) {
    constexpr size_t n = panel_degree;
    const LobattoTransform& L = lobatto_transform();
    double a[n + 3] = {};
    for (size_t k = 0; k <= n; ++k) {
        double s = 0;
        for (size_t j = 0; j <= n; ++j) s += L.weight[k][j] * v[j];
        a[k] = s;
    }
    const double half = (hi - lo) / 2;
    AntiderivativePanel p{lo, hi, {}};
    // int T_0 = T_1, int T_k = T_(k+1) / (2 (k+1)) - T_(k-1) / (2 (k-1))
    p.c[1] = half * (a[0] - a[2] / 2);
    for (size_t k = 2; k < panel_terms; ++k) p.c[k] = half * (a[k - 1] - a[k + 1]) / double(2 * k);
    double at_lo = 0;  // the series at t = -1
    for (size_t k = 1; k < panel_terms; ++k) at_lo += k % 2 ? -p.c[k] : p.c[k];
    p.c[0] = -at_lo;
    tail = half * (std::abs(a[n - 1]) + std::abs(a[n]));
    return p;
}

// The panel's integral: its series at t = 1.
inline double panel_integral(const AntiderivativePanel& p) {
    double s = 0;
    for (const double c : p.c) s += c;
    return s;
}

// The panel's series at m points x (by `loops`: a kernel module's copy at its SIMD set, or this code's).
inline void evaluate_panel(const AntiderivativePanel& p, const double* x, double* out, long m, const LaneLoops& loops) {
    loops.chebyshev_series(p.c, long(panel_terms), (p.lo + p.hi) / 2, 4 / (p.hi - p.lo), x, out, m);
}

// Panel ends from lo to hi halving towards both (each panel no longer than its distance to the
// nearer of lo - hole and hi + hole, the singular points): lo, lo + hole, lo + 2 hole, ... the
// middle, ..., hi - hole, hi. Empty if the interval is shorter than two holes.
inline std::vector<double> halving_ends(double lo, double hi, double hole) {
    std::vector<double> left, right;
    const double mid = (lo + hi) / 2;
    for (double d = 0; lo + d < mid; d = d == 0 ? hole : 2 * d) left.push_back(lo + d);
    for (double d = 0; hi - d > mid; d = d == 0 ? hole : 2 * d) right.push_back(hi - d);
    if (left.empty()) return {};
    left.push_back(mid);
    left.insert(left.end(), right.rbegin(), right.rend());
    return left;
}

// Panel ends from `from` outwards (dir +1 or -1) past `reach`, doubling from `hole`: the
// singular point is `from` - dir hole. In increasing order.
inline std::vector<double> doubling_ends(double from, double dir, double reach, double hole) {
    std::vector<double> e = {from};
    for (double d = hole; std::abs(e.back() - from) < reach; d *= 2) e.push_back(from + dir * d);
    if (dir < 0) std::reverse(e.begin(), e.end());
    return e;
}

// A chain's value at its far end and the size its tolerance is relative to (the anchor's and the
// panels' integrals' magnitudes); value NaN where a panel's series did not converge.
struct ChainEnd {
    double value, size;
    // the march's (or a closed form's) value there agrees to `ulps` of the chain's size
    bool meets(double check, double ulps = 32) const {
        return std::abs(value - check) <=
               ulps * std::numeric_limits<double>::epsilon() * std::max(size, std::abs(check));
    }
};

// The antiderivative's panels on ends[0] < ... < ends[m], the integrand f(x, values, count) a
// line at a time, its value `anchor` at ends[0] (from_left) or at ends[m], appended to `out`; its
// value at the other end. A panel whose tail is above 32 ulps of the chain's size is halved (three
// times at most); if one still is, nothing is appended.
template <class F>
ChainEnd chain_panels(const F& f, std::vector<double> ends, bool from_left, double anchor,
                      std::vector<AntiderivativePanel>& out) {
    constexpr size_t per = panel_degree + 1;
    const LobattoTransform& L = lobatto_transform();
    std::vector<AntiderivativePanel> panels;
    std::vector<double> tails;
    for (int round = 0; round < 4; ++round) {
        panels.assign(ends.size() - 1, {});
        tails.assign(ends.size() - 1, 0.0);
        double x[panels_per_call * per], v[panels_per_call * per];
        for (size_t first = 0; first + 1 < ends.size(); first += panels_per_call) {
            const size_t count = std::min(panels_per_call, ends.size() - 1 - first);
            for (size_t i = 0; i < count; ++i) {
                const double lo = ends[first + i], hi = ends[first + i + 1];
                for (size_t j = 0; j < per; ++j) x[i * per + j] = (lo + hi) / 2 + (hi - lo) / 2 * L.node[j];
            }
            f(static_cast<const double*>(x), v, count * per);
            for (size_t i = 0; i < count; ++i)
                panels[first + i] =
                    antiderivative_panel(ends[first + i], ends[first + i + 1], v + i * per, tails[first + i]);
        }
        double total = 0, size = std::abs(anchor);
        for (const AntiderivativePanel& p : panels) total += panel_integral(p), size += std::abs(panel_integral(p));
        const double tol = 32 * std::numeric_limits<double>::epsilon() * size;
        std::vector<double> refined = {ends[0]};
        for (size_t i = 0; i + 1 < ends.size(); ++i) {
            if (!(tails[i] <= tol)) refined.push_back((ends[i] + ends[i + 1]) / 2);
            refined.push_back(ends[i + 1]);
        }
        if (refined.size() > ends.size()) {
            ends = std::move(refined);
            continue;
        }
        // each panel's constant: the anchor plus the panels before it (or less the panels after it)
        double at = from_left ? anchor : anchor - total;
        const double other = from_left ? anchor + total : at;
        for (AntiderivativePanel& p : panels) {
            const double integral = panel_integral(p);
            p.c[0] += at;
            at += integral;
        }
        out.insert(out.end(), panels.begin(), panels.end());
        return {other, size};
    }
    return {NAN, 0.0};
}

// Disjoint panels in order: the values at the points they hold.
class AntiderivativeTable {
public:
    explicit AntiderivativeTable(std::vector<AntiderivativePanel> panels) : panels_(std::move(panels)) {
        std::sort(panels_.begin(), panels_.end(), [](const auto& p, const auto& q) { return p.lo < q.lo; });
        for (const AntiderivativePanel& p : panels_) lo_.push_back(p.lo);
    }

    bool empty() const { return panels_.empty(); }

    // out[i] at the x[i] a panel holds, held[i] whether one does; consecutive points in one panel
    // are summed together.
    void evaluate(const double* x, size_t n, double* out, char* held, const LaneLoops& loops) const {
        long at = -1;
        for (size_t i = 0; i < n;) {
            at = find(x[i], at);
            size_t j = i + 1;
            if (at >= 0) {
                const AntiderivativePanel& p = panels_[size_t(at)];
                while (j < n && x[j] >= p.lo && x[j] <= p.hi) ++j;
                evaluate_panel(p, x + i, out + i, long(j - i), loops);
            }
            std::fill(held + i, held + j, at >= 0);
            i = j;
        }
    }

private:
    // the panel holding x (the hint's or its successor's first: a line in order), or -1
    long find(double x, long hint) const {
        auto holds = [&](long k) {
            return k >= 0 && k < long(panels_.size()) && panels_[k].lo <= x && x <= panels_[k].hi;
        };
        if (holds(hint)) return hint;
        if (holds(hint + 1)) return hint + 1;
        const long k = long(std::upper_bound(lo_.begin(), lo_.end(), x) - lo_.begin()) - 1;
        return holds(k) ? k : -1;
    }

    std::vector<AntiderivativePanel> panels_;
    std::vector<double> lo_;
};

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_PANELS
