// The load history's memory (runtime/history.hpp, theory.md §12) on a normal problem given in
// closed form, P(s) = s^2 (the Hertz cylinder's, P = pi s^2 / (8 A R), up to the factor) or
// P(s) = s^2 + s^3 / 3: Mindlin and Deresiewicz's unloading, Masing's closed cycle, proportional
// loading below and above f, a contact receding under a tangential load, and every receding
// step against the same path taken in many small steps of the two elementary kinds (the widths
// that leave take their coefficient, then slip at constant P), which converge to it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../../src/codegen/runtime/history.hpp"

namespace rt = punchline_runtime;

namespace {

// P(s) = s^2 + k3 s^3 / 3, increasing; widths solved by bisection, as the back ends do
struct Polynomial {
    double k3 = 0;
    double P(double s) const { return s * s + k3 * s * s * s / 3; }
    double between(double upper, double lower, double c) const { return c * (P(upper) - P(lower)); }
    double width_below(double upper, double c, double target) const {
        double lo = 0, hi = upper;
        for (int i = 0; i < 200; ++i) {
            const double mid = (lo + hi) / 2;
            ((c * (P(upper) - P(mid)) > target) == (c > 0) ? lo : hi) = mid;
        }
        return (lo + hi) / 2;
    }
    // int ln v dP and int P ln v dP from 0 (closed forms): the work's integrals
    double L(double v) const {
        return v > 0 ? v * v * std::log(v) - v * v / 2 + k3 * (v * v * v * std::log(v) / 3 - v * v * v / 9) : 0;
    }
    double M(double v) const {
        if (!(v > 0)) return 0;
        return P(v) * P(v) * std::log(v) / 2 -
               (std::pow(v, 4) / 8 + k3 * std::pow(v, 5) / 15 + k3 * k3 * std::pow(v, 6) / 108);
    }
    double log_work(double from, double to, double q0, double k) const {
        return (q0 - k * P(from)) * (L(to) - L(from)) + k * (M(to) - M(from));
    }
    double width_at(double force) const {
        double lo = 0, hi = 1;
        while (P(hi) < force) hi *= 2;
        for (int i = 0; i < 200; ++i) (P((lo + hi) / 2) < force ? lo : hi) = (lo + hi) / 2;
        return (lo + hi) / 2;
    }
};

using History = rt::History<double, Polynomial>;

// The memory's coefficient at width s (0 outside it)
double coefficient(const rt::HistoryState<double>& s, double w) {
    double lower = 0;
    for (const auto& p : s.pieces) {
        if (w > lower && w <= p.upper) return p.g;
        lower = p.upper;
    }
    return 0;
}

// sum g_k e_k and the checks every state keeps: |g| <= f, forces that add up to P
double tangential_force(const rt::HistoryState<double>& s, const Polynomial& n, double f) {
    double Q = 0, P = 0, lower = 0;
    for (const auto& p : s.pieces) {
        CHECK(std::abs(p.g) <= f * (1 + 1e-12));
        CHECK(p.force == doctest::Approx(n.P(p.upper) - n.P(lower)).epsilon(1e-9));
        Q += p.g * p.force, P += p.force, lower = p.upper;
    }
    CHECK(P == doctest::Approx(n.P(s.a)).epsilon(1e-12));
    return Q;
}

void to(History& h, const Polynomial& n, double a, double Q) { h.step(a, n.P(a), Q); }

// the largest difference of two memories' coefficients, sampled over the widths
double memory_distance(const rt::HistoryState<double>& x, const rt::HistoryState<double>& y, double a) {
    double d = 0;
    for (int i = 1; i < 4000; ++i) {
        const double w = a * i / 4000.0;
        d = std::max(d, std::abs(coefficient(x, w) - coefficient(y, w)));
    }
    return d;
}

// int |g_x - g_y| dP over the widths, exactly: both are constant between their breakpoints
double force_distance(const rt::HistoryState<double>& x, const rt::HistoryState<double>& y, const Polynomial& n) {
    std::vector<double> cuts = {0};
    for (const auto* s : {&x, &y})
        for (const auto& p : s->pieces) cuts.push_back(p.upper);
    std::sort(cuts.begin(), cuts.end());
    double d = 0;
    for (size_t i = 1; i < cuts.size(); ++i) {
        const double mid = (cuts[i - 1] + cuts[i]) / 2;
        d += std::abs(coefficient(x, mid) - coefficient(y, mid)) * (n.P(cuts[i]) - n.P(cuts[i - 1]));
    }
    return d;
}

// the width where the coefficient changes from below `from` to `to` (the first such change above w0)
double boundary(const rt::HistoryState<double>& s, double g_above) {
    double lower = 0;
    for (const auto& p : s.pieces) {
        if (p.g == g_above) return lower;
        lower = p.upper;
    }
    return s.a;
}

// The punch's displacement relative to a datum at infinity, in units of A/pi, without its multiple
// of Q: -int ln w dT(w) over the memory
double delta(const rt::HistoryState<double>& s, const Polynomial& n) {
    double d = 0, lower = 0;
    for (const auto& p : s.pieces) d -= p.g * (n.L(p.upper) - n.L(lower)), lower = p.upper;
    return d;
}

// int Q d(delta) along the straight step from h's state to (a1, Q1), independently of the fronts:
// the step's prefixes (each solved from h), in m parts by the trapezoidal rule, and Richardson's
// extrapolation of m and 2m; `error` gets the estimate of its error
double path_work(const History& h, const Polynomial& n, double a1, double Q1, int m, double& error) {
    auto trapezoid = [&](int parts) {
        const double P0 = h.state().P, Q0 = h.state().Q;
        double w = 0, q = Q0, d = delta(h.state(), n);
        for (int i = 1; i <= parts; ++i) {
            const double t = double(i) / parts, P = P0 + (n.P(a1) - P0) * t, Q = Q0 + (Q1 - Q0) * t;
            History part = h;
            part.step(i == parts ? a1 : n.width_at(P), i == parts ? n.P(a1) : P, Q);
            const double d1 = delta(part.state(), n);
            w += (q + Q) / 2 * (d1 - d), q = Q, d = d1;
        }
        return w;
    };
    const double coarse = trapezoid(m), fine = trapezoid(2 * m);
    error = std::abs(fine - coarse) / 3 + 1e-12;
    return fine + (fine - coarse) / 3;
}

}  // namespace

