#include "gauss_legendre.hpp"

#include <cmath>
#include <map>
#include <mutex>

namespace punchline {

namespace {

QuadratureRule compute(int n) {
    QuadratureRule r;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < n; ++i) {
        double x = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;  // Tricomi's first guess, then Newton
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const double step = p1 / dp;
            x -= step;
            if (std::abs(step) < 1e-16) break;
        }
        r.nodes.push_back((1 - x) / 2);
        r.weights.push_back(1 / ((1 - x * x) * dp * dp));  // 2/((1-x^2) P'^2), halved for [0, 1]
    }
    return r;
}

}  // namespace

const QuadratureRule& gauss_legendre01(int n) {
    // the rules the backends use, built once without a lock on the hot path (threads share them)
    static const QuadratureRule r16 = compute(16), r24 = compute(24);
    if (n == 16) return r16;
    if (n == 24) return r24;
    static std::map<int, QuadratureRule> rules;
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    if (auto it = rules.find(n); it == rules.end()) rules.emplace(n, compute(n));
    return rules.at(n);
}

}  // namespace punchline
