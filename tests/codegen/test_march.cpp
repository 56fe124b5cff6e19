// runtime/march.hpp, the shape both back ends' surface marches share, for doubles and for GiNaC
// numerics: how a line is split against the contact, that each side is marched outwards a piece from
// each point to the next (whatever the line's order), the values it sums, and the compensated sum of
// a force line.
#include <doctest/doctest.h>
#include <ginac/ginac.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "../../src/codegen/runtime/march.hpp"

namespace rt = punchline_runtime;
using GiNaC::numeric;

namespace {

// A line about the contact [-1, 2]: both sides, inside, both edges, a repeated point.
template <class T>
std::vector<T> line() {
    return {T(-7), T(-3), T(-3), T(-1), T(0), T(1) / T(2), T(2), T(5), T(11), T(40)};
}

// The same points in another order (the values must come out the same, point by point).
template <class T>
std::vector<T> shuffled(const std::vector<T>& x) {
    std::vector<T> s;
    for (size_t i : {7, 2, 9, 0, 4, 1, 8, 5, 3, 6}) s.push_back(x[i]);
    return s;
}

// G(x) = x^3 - 2x: a march of its differences gives start + G(x) - G(edge) at every point.
template <class T>
T antiderivative(const T& x) {
    return x * x * x - T(2) * x;
}

// march_side on both sides of [-1, 2] with pieces recorded; checks every piece goes outwards from
// the last point (or the edge) to the next, and the values. Returns the values.
template <class T>
std::vector<T> marched(const std::vector<T>& xs) {
    const T xl(-1), xr(2), start(3);
    const rt::LineSides<T> sides = rt::split_line(xs.data(), xs.size(), xl, xr);
    std::vector<size_t> side[2];
    for (size_t i = 0; i < xs.size(); ++i)
        if (!sides.inside(xs[i], xl, xr)) side[xs[i] < xl ? 0 : 1].push_back(i);
    std::vector<T> out(xs.size(), T(-99));
    for (int s = 0; s < 2; ++s) {
        const bool right = s == 1;
        const T edge = right ? xr : xl;
        std::vector<std::pair<T, T>> asked;
        auto piece = [&](const T& from, const T& to) {
            asked.push_back({from, to});
            return antiderivative(to) - antiderivative(from);
        };
        rt::march_side(xs.data(), side[s], right, edge, start, rt::piece_by_piece(piece), out.data());
        REQUIRE(asked.size() == side[s].size());
        T at = edge;
        for (const auto& [from, to] : asked) {
            CHECK(from == at);
            CHECK(!(right ? to < from : from < to));  // outwards, never back
            at = to;
        }
        for (size_t i : side[s]) CHECK(out[i] == start + antiderivative(xs[i]) - antiderivative(edge));
    }
    for (size_t i = 0; i < xs.size(); ++i)
        if (sides.inside(xs[i], xl, xr)) CHECK(out[i] == T(-99));  // the march leaves the inside alone
    return out;
}

template <class T>
void check_sides() {
    const std::vector<T> x = line<T>(), y = shuffled(x);
    const T xl(-1), xr(2);
    const rt::LineSides<T> s = rt::split_line(x.data(), x.size(), xl, xr),
                           u = rt::split_line(y.data(), y.size(), xl, xr);
    CHECK(s.ordered);
    CHECK(!u.ordered);
    CHECK(s.i0 == 3);  // -7, -3, -3 left; -1 .. 2 inside (edges included); 5, 11, 40 right
    CHECK(s.i1 == 7);
    for (const rt::LineSides<T>& t : {s, u}) {
        CHECK(t.count[0] == 3);
        CHECK(t.count[1] == 3);
        CHECK(t.reach[0] == T(6));
        CHECK(t.reach[1] == T(38));
    }
    // the gap relation at the points inside only, from their local positions
    for (const std::vector<T>* pts : {&x, &y}) {
        const rt::LineSides<T> t = rt::split_line(pts->data(), pts->size(), xl, xr);
        std::vector<T> out(pts->size(), T(-99));
        const T x0(-1), zl(5);
        auto gap = [&](const T* local, T* z, size_t m) {
            for (size_t j = 0; j < m; ++j) z[j] = local[j] * local[j];
        };
        rt::gap_relation(pts->data(), pts->size(), t, xl, xr, x0, zl, gap, out.data());
        for (size_t i = 0; i < pts->size(); ++i) {
            const T& p = (*pts)[i];
            CHECK(out[i] == (t.inside(p, xl, xr) ? T(-((p - x0) * (p - x0) - zl)) : T(-99)));
        }
    }
    // each side outwards, in either order of the line: the same value at each point
    const std::vector<T> a = marched(x), b = marched(y), b_back = shuffled(a);
    for (size_t i = 0; i < b.size(); ++i) CHECK(b[i] == b_back[i]);
}

}  // namespace

TEST_CASE("a line's sides and their marches outwards, doubles and numerics") {
    check_sides<double>();
    check_sides<numeric>();
}

TEST_CASE("a NaN point makes a line not in order, and lies on no side") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> x = {-3, nan, 5};
    const rt::LineSides<double> s = rt::split_line(x.data(), x.size(), -1.0, 2.0);
    CHECK(!s.ordered);
    CHECK(s.count[0] == 1);
    CHECK(s.count[1] == 1);
    CHECK(s.inside(nan, -1.0, 2.0));  // the gap relation gives it NaN, as the fields do
    CHECK(!rt::in_order(&x[1], 1));
}

TEST_CASE("march_through: 0 up to `from`, positions clamped, each piece once, in either order") {
    for (const bool reverse : {false, true}) {
        std::vector<double> xs = {-2, 0, 0.5, 1, 1, 3, 9};  // position: clamped to [0, 3]
        if (reverse) std::reverse(xs.begin(), xs.end());
        auto position = [&](size_t i) { return std::min(std::max(xs[i], 0.0), 3.0); };
        std::vector<std::pair<double, double>> asked;
        auto piece = [&](double from, double to) {
            asked.push_back({from, to});
            return to * to - from * from;
        };
        std::vector<double> out(xs.size(), -99);
        rt::march_through(xs.size(), rt::in_order(xs.data(), xs.size()), position, 0.0, rt::piece_by_piece(piece),
                          out.data());
        for (size_t i = 0; i < xs.size(); ++i) CHECK(out[i] == position(i) * position(i));
        REQUIRE(asked.size() == 5);  // 0.5, 1, 1, 3, 3: the points past `from`
        for (size_t k = 0; k < asked.size(); ++k) {
            CHECK(asked[k].first == (k ? asked[k - 1].second : 0.0));
            CHECK(asked[k].first <= asked[k].second);
        }
    }
}

TEST_CASE("march_through sums its pieces with compensation") {
    // 1 and then 20000 pieces of 1e-16 each: a plain sum stays at 1 (each is below half an ulp of 1)
    const size_t n = 20001;
    auto position = [](size_t i) { return double(i + 1); };
    auto piece = [](double from, double) { return from == 0 ? 1.0 : 1e-16; };
    std::vector<double> out(n);
    rt::march_through(n, true, position, 0.0, rt::piece_by_piece(piece), out.data());
    CHECK(out[0] == 1.0);
    CHECK(std::abs(out[n - 1] - (1 + 2e-12)) <= 4e-16);
    CHECK(out[n - 1] > 1 + 1.9e-12);
}
