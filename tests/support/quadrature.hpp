// Independent numerical integration for tests (GSL), to check closed forms against their
// defining integrals. Tolerances are relative; every routine throws if GSL does not converge.
#pragma once

#include <complex>
#include <functional>

namespace test {

using Real = std::function<double(double)>;
using Complex = std::function<std::complex<double>(double)>;

// int_lo^hi f(t) dt (adaptive, singularities at the ends allowed: QAGS)
double integrate(const Real& f, double lo, double hi, double rel = 1e-13);
// int_lo^hi f(t) (t - lo)^alpha (hi - t)^beta dt (QAWS), for integrable end singularities
double integrate_weighted(const Real& f, double lo, double hi, double alpha, double beta, double rel = 1e-13);
// int_lo^hi f(t) (t - lo)^alpha (hi - t)^beta log(t - lo)^mu log(hi - t)^nu dt (QAWS, mu, nu in {0, 1})
double integrate_log_weighted(const Real& f, double lo, double hi, double alpha, double beta, int mu, int nu,
                              double rel = 1e-13);
// PV int_lo^hi f(t) / (t - c) dt (QAWC)
double principal_value(const Real& f, double lo, double hi, double c, double rel = 1e-13);
std::complex<double> integrate_weighted_complex(const Complex& f, double lo, double hi, double alpha, double beta,
                                                double rel = 1e-13);

// relative difference, with `floor` guarding against division by ~0
double rel_diff(double a, double b, double floor = 1e-300);
double rel_diff(std::complex<double> a, std::complex<double> b, double floor = 1e-300);

}  // namespace test