TEST_CASE("the work of every kind of step: the fronts against the path's prefixes") {
    // int Q d(delta) by the fronts (History's `work`, exact for the model) against the trapezoidal
    // rule over the step's prefixes: slip at constant P with Masing's erasure, advances below and
    // above f, receding steps with and without slip, from memories with turning points
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    const double f = 0.5;
    for (int trial = 0; trial < 12; ++trial) {
        CAPTURE(trial);
        const Polynomial n{u(rng)};
        History h(n, f, 1e-13, true);
        to(h, n, 1.4, 0);
        std::vector<std::pair<double, double>> path = {
            {1.4, 0.7 * f * n.P(1.4)},
            {1.4, -0.4 * f * n.P(1.4)},
            {1.8, (2 * u(rng) - 1) * 0.3 * f * n.P(1.8)},
            {2.0, 0.2 * f * n.P(2.0) + 0.8 * (n.P(2.0) - n.P(1.8))},  // the slope k > f: both fronts
            {2.0, (2 * u(rng) - 1) * 0.8 * f * n.P(2.0)},
            {0.8 + 0.9 * u(rng), 0}};  // receding
        path.back().second = (2 * u(rng) - 1) * 0.8 * f * n.P(path.back().first);
        for (const auto& [a1, Q1] : path) {
            if (std::abs(Q1) >= f * n.P(a1)) continue;
            double error = 0;
            const double expected = path_work(h, n, a1, Q1, 64, error);
            const double before = h.state().work;
            to(h, n, a1, Q1);
            CAPTURE(a1);
            CHECK(std::abs(h.state().work - before - expected) <= 4 * error);
            CHECK(error < 1e-5 * f * n.P(2.0) * n.P(2.0));  // the reference is a fine one
        }
    }
}

