#include "punchline/admissibility.hpp"

#include <map>
#include <sstream>

#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"

namespace punchline {

using namespace GiNaC;

std::string AdmissibilityReport::summary() const {
    std::ostringstream os;
    os << "p'(s) >= 0 at " << dforce_points << " points, p >= 0 at " << pressure_points
       << " points, separation at " << separation_points << " points";
    return os.str();
}

AdmissibilityReport check_contact(ExactBackend& b, const numeric& a, int samples) {
    AdmissibilityReport r;
    b.check_admissible(a, samples);
    r.dforce_points = samples;
    const numeric xl = b.frame_x0(a);
    const auto show = short_number;
    numeric pmax = 0;
    std::vector<std::pair<numeric, numeric>> ps;
    for (int i = 0; i < samples; ++i) {
        const numeric x = xl + a * numeric(2 * i + 1, 2 * samples);
        const numeric p = b.pressure_at(a, x);
        pmax = std::max(pmax, abs(p));
        ps.emplace_back(x, p);
    }
    for (const auto& [x, p] : ps)
        if (p < -pmax * numeric(10).power(-12))
            throw AdmissibilityError("p = " + show(p) + " < 0 at x = " + show(x) + " (a = " + show(a) +
                                     "): the contact assumption fails");
    r.pressure_points = samples;
    // separation: sampled on a contact length beyond each smooth edge (a square edge is the
    // punch's corner: there is no punch face beyond it to touch). The displacement comes from the
    // growth superposition of flat punches (THEORY 2, J20 generalised to contacts that move):
    //   uz(a,x) - uz(a,xL) = -(A/pi) int_0^a p'(s) [g(x; s) - g(xL; s)] ds,
    //   g(x; s) = arccosh(|2x - l - r|/(r - l)) outside the contact (l, r) of length s, 0 inside,
    // which needs p'(s) only: checking a pressure-only job does not derive the potential.
    const numeric zl = b.gap_at(a, xl);
    const int side = std::max(4, samples / 4);
    const Profile& prof = b.derivation().profile();
    const numeric A = b.compliance();
    std::vector<numeric> cuts = {0};
    for (const numeric& c : b.dforce_breakpoints(a)) cuts.push_back(c);
    cuts.push_back(a);
    auto g = [&](const numeric& x, const numeric& s) {
        const numeric l = b.frame_x0(s), rr = l + s;
        if (x > l && x < rr) return numeric(0);
        const numeric u = abs(2 * x - l - rr) / s;
        if (u <= 1) return numeric(0);
        // arccosh(u) = log(u + sqrt((u - 1)(u + 1))): CLN's acosh divides by zero for some real u > 1
        return log(u + sqrt((u - 1) * (u + 1)));
    };
    // p'(s) does not depend on x: the same quadrature nodes serve every x, evaluated once. For a
    // 'solve' profile p'(s) = 0 below where its solve interval opens (no contact of that length),
    // and the quadrature's nodes crowd towards that width (a cut): within 1e-12 s of it the
    // unknown is not resolved at the working precision, and p'(s) -> 0 there, so those widths
    // carry nothing this sign test can see.
    const numeric opening_margin = numeric(1, 1000000000000);
    std::map<numeric, numeric, std::less<>> dforce_at;
    auto dforce = [&](const numeric& s) {
        if (auto it = dforce_at.find(s); it != dforce_at.end()) return it->second;
        return dforce_at[s] = b.solvable(s, opening_margin) ? b.dforce_once(s) : numeric(0);
    };
    auto uz = [&](const numeric& x) {
        numeric total = 0;
        for (size_t i = 0; i + 1 < cuts.size(); ++i) {
            if (!(cuts[i] < cuts[i + 1])) continue;
            total += tanh_sinh(
                [&](const numeric& s) {
                    const numeric ps = dforce(s);  // 0 where the solve interval is empty: no frame there
                    return ps.is_zero() ? ps : ps * (g(x, s) - g(xl, s));
                },
                cuts[i], cuts[i + 1], numeric(10).power(-10), 8, false);  // a sign test: ~8 digits suffice
        }
        return -A / ex_to<numeric>(Pi.evalf()) * total;
    };
    for (int i = 1; i <= side; ++i) {
        std::vector<numeric> xs;
        if (prof.left == Edge::smooth) xs.push_back(xl - a * numeric(i, side));
        if (prof.right == Edge::smooth) xs.push_back(xl + a + a * numeric(i, side));
        for (const numeric& x : xs) {
            const numeric h = uz(x) + (b.gap_at(a, x) - zl);
            if (!h.is_positive())
                throw AdmissibilityError("the surface penetrates the punch at x = " + show(x) + " (a = " + show(a) +
                                         "): gap " + show(h) + " <= 0, the separation condition fails");
            ++r.separation_points;
        }
    }
    return r;
}

}  // namespace punchline
