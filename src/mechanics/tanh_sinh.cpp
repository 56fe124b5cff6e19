#include <cln/cln.h>

#include <stdexcept>

#include "punchline/mechanics.hpp"

namespace punchline {

using namespace GiNaC;

numeric tanh_sinh(const std::function<numeric(const numeric&)>& f, const numeric& lo, const numeric& hi,
                  const std::optional<numeric>& tolerance, int levels, bool strict) {
    if (lo == hi) return 0;
    const numeric L = hi - lo;
    const numeric half_pi = ex_to<numeric>((Pi / 2).evalf());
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
        const numeric x = half_pi * sinh(u);
        const numeric e = exp(-2 * abs(x));
        const numeric near = 1 / (1 + 1 / e), far = 1 / (1 + e);  // s and 1 - s for the nearer end
        const numeric w = half_pi * cosh(u) * 2 * near * far;
        if (w.is_zero()) return numeric(0);
        const numeric off = exact(L * near);
        const numeric t = x.is_negative() ? elo + off : ehi - off;
        return w * f(t);
    };
    numeric h = 1;
    numeric sum = term(0);
    for (numeric u = h; u <= umax; u += h) sum += term(u) + term(-u);
    numeric estimate = L * h * sum;
    for (int level = 1; level <= levels; ++level) {
        h /= 2;
        for (numeric u = h; u <= umax; u += 2 * h) sum += term(u) + term(-u);
        const numeric next = L * h * sum;
        if (level >= 3 && abs(next - estimate) <= tol * abs(next)) return next;
        estimate = next;
    }
    if (!strict) return estimate;
    throw std::runtime_error("tanh-sinh quadrature did not converge");
}

}  // namespace punchline
