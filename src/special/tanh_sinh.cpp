#include <cln/cln.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "punchline/special.hpp"

namespace punchline {

using namespace GiNaC;

namespace {

// The rule's nodes for |u| on (0, 1): the distance to the nearer end and the weight. They depend on
// Digits and u only, and every integral at a precision uses the same ones: computed once per thread
// (sinh, cosh and exp at the working precision are most of a quadrature of cheap integrands).
struct Node {
    numeric near, weight;
};

const Node& node(const numeric& u, const numeric& half_pi) {
    static thread_local std::map<std::pair<long, long>, Node> cache;
    const numeric scaled = u * 1048576;  // u is a multiple of 2^-levels, levels <= 20
    const bool keyed = scaled.is_integer();
    const std::pair<long, long> key{Digits, keyed ? scaled.to_long() : 0};
    if (keyed)
        if (auto it = cache.find(key); it != cache.end()) return it->second;
    const numeric x = half_pi * sinh(u);
    const numeric e = exp(-2 * abs(x));
    const numeric near = 1 / (1 + 1 / e), far = 1 / (1 + e);  // s and 1 - s for the nearer end
    Node n{near, half_pi * cosh(u) * 2 * near * far};
    static thread_local Node unkeyed;
    if (!keyed) return unkeyed = n;
    return cache.emplace(key, n).first->second;
}

}  // namespace

numeric tanh_sinh(const std::function<numeric(const numeric&)>& f, const numeric& lo, const numeric& hi,
                  const std::optional<numeric>& tolerance, int levels, bool strict, const numeric& scale,
                  numeric* magnitude_out) {
    if (lo == hi) return 0;
    const numeric L = hi - lo;
    const numeric half_pi = pi_value() / 2;
    const numeric tol = tolerance ? *tolerance : numeric(10).power(numeric(-static_cast<long>(Digits) + 12));
    // Nodes are exact rationals (lo, hi are made exact too): a node 1e-60 from a square contact edge
    // stays distinct from the edge, and the closed forms see t - edge exactly.
    auto exact = [](const numeric& v) { return numeric(cln::rational(cln::the<cln::cl_R>(v.to_cl_N()))); };
    const numeric elo = exact(lo), ehi = exact(hi);
    // nodes t = lo + L s(x), s = 1/(1 + exp(-2x)), x = (pi/2) sinh(u); ds/du = (pi/2) cosh(u) 2 s (1 - s).
    // The distance to the nearer end is computed directly (L/(1 + exp(2|x|))), so nodes next to a
    // singular end keep their relative precision.
    const numeric umax = asinh(numeric(12, 10) * numeric(static_cast<long>(Digits)) / half_pi) + 1;
    auto term = [&](const numeric& u) {
        const Node& n = node(abs(u), half_pi);
        if (n.weight.is_zero()) return numeric(0);
        const numeric off = exact(L * n.near);
        const numeric t = u.is_negative() ? elo + off : ehi - off;
        return n.weight * f(t);
    };
    numeric h = 1;
    numeric sum = 0, magnitude = 0;  // magnitude: of int |f|, the scale when `scale` is negative
    auto add = [&](const numeric& u) {
        const numeric v = term(u);
        sum += v;
        magnitude += abs(v);
    };
    add(0);
    for (numeric u = h; u <= umax; u += h) add(u), add(-u);
    numeric estimate = L * h * sum;
    for (int level = 1; level <= levels; ++level) {
        h /= 2;
        for (numeric u = h; u <= umax; u += 2 * h) add(u), add(-u);
        const numeric next = L * h * sum, floor = scale.is_negative() ? abs(L * h * magnitude) : scale;
        if (magnitude_out) *magnitude_out = abs(L * h * magnitude);
        if (level >= 3 && abs(next - estimate) <= tol * std::max(abs(next), floor)) return next;
        estimate = next;
    }
    if (!strict) return estimate;
    throw std::runtime_error("tanh-sinh quadrature did not converge");
}

}  // namespace punchline