TEST_CASE("tangential loading and unloading at constant P: Mindlin and Deresiewicz") {
    const Polynomial n;
    const double f = 0.5, a = 2, P = n.P(a), Q1 = 0.6 * f * P;
    History h(n, f, 1e-13);
    to(h, n, a, 0);
    to(h, n, a, Q1);
    // loading: c1/a = sqrt(1 - Q1/(f P))
    CHECK(boundary(h.state(), f) == doctest::Approx(a * std::sqrt(1 - Q1 / (f * P))).epsilon(1e-12));
    CHECK(h.state().slip);
    for (const double Q : {0.4 * f * P, 0.0, -0.3 * f * P}) {
        History u = h;
        to(u, n, a, Q);
        // unloading: c2/a = sqrt(1 - (Q1 - Q)/(2 f P)), reverse slip (-f) outside c2, the loading's c1 kept inside
        const double c2 = a * std::sqrt(1 - (Q1 - Q) / (2 * f * P));
        CHECK(boundary(u.state(), -f) == doctest::Approx(c2).epsilon(1e-12));
        CHECK(coefficient(u.state(), (c2 + a) / 2) == -f);
        CHECK(coefficient(u.state(), 0.99 * c2) == f);
        CHECK(coefficient(u.state(), 0.5 * boundary(h.state(), f)) == 0);
        CHECK(tangential_force(u.state(), n, f) == doctest::Approx(Q).epsilon(1e-12).scale(P));
        CHECK(u.state().slip->sign == -1);
    }
}

TEST_CASE("a fretting cycle closes: after -Q1 and back to Q1 the memory is the first loading's (Masing)") {
    const Polynomial n{0.7};
    const double f = 0.3, a = 1.5, P = n.P(a), Q1 = 0.8 * f * P;
    History h(n, f, 1e-13);
    to(h, n, a, 0);
    to(h, n, a, Q1);
    const rt::HistoryState<double> first = h.state();
    to(h, n, a, -Q1);
    // the reversed loading's memory: -f where the first loading had +f
    for (const double w : {0.3 * a, 0.8 * a, 0.95 * a, 0.999 * a})
        CHECK(coefficient(h.state(), w) == doctest::Approx(-coefficient(first, w)));
    to(h, n, a, 0.5 * Q1);
    to(h, n, a, Q1);
    CHECK(memory_distance(h.state(), first, a) == 0);
    CHECK(h.state().pieces.size() == first.pieces.size());
    CHECK(boundary(h.state(), f) == doctest::Approx(boundary(first, f)).epsilon(1e-12));
    // beyond Q1 the loading goes on as if the cycle had not been
    History once(n, f, 1e-13);
    to(once, n, a, 0);
    to(once, n, a, 0.95 * f * P);
    to(h, n, a, 0.95 * f * P);
    CHECK(boundary(h.state(), f) == doctest::Approx(boundary(once.state(), f)).epsilon(1e-12));
    CHECK_THROWS_AS(to(h, n, a, 1.01 * f * P), rt::HistoryRefusal);
}

TEST_CASE("proportional loading: below f every width sticks with Q/P, above f the edges slip") {
    const Polynomial n;
    const double f = 0.4;
    History below(n, f, 1e-13);
    for (const double a : {0.5, 1.0, 2.0}) to(below, n, a, 0.3 * n.P(a));
    CHECK(below.state().pieces.size() == 1);
    CHECK(below.state().pieces[0].g == doctest::Approx(0.3));
    CHECK_FALSE(below.state().slip);
    // above f after a normal preload P0: Q = k (P - P0) with k > f; the slip zone (c, a] at f,
    // f (P - P(c)) = Q
    History above(n, f, 1e-13);
    to(above, n, 1.0, 0);
    const double P0 = n.P(1.0), k = 0.6, a = 1.4, P = n.P(a), Q = k * (P - P0);
    to(above, n, a, Q);
    CHECK(boundary(above.state(), f) == doctest::Approx(n.width_at(P - Q / f)).epsilon(1e-12));
    CHECK(above.state().slip);
    CHECK(tangential_force(above.state(), n, f) == doctest::Approx(Q).epsilon(1e-12));
    // a normal increase at constant Q: the new widths carry nothing, nothing slips
    History more = above;
    to(more, n, 1.8, Q);
    CHECK(coefficient(more.state(), 1.6) == 0);
    CHECK_FALSE(more.state().slip);
    CHECK(tangential_force(more.state(), n, f) == doctest::Approx(Q).epsilon(1e-12));
}

