#include "punchline/admissibility.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "punchline/compiled_backend.hpp"
#include "punchline/errors.hpp"
#include "punchline/number_format.hpp"
#include "pressure_nodes.hpp"

namespace punchline {

using namespace GiNaC;

std::string AdmissibilityReport::summary() const {
    std::ostringstream os;
    os << "p'(s) >= 0 at " << dforce_points << " points, p >= 0 at " << pressure_points << " points, separation at "
       << separation_points << " points";
    return os.str();
}

std::vector<numeric> separation(ExactBackend& b, const numeric& a, const std::vector<numeric>& xs) {
    // Flamant's kernel (J1 integrated) over the pressure at a alone:
    //   uz(a,x) - uz(a,xL) = -(A/pi) int_xL^xR p(a,t) ln|(x - t)/(t - xL)| dt,
    // which holds for every profile, also for a punch that moves in its frame as a grows (there
    // the growth superposition over p'(s) is not the pressure at a). The quadrature is cut where
    // p has kinks (roundings start, a symmetric power law's apex at the centre): every x shares
    // its nodes, so p is evaluated once per node. Single evaluations at the working precision
    // suffice: where they cancel (nodes ~10^-Digits from an edge) their weights are as small.
    const numeric xl = b.frame_x0(a), A = b.compliance();
    detail::PressureNodes p(b, a);
    const std::vector<numeric>& cuts = p.cuts();
    const numeric zl = b.gap_at(a, xl), pi = ex_to<numeric>(Pi.evalf());
    std::vector<numeric> h;
    for (const numeric& x : xs) {
        numeric total = 0;
        for (size_t i = 0; i + 1 < cuts.size(); ++i)
            total +=
                tanh_sinh([&](const numeric& t) { return p(t).value_or(0) * log(abs((x - t) / (t - xl))); }, cuts[i],
                          cuts[i + 1], numeric(10).power(-10), 8, false);  // a sign test: ~8 digits suffice
        h.push_back(-A / pi * total + (b.gap_at(a, x) - zl));
    }
    return h;
}

AdmissibilityReport check_contact(ExactBackend& b, const numeric& a, int samples) {
    AdmissibilityReport r;
    b.check_admissible(a, samples);
    r.dforce_points = samples;
    const numeric xl = b.frame_x0(a);
    const auto show = [](const numeric& v) { return short_number(v); };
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
    // punch's corner: there is no punch face beyond it to touch)
    const Profile& prof = b.derivation().profile();
    const int side = std::max(4, samples / 4);
    std::vector<numeric> xs;
    for (int i = 1; i <= side; ++i) {
        if (prof.left == Edge::smooth) xs.push_back(xl - a * numeric(i, side));
        if (prof.right == Edge::smooth) xs.push_back(xl + a + a * numeric(i, side));
    }
    const std::vector<numeric> h = separation(b, a, xs);
    for (size_t i = 0; i < xs.size(); ++i) {
        if (!h[i].is_positive())
            throw AdmissibilityError("the surface penetrates the punch at x = " + show(xs[i]) + " (a = " + show(a) +
                                     "): gap " + show(h[i]) + " <= 0, the separation condition fails");
        ++r.separation_points;
    }
    return r;
}

std::optional<std::string> compiled_contact_problem(const CompiledBackend& b, double a, int samples, bool contact) {
    const auto show = [](double v) { return short_number(v); };
    const std::string at = " (a = " + show(a) + ")";
    if (!b.has_contact(a))
        return "no contact of length a = " + show(a) + ": the interval of '" + b.derivation().profile().unknown->name +
               "' is empty there, the punch carries no load";
    const double P = b.force(a);
    if (!std::isfinite(P)) return "P(a) = " + show(P) + " at a = " + show(a) + ": the fields are not finite";
    // p'(s) at the cells' midpoints, as ExactBackend::check_admissible
    std::vector<double> s, v;
    for (int i = 0; i < samples; ++i)
        if (const double si = a * (2 * i + 1) / (2.0 * samples); b.has_contact(si)) s.push_back(si);
    double largest = 0;
    for (const double si : s) v.push_back(b.dforce(si)), largest = std::max(largest, std::abs(v.back()));
    for (size_t i = 0; i < s.size(); ++i) {
        if (!std::isfinite(v[i])) return "p'(s) = " + show(v[i]) + " at s = " + show(s[i]) + at + ": not finite";
        if (v[i] < -1e-12 * largest)
            return "p'(s) = " + show(v[i]) + " < 0 at s = " + show(s[i]) + at +
                   ": the flat-punch density must be >= 0, the contact assumption fails";
    }
    if (!(P > 0))
        return "P(a) = " + show(P) + " at a = " + show(a) +
               ": the punch carries no load at this contact length (no contact of this length)";
    const Profile& prof = b.derivation().profile();
    if (prof.left == Edge::smooth && prof.right == Edge::smooth && !prof.unknown) {
        const auto [kl, kr] = b.edge_factors(a);
        if (!(std::abs(kl - kr) <= 1e-8 * P / std::sqrt(a)))
            return "'edges smooth smooth' cannot hold at a = " + show(a) + ": the edge factors differ (K_left - " +
                   "K_right = " + show(kl - kr) + "); add a 'solve' unknown that makes them equal";
    }
    if (!contact) return std::nullopt;
    const double xl = b.frame_x0(a);
    std::vector<double> x(static_cast<size_t>(samples)), p(static_cast<size_t>(samples));
    for (int i = 0; i < samples; ++i) x[size_t(i)] = xl + a * (2 * i + 1) / (2.0 * samples);
    b.pressure_line(a, x.data(), p.data(), x.size());
    double pmax = 0;
    for (const double pi : p) pmax = std::max(pmax, std::abs(pi));
    for (size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(p[i])) return "p = " + show(p[i]) + " at x = " + show(x[i]) + at + ": not finite";
        if (p[i] < -pmax * 1e-12)
            return "p = " + show(p[i]) + " < 0 at x = " + show(x[i]) + at + ": the contact assumption fails";
    }
    // separation beyond each smooth edge, at the points check_contact takes
    const int side = std::max(4, samples / 4);
    std::vector<double> xs;
    for (int i = 1; i <= side; ++i) {
        if (prof.left == Edge::smooth) xs.push_back(xl - a * i / side);
        if (prof.right == Edge::smooth) xs.push_back(xl + a + a * i / side);
    }
    std::vector<double> h(xs.size());
    b.separation_line(a, xs.data(), xs.size(), h.data());
    for (size_t i = 0; i < xs.size(); ++i)
        if (!(h[i] > 0))
            return "the surface penetrates the punch at x = " + show(xs[i]) + at + ": gap " + show(h[i]) +
                   " <= 0, the separation condition fails";
    return std::nullopt;
}

std::vector<AdmissibilityReport> check_lengths(const Profile& p, const ValueMap& values,
                                               const std::vector<numeric>& lengths, int samples) {
    Derivation d(p, values);
    ExactBackend b(d, values, 17);
    std::vector<AdmissibilityReport> reports;
    for (const numeric& a : lengths) reports.push_back(check_contact(b, a, samples));
    return reports;
}

}  // namespace punchline
