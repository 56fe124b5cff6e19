// Gauss-Legendre nodes and weights on [0, 1] (Newton's iteration on P_n; computed once per n).
#pragma once

#include <utility>
#include <vector>

namespace punchline {

struct QuadratureRule {
    std::vector<double> nodes, weights;
};

const QuadratureRule& gauss_legendre01(int n);

}  // namespace punchline
