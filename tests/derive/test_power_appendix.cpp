// The paper's appendix for the power profile C x^alpha (A.4-A.9), and its agreement with the
// master-integral route at integer alpha (two independent derivations of the same solution).
#include <doctest/doctest.h>

#include <sstream>

#include "punchline/special.hpp"
#include "support/engine.hpp"

using namespace GiNaC;
using punchline::hyp2f1;

namespace {

// The appendix formulas, typed here from theory.md §4 (not from the engine).
struct Appendix {
    numeric A, alpha, C, a;
    ex P() const { return sqrt(Pi) * tgamma(alpha + numeric(1, 2)) / (A * tgamma(alpha)) * C * pow(a, alpha); }
    ex dP(const numeric& s) const {
        return sqrt(Pi) * alpha * C * tgamma(alpha + numeric(1, 2)) / (A * tgamma(alpha)) * pow(s, alpha - 1);
    }
    ex p(const numeric& x) const {
        return P() * 2 * alpha / (Pi * a) * sqrt((a - x) / x) * hyp2f1(1, 1 - alpha, numeric(3, 2), (a - x) / a);
    }
    ex phi(const numeric& w) const { return I * P() / (2 * Pi * w) * hyp2f1(alpha, numeric(1, 2), alpha + 1, a / w); }
    // A.9 as a sum of two 2F1 terms (d/dw of A.8 with d/dz 2F1 = (ab/c) 2F1(a+1, b+1; c+1; z))
    ex dphi(const numeric& w) const {
        return -I * P() / (2 * Pi * w * w) *
               (hyp2f1(alpha, numeric(1, 2), alpha + 1, a / w) +
                a / w * alpha / (2 * (alpha + 1)) * hyp2f1(alpha + 1, numeric(3, 2), alpha + 2, a / w));
    }
};

double rel(const numeric& got, const ex& want) {
    const numeric w = ex_to<numeric>(want.evalf());
    return abs(got - w).to_double() / abs(w).to_double();
}

}  // namespace

TEST_CASE("power law: engine (master integrals for integer alpha, 2F1 otherwise) equals A.5-A.9") {
    const numeric I1 = ex_to<numeric>(I);
    for (const numeric& alpha :
         {numeric(1), numeric(2), numeric(3), numeric(5), numeric(3, 2), numeric(7, 10), numeric(13, 4)}) {
        CAPTURE(alpha);
        const numeric a = numeric(9, 5);
        std::ostringstream prof;
        prof << "param A = 0.7\nparam C = 0.2\nparam alpha = " << alpha << "\ngap = power(alpha, C)\n";
        test::Engine e(prof.str(), {{"a", a}}, 40);
        Digits = 55;
        const Appendix ref{numeric(7, 10), alpha, numeric(1, 5), a};
        CHECK(rel(e.exact->force(a), ref.P()) < 1e-38);
        for (const numeric& s : {numeric(1, 10), numeric(1)}) CHECK(rel(e.exact->dforce(s), ref.dP(s)) < 1e-38);
        for (const numeric& x : {numeric(1, 1000), numeric(1, 2), numeric(17, 10), a - numeric(1, 100000)}) {
            CAPTURE(x);
            CHECK(rel(e.exact->pressure(x), ref.p(x)) < 1e-36);
        }
        for (const numeric& w :
             {numeric(3) - I1, numeric(1, 2) - I1 / 1000, numeric(-2) - I1 / 3, numeric(500) - 200 * I1}) {
            CAPTURE(w);
            CHECK(rel(e.exact->potential(w.real(), w.imag()), ref.phi(w)) < 1e-36);
            CHECK(rel(e.exact->dpotential(w.real(), w.imag()), ref.dphi(w)) < 1e-36);
        }
    }
}
