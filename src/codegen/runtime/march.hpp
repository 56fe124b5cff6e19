// The shape of the surface marches, written once for every number type: the double back end
// (mechanics_double.hpp: graded Gauss panels, tables) and the exact one (src/mechanics/
// exact_mechanics.cpp: tanh-sinh at rising precision) differ in how they integrate a piece, not in
// how a line is split, ordered and summed.
//   A displacement line: the points left of, inside and right of the contact [xl, xr]. Inside,
//     the gap relation; each side marched outwards from its edge, a piece from each point to the next.
//   A force line: the points by their position in the contact, a piece from each to the next, summed.
// A march's pieces come from a callable pieces(start, ends, m, I): I[k] = the integral from
// ends[k - 1] to ends[k] (ends[-1] = start; either direction, signed), so that a back end can take
// many pieces together (the double one shares quadrature lines among them). T needs <, +, -, and
// abs found by argument-dependent lookup or from std.
// Standard C++17 only. Include guard, not #pragma once: the text is pasted into exported headers.
#ifndef PUNCHLINE_RUNTIME_MARCH
#define PUNCHLINE_RUNTIME_MARCH

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace punchline_runtime {

// Whether x[0 .. n-1] is in increasing order (NaN never is).
template <class T>
bool in_order(const T* x, size_t n) {
    bool ordered = n == 0 || x[0] == x[0];
    for (size_t i = 1; i < n; ++i) ordered &= x[i - 1] <= x[i];
    return ordered;
}

// Points per chunk of the marches' stack buffers: 8 KiB of T each (1024 doubles).
template <class T>
constexpr size_t march_chunk = 8192 / sizeof(T);

// Where a line's points lie against the contact [xl, xr]: the sides are 0 (left) and 1 (right).
template <class T>
struct LineSides {
    bool ordered = false;  // in increasing order: left [0, i0), inside [i0, i1), right [i1, n)
    size_t i0 = 0, i1 = 0;
    size_t count[2] = {0, 0};   // how many points on each side
    T reach[2] = {T(0), T(0)};  // the farthest one's distance from its edge
    bool inside(const T& x, const T& xl, const T& xr) const { return !(x < xl) && !(xr < x); }
};

template <class T>
LineSides<T> split_line(const T* xs, size_t n, const T& xl, const T& xr) {
    LineSides<T> s;
    s.ordered = in_order(xs, n);
    if (s.ordered) {  // most lines: two bisections
        s.i0 = size_t(std::partition_point(xs, xs + n, [&](const T& x) { return x < xl; }) - xs);
        s.i1 = size_t(std::partition_point(xs + s.i0, xs + n, [&](const T& x) { return !(xr < x); }) - xs);
        s.count[0] = s.i0, s.count[1] = n - s.i1;
        if (s.i0) s.reach[0] = xl - xs[0];
        if (s.i1 < n) s.reach[1] = xs[n - 1] - xr;
        return s;
    }
    for (size_t i = 0; i < n; ++i) {
        if (xs[i] < xl) ++s.count[0], s.reach[0] = std::max(s.reach[0], T(xl - xs[i]));
        else if (xr < xs[i]) ++s.count[1], s.reach[1] = std::max(s.reach[1], T(xs[i] - xr));
    }
    return s;
}

// The gap relation at the points inside the contact: u(x) = -(gap(x) - gap(xl)) (zl = gap(xl)),
// the gap by gap(local, z, m) at m local positions x - x0, a chunk at a time (no allocation).
template <class T, class Gap>
void gap_relation(const T* xs, size_t n, const LineSides<T>& s, const T& xl, const T& xr, const T& x0, const T& zl,
                  const Gap& gap, T* out) {
    constexpr size_t chunk = march_chunk<T>;
    T local[chunk], z[chunk];
    if (s.ordered) {  // the inside is a range
        for (size_t start = s.i0; start < s.i1; start += chunk) {
            const size_t m = std::min(chunk, s.i1 - start);
            for (size_t j = 0; j < m; ++j) local[j] = xs[start + j] - x0;
            gap(static_cast<const T*>(local), static_cast<T*>(z), m);
            for (size_t j = 0; j < m; ++j) out[start + j] = -(z[j] - zl);
        }
        return;
    }
    size_t index[chunk], m = 0;
    auto flush = [&] {
        gap(static_cast<const T*>(local), static_cast<T*>(z), m);
        for (size_t j = 0; j < m; ++j) out[index[j]] = -(z[j] - zl);
        m = 0;
    };
    for (size_t i = 0; i < n; ++i) {
        if (!s.inside(xs[i], xl, xr)) continue;
        local[m] = xs[i] - x0, index[m++] = i;
        if (m == chunk) flush();
    }
    if (m) flush();
}

// A side's march outwards from its edge: the points side[k] (indices into xs) are put in outward
// order (a line in order is so on the right and reversed on the left; sorted only if neither), and
// out[side[k]] = start + the pieces from the edge to xs[side[k]].
template <class T, class Pieces>
void march_side(const T* xs, std::vector<size_t>& side, bool right, const T& edge, const T& start, const Pieces& pieces,
                T* out) {
    auto outwards = [&](size_t i, size_t j) { return right ? xs[i] < xs[j] : xs[j] < xs[i]; };
    if (!right && std::is_sorted(side.rbegin(), side.rend(), outwards)) std::reverse(side.begin(), side.end());
    if (!std::is_sorted(side.begin(), side.end(), outwards)) std::sort(side.begin(), side.end(), outwards);
    if (side.empty()) return;
    std::vector<T> ends(side.size()), I(side.size());
    for (size_t k = 0; k < side.size(); ++k) ends[k] = xs[side[k]];
    pieces(edge, static_cast<const T*>(ends.data()), side.size(), I.data());
    T value = start;
    for (size_t k = 0; k < side.size(); ++k) out[side[k]] = value = value + I[k];
}

// The integral from `from` to each point's position(i) (i < n; monotone in the line's order, so
// that a line in order needs no sort): 0 for positions at or before `from`, else the pieces from
// each position to the next, summed with Neumaier's compensation, a chunk of points at a time.
template <class T, class Position, class Pieces>
void march_through(size_t n, bool ordered, const Position& position, const T& from, const Pieces& pieces, T* out) {
    using std::abs;
    size_t first = 0;
    std::vector<size_t> order;
    if (ordered)
        while (first < n && !(from < position(first))) out[first++] = T(0);
    else
        for (size_t i = 0; i < n; ++i) {
            out[i] = T(0);
            if (from < position(i)) order.push_back(i);
        }
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return position(i) < position(j); });
    const size_t count = ordered ? n - first : order.size();
    auto point = [&](size_t j) { return ordered ? first + j : order[j]; };
    constexpr size_t chunk = march_chunk<T>;
    T ends[chunk], value[chunk];
    T at = from, sum = T(0), carry = T(0);
    for (size_t c = 0; c < count; c += chunk) {
        const size_t m = std::min(chunk, count - c);
        for (size_t j = 0; j < m; ++j) ends[j] = position(point(c + j));
        pieces(at, static_cast<const T*>(ends), m, static_cast<T*>(value));
        for (size_t j = 0; j < m; ++j) {
            const T v = value[j], t = sum + v;
            carry = carry + (abs(v) <= abs(sum) ? (sum - t) + v : (v - t) + sum);
            sum = t;
            out[point(c + j)] = sum + carry;
        }
        at = ends[m - 1];
    }
}

// A march's pieces one at a time: piece(from, to), to on either side of from.
template <class Piece>
auto piece_by_piece(const Piece& piece) {
    return [piece](const auto& start, const auto* ends, size_t m, auto* I) {
        auto at = start;
        for (size_t k = 0; k < m; at = ends[k++]) I[k] = piece(at, ends[k]);
    };
}

}  // namespace punchline_runtime

#endif  // PUNCHLINE_RUNTIME_MARCH
