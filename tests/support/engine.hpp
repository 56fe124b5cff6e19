// A profile text taken through the whole pipeline (parse, derive, exact backend) for tests.
#pragma once

#include <cmath>
#include <complex>
#include <cln/cln.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "punchline/derivation.hpp"
#include "punchline/exact_backend.hpp"
#include "punchline/profile.hpp"

namespace test {

// The text of a shipped profile, profiles/NAME (PUNCHLINE_SOURCE_DIR: set by tests/meson.build).
inline std::string shipped_profile(const std::string& name) {
    std::ifstream in(std::string(PUNCHLINE_SOURCE_DIR) + "/profiles/" + name);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Engine {
    punchline::Profile profile;
    std::unique_ptr<punchline::Derivation> derivation;
    std::unique_ptr<punchline::ExactBackend> exact;

    punchline::ValueMap values;

    Engine(const std::string& text, const punchline::ValueMap& values_ = {}, int digits = 25)
        : profile(punchline::parse_profile(text, "test.prof")), values(values_) {
        derivation = std::make_unique<punchline::Derivation>(profile, values);
        exact = std::make_unique<punchline::ExactBackend>(*derivation, values, digits);
    }

    // A field's gated sum evaluated directly in the local frame at var = value (no checks, any
    // point: e.g. a potential in the upper half plane, where the backend refuses to go).
    std::complex<double> raw(punchline::FieldKind k, const GiNaC::symbol& var, const GiNaC::numeric& value) {
        GiNaC::exmap m;
        for (const auto& p : profile.params) {
            auto it = values.find(p.name);
            m[p.symbol] = it != values.end() ? it->second : p.value;
        }
        m[profile.a] = values.at("a");
        m[var] = value;
        std::complex<double> total = 0;
        for (const auto& t : derivation->field(k)) {
            const GiNaC::ex g = t.gate.subs(m).evalf();
            if (!GiNaC::ex_to<GiNaC::numeric>(g).is_positive()) continue;
            total += c(GiNaC::ex_to<GiNaC::numeric>(t.value.subs(m).evalf()));
        }
        return total;
    }
    static GiNaC::numeric num(std::complex<double> w) {
        return GiNaC::numeric(w.real()) + GiNaC::ex_to<GiNaC::numeric>(GiNaC::I) * GiNaC::numeric(w.imag());
    }

    // the exact value of a double (GiNaC's numeric(double) is a 53-bit float, which would limit
    // the precision of everything it touches)
    static GiNaC::numeric q(double v) { return GiNaC::numeric(cln::rational(cln::cl_DF(v))); }
    double dforce(double s) { return exact->dforce(q(s)).to_double(); }
    double force(double a) { return exact->force(q(a)).to_double(); }
    double pressure(double x) { return exact->pressure(q(x)).to_double(); }
    std::pair<double, double> edges(double a) {
        const auto k = exact->edge_factors(q(a));
        return {k.first.to_double(), k.second.to_double()};
    }
    // the nearest double, subnormal ones too (CLN's to_double gives 0 below the smallest normal
    // double, 2^-1022: taken 2^600 larger and scaled back, one rounding)
    static double d(const GiNaC::numeric& v) {
        if (abs(v) >= GiNaC::numeric(cln::cl_DF(0x1p-1000))) return v.to_double();
        return std::ldexp((v * GiNaC::numeric(cln::expt(cln::cl_I(2), 600))).to_double(), -600);
    }
    static std::complex<double> c(const GiNaC::numeric& v) { return {d(v.real()), d(v.imag())}; }
    std::complex<double> phi(std::complex<double> w) { return c(exact->potential(q(w.real()), q(w.imag()))); }
    std::complex<double> dphi(std::complex<double> w) { return c(exact->dpotential(q(w.real()), q(w.imag()))); }
};

}  // namespace test
