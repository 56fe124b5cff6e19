#include "arb_bridge.hpp"

#include <cln/cln.h>
#include <cmath>
#include <string>

namespace punchline::detail {
namespace {

// x exactly as an arb: CLN floats are decoded into mantissa * 2^exponent, rationals are divided
// in Arb at the working precision.
void real_to_arb(arb_t out, const cln::cl_R& x, long prec) {
    if (cln:: instanceof (x, cln::cl_RA_ring)) {
        const cln::cl_RA q = cln::the<cln::cl_RA>(x);
        fmpz_t num, den;
        fmpz_init(num);
        fmpz_init(den);
        std::ostringstream n, d;
        n << cln::numerator(q);
        d << cln::denominator(q);
        fmpz_set_str(num, n.str().c_str(), 10);
        fmpz_set_str(den, d.str().c_str(), 10);
        arb_set_fmpz(out, num);
        arb_div_fmpz(out, out, den, prec);
        fmpz_clear(num);
        fmpz_clear(den);
        return;
    }
    const cln::cl_F f = cln::the<cln::cl_F>(x);
    if (cln::zerop(f)) {
        arb_zero(out);
        return;
    }
    const cln::cl_idecoded_float dec = cln::integer_decode_float(f);
    std::ostringstream m, e;
    m << dec.mantissa * dec.sign;
    e << dec.exponent;
    fmpz_t man, ex;
    fmpz_init(man);
    fmpz_init(ex);
    fmpz_set_str(man, m.str().c_str(), 10);
    fmpz_set_str(ex, e.str().c_str(), 10);
    arb_set_fmpz_2exp(out, man, ex);
    fmpz_clear(man);
    fmpz_clear(ex);
}

cln::cl_R arb_mid_to_real(const arb_t x) {
    const long digits = GiNaC::Digits;
    const cln::float_format_t fmt = cln::float_format(digits);
    if (arf_is_zero(arb_midref(x))) return cln::cl_float(0, fmt);
    fmpz_t man, ex;
    fmpz_init(man);
    fmpz_init(ex);
    arf_get_fmpz_2exp(man, ex, arb_midref(x));
    char* ms = fmpz_get_str(nullptr, 10, man);
    const long e = fmpz_get_si(ex);
    const cln::cl_I mi(ms);
    flint_free(ms);
    fmpz_clear(man);
    fmpz_clear(ex);
    return cln::scale_float(cln::cl_float(mi, fmt), e);
}

}  // namespace

long arb_precision_bits() { return static_cast<long>(std::ceil(GiNaC::Digits * 3.3219280948873623)) + 64; }

void to_acb(acb_t out, const GiNaC::numeric& z, long prec) {
    const cln::cl_N v = z.to_cl_N();
    real_to_arb(acb_realref(out), cln::realpart(v), prec);
    real_to_arb(acb_imagref(out), cln::imagpart(v), prec);
}

GiNaC::numeric from_acb(const acb_t z) {
    const cln::cl_R re = arb_mid_to_real(acb_realref(z));
    if (arb_is_zero(acb_imagref(z))) return GiNaC::numeric(cln::cl_N(re));
    return GiNaC::numeric(cln::complex(re, arb_mid_to_real(acb_imagref(z))));
}

}  // namespace punchline::detail
