#include "quadrature.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace test {
namespace {

double trampoline(double t, void* p) { return (*static_cast<const Real*>(p))(t); }

struct Workspace {
    gsl_integration_workspace* w = gsl_integration_workspace_alloc(4000);
    ~Workspace() { gsl_integration_workspace_free(w); }
};

// GSL reports "roundoff error" when it cannot reach a very tight tolerance; the result is still
// used if its own error estimate is below 1e-11 relative (the tests compare at 1e-10 or looser).
void check(int status, const char* what, double result = 0, double err = 0) {
    if (status == GSL_EROUND && err <= 1e-11 * std::abs(result)) return;
    if (status) throw std::runtime_error(std::string(what) + ": " + gsl_strerror(status));
}

struct NoAbort {
    NoAbort() { gsl_set_error_handler_off(); }
} no_abort;

}  // namespace

double integrate(const Real& f, double lo, double hi, double rel) {
    Workspace ws;
    gsl_function F{trampoline, const_cast<Real*>(&f)};
    double r, err;
    const int status = gsl_integration_qags(&F, lo, hi, 0, rel, 4000, ws.w, &r, &err);
    check(status, "qags", r, err);
    return r;
}

double integrate_weighted(const Real& f, double lo, double hi, double alpha, double beta, double rel) {
    return integrate_log_weighted(f, lo, hi, alpha, beta, 0, 0, rel);
}

double integrate_log_weighted(const Real& f, double lo, double hi, double alpha, double beta, int mu, int nu,
                              double rel) {
    Workspace ws;
    gsl_integration_qaws_table* t = gsl_integration_qaws_table_alloc(alpha, beta, mu, nu);
    gsl_function F{trampoline, const_cast<Real*>(&f)};
    double r, err;
    const int status = gsl_integration_qaws(&F, lo, hi, t, 0, rel, 4000, ws.w, &r, &err);
    gsl_integration_qaws_table_free(t);
    check(status, "qaws", r, err);
    return r;
}

double principal_value(const Real& f, double lo, double hi, double c, double rel) {
    Workspace ws;
    gsl_function F{trampoline, const_cast<Real*>(&f)};
    double r, err;
    const int status = gsl_integration_qawc(&F, lo, hi, c, 0, rel, 4000, ws.w, &r, &err);
    check(status, "qawc", r, err);
    return r;
}

std::complex<double> integrate_weighted_complex(const Complex& f, double lo, double hi, double alpha, double beta,
                                                double rel) {
    const double re = integrate_weighted(Real([&](double t) { return f(t).real(); }), lo, hi, alpha, beta, rel);
    const double im = integrate_weighted(Real([&](double t) { return f(t).imag(); }), lo, hi, alpha, beta, rel);
    return {re, im};
}

double rel_diff(double a, double b, double floor) {
    return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}
double rel_diff(std::complex<double> a, std::complex<double> b, double floor) {
    return std::abs(a - b) / std::max({std::abs(a), std::abs(b), floor});
}

}  // namespace test
