// Evaluating GiNaC expressions at double points in tests (at 30 digits, then rounded).
#pragma once

#include <ginac/ginac.h>

#include <complex>

namespace test {

inline std::complex<double> to_complex(const GiNaC::ex& e) {
    const GiNaC::ex v = e.evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) throw std::runtime_error("not numeric");
    const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(v);
    return {n.real().to_double(), n.imag().to_double()};
}

inline GiNaC::numeric num(double v) { return GiNaC::numeric(v); }
inline GiNaC::numeric num(std::complex<double> v) {
    return GiNaC::numeric(v.real()) + GiNaC::ex_to<GiNaC::numeric>(GiNaC::I) * GiNaC::numeric(v.imag());
}

}  // namespace test
