#include "master_integrals.hpp"

namespace punchline::detail {

using namespace GiNaC;

ex wallis(int m, const ex& b, const ex& v) {
    const ex sn = sqrt(b / v), cs = sqrt(1 - b / v);
    ex W = acos(sn);
    for (int k = 1; k <= m; ++k) W = numeric(2 * k - 1, 2 * k) * W + pow(sn, 2 * k - 1) * cs / (2 * k);
    return W;
}

ex abel_moment(int k, const ex& b, const ex& v) { return 2 * pow(v, k + 1) * wallis(k + 1, b, v); }

ex edge_moment(int k, const ex& b, const ex& a) { return 2 * pow(a, k) * wallis(k, b, a); }

}  // namespace punchline::detail
