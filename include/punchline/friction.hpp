// The state of friction after a load history, its memory (theory.md §6): the flat punches of widths
// in (width[k], width[k+1]] carry the tangential coefficient g[k], |g[k]| <= f, so that
//   q(x) = sum_k g_k (p(w_k+1, x) - p(w_k, x)),   Q = sum_k g_k (P(w_k+1) - P(w_k)),
// and every other field alike (runtime/coulomb.hpp). Below width[0] and above the last width the
// coefficient is 0. Every field that depends on the tangential load reads this record, on either
// back end (GiNaC numbers or doubles).
#pragma once

#include <cstddef>
#include <vector>

namespace punchline {

template <class R>
struct FrictionMemory {
    std::vector<R> width;  // increasing; empty: no tangential load
    std::vector<R> g;      // one fewer than width
    std::size_t pieces() const { return g.size(); }
    bool empty() const { return g.empty(); }
    // monotonic tangential loading to stick length a* with friction f after normal loading to a
    static FrictionMemory monotonic(const R& a, const R& astar, const R& f) { return {{astar, a}, {f}}; }
};

}  // namespace punchline
