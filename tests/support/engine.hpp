// A profile text taken through the whole pipeline (parse, derive, exact backend) for tests.
#pragma once

#include <complex>
#include <memory>

#include "punchline/derivation.hpp"
#include "punchline/exact_backend.hpp"
#include "punchline/profile.hpp"

namespace test {

struct Engine {
    punchline::Profile profile;
    std::unique_ptr<punchline::Derivation> derivation;
    std::unique_ptr<punchline::ExactBackend> exact;

    Engine(const std::string& text, const punchline::ValueMap& values = {}, int digits = 25)
        : profile(punchline::parse_profile(text, "test.prof")) {
        derivation = std::make_unique<punchline::Derivation>(profile, values);
        exact = std::make_unique<punchline::ExactBackend>(*derivation, values, digits);
    }

    double dforce(double s) { return exact->dforce(GiNaC::numeric(s)).to_double(); }
    double force(double a) { return exact->force(GiNaC::numeric(a)).to_double(); }
    double pressure(double x) { return exact->pressure(GiNaC::numeric(x)).to_double(); }
    std::pair<double, double> edges(double a) {
        const auto k = exact->edge_factors(GiNaC::numeric(a));
        return {k.first.to_double(), k.second.to_double()};
    }
    static std::complex<double> c(const GiNaC::numeric& v) { return {v.real().to_double(), v.imag().to_double()}; }
    std::complex<double> phi(std::complex<double> w) {
        return c(exact->potential(GiNaC::numeric(w.real()), GiNaC::numeric(w.imag())));
    }
    std::complex<double> dphi(std::complex<double> w) {
        return c(exact->dpotential(GiNaC::numeric(w.real()), GiNaC::numeric(w.imag())));
    }
};

}  // namespace test
