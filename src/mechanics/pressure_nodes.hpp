// Internal to src/mechanics: the pressure at quadrature nodes over one contact.
#pragma once

#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include "punchline/exact_backend.hpp"

namespace punchline::detail {

// p(len, t) at the nodes of quadratures over the contact of length len, cut at its edges, its
// centre and the pressure's kinks (`cuts`, sorted). Tanh-sinh nodes come within ~10^-Digits of a cut, where
// the closed forms take the point for the edge (or for a wedge's apex: log 0): nodes within
// 10^-(Digits - 6) len of a cut are left out, what they carry (~ sqrt of that distance for a
// square edge's inverse square root, or less once that root is taken out) being below the
// quadratures' tolerance: nullopt there. Values are kept, so that quadratures sharing nodes
// evaluate each once.
class PressureNodes {
public:
    PressureNodes(ExactBackend& b, const GiNaC::numeric& len) : b_(b), len_(len) {
        const GiNaC::numeric x0 = b.frame_x0(len);
        cuts_ = {x0, x0 + len / 2, x0 + len};  // the centre: a symmetric power law's apex (|x|^(alpha-1) in p)
        for (const GiNaC::numeric& k : b.pressure_kinks(len)) cuts_.push_back(k);
        std::sort(cuts_.begin(), cuts_.end());
        cuts_.erase(std::unique(cuts_.begin(), cuts_.end()), cuts_.end());
        too_close_ = len * GiNaC::numeric(10).power(-static_cast<long>(GiNaC::Digits) + 6);
    }
    const std::vector<GiNaC::numeric>& cuts() const { return cuts_; }
    std::optional<GiNaC::numeric> operator()(const GiNaC::numeric& t) {
        if (auto it = at_.find(t); it != at_.end()) return it->second;
        const bool unresolved =
            std::any_of(cuts_.begin(), cuts_.end(), [&](const GiNaC::numeric& c) { return abs(t - c) < too_close_; });
        return at_[t] = unresolved ? std::nullopt : std::optional<GiNaC::numeric>(b_.pressure_once(len_, t));
    }

private:
    ExactBackend& b_;
    GiNaC::numeric len_, too_close_;
    std::vector<GiNaC::numeric> cuts_;
    std::map<GiNaC::numeric, std::optional<GiNaC::numeric>, std::less<>> at_;
};

}  // namespace punchline::detail