TEST_CASE("a contact receding at constant Q: the slip zone carries Q, f (P - P(c)) = Q") {
    const Polynomial n{0.2};
    const double f = 0.5, a0 = 2, Q = 0.3 * f * n.P(a0);
    History h(n, f, 1e-13);
    to(h, n, a0, 0);
    to(h, n, a0, Q);
    for (const double a1 : {1.9, 1.6, 1.3}) {
        to(h, n, a1, Q);
        const double P1 = n.P(a1);
        CHECK(boundary(h.state(), f) == doctest::Approx(n.width_at(P1 - Q / f)).epsilon(1e-11));
        CHECK(tangential_force(h.state(), n, f) == doctest::Approx(Q).epsilon(1e-12));
    }
    // below Q = f P the punch slides: refused
    CHECK_THROWS_AS(to(h, n, n.width_at(Q / f) * 0.99, Q), rt::HistoryRefusal);
}

TEST_CASE("receding steps of any slope after any memory agree with the same path in small steps") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    const double f = 0.5;
    for (int trial = 0; trial < 40; ++trial) {
        CAPTURE(trial);
        const Polynomial n{u(rng)};
        History h(n, f, 1e-13);
        // a memory with turning points: loading, partial unloading, a normal increase, reloading
        const double a = 2;
        to(h, n, 1.4, 0);
        double Q = (2 * u(rng) - 1) * 0.8 * f * n.P(1.4);
        to(h, n, 1.4, Q);
        Q = (2 * u(rng) - 1) * 0.8 * f * n.P(1.4);
        to(h, n, 1.4, Q);
        Q += (2 * u(rng) - 1) * 0.5 * f * (n.P(a) - n.P(1.4));
        to(h, n, a, Q);
        Q = (2 * u(rng) - 1) * 0.8 * f * n.P(a);
        to(h, n, a, Q);
        // a receding step to a1 with Q1 inside the cone
        const double a1 = 0.8 + 0.9 * u(rng), P0 = n.P(a), P1 = n.P(a1);
        const double Q1 = (2 * u(rng) - 1) * 0.8 * f * P1;  // the path stays 0.2 f P from sliding
        History big = h;
        to(big, n, a1, Q1);
        CHECK(tangential_force(big.state(), n, f) == doctest::Approx(Q1).epsilon(1e-11).scale(P0));
        // the path in m small steps: the widths leave with their coefficient (no slip), then Q is
        // adjusted at constant P (Mindlin slip); the difference falls like 1/m (measured: by 4.0 for
        // each factor 4 in m), or is rounding (1e-13) where the path passes no event
        double previous = 1;
        for (const int m : {400, 1600}) {
            History small = h;
            for (int i = 1; i <= m; ++i) {
                const double P = P0 + (P1 - P0) * i / m, ai = n.width_at(P);
                const double top = small.state().pieces.back().g;
                to(small, n, ai, small.state().Q - top * (small.state().P - P));
                to(small, n, ai, Q + (Q1 - Q) * i / m);
            }
            const double d = force_distance(big.state(), small.state(), n) / (f * P1);
            CHECK(d < 10.0 / m);
            CHECK((d < 1e-10 || d <= (m == 400 ? 1.0 : previous / 3.5)));
            previous = d;
        }
    }
}

TEST_CASE("refused: a force beyond f P, a stick length that would need unloading") {
    const Polynomial n;
    History h(n, 0.5, 1e-13);
    to(h, n, 1, 0);
    CHECK_THROWS_AS(to(h, n, 1, 0.51), rt::HistoryRefusal);
    h.slip_to(0.6);
    CHECK(boundary(h.state(), 0.5) == 0.6);
    CHECK(h.state().Q == doctest::Approx(0.5 * (n.P(1) - n.P(0.6))));  // then unloading starts from it
    to(h, n, 1, 0.1);
    CHECK(boundary(h.state(), -0.5) == doctest::Approx(n.width_at(n.P(1) - (0.5 * (n.P(1) - n.P(0.6)) - 0.1) / 1.0)));
    to(h, n, 1, 0.5 * (n.P(1) - n.P(0.6)));
    CHECK_THROWS_AS(h.slip_to(0.8), rt::HistoryRefusal);
    h.slip_to(0.3);
    CHECK(boundary(h.state(), 0.5) == 0.3);
}
